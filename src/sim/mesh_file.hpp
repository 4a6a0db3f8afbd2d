#pragma once
// A mesh's STL file as the program reads it, the one path for the run, `check` and the tests.
// Contract: the bytes come through the run's file source (io::readWholeFile: rank 0 reads
// the file once and every rank gets its bytes; a missing file, a directory, a pipe or a
// device is refused), walls' parseStl turns them into triangles, and contentHash is the hash
// of those bytes (the restart identity). Throws InputError at the file (and the facet's line)
// for an unreadable or malformed file; the caller re-raises it at its deck line.
#include <string>

#include "walls/stl_file.hpp"

namespace meltdem {

StlReadResult readMeshFile(const std::string& path, const StlTransform& transform = {});

}  // namespace meltdem
