#include "sim/mesh_file.hpp"

#include "core/content_hash.hpp"
#include "core/errors.hpp"
#include "deck/deck_files.hpp"

namespace meltdem {

StlReadResult readMeshFile(const std::string& path, const StlTransform& transform) {
  std::string bytes, why;
  if (!io::readWholeFile(path, bytes, why))
    throw InputError(SourceLoc{path, 0, 0}, "cannot read the STL file: " + why,
                     "check the path; paths are relative to the folder of the deck file");
  StlReadResult r = parseStl(bytes, path, transform);
  r.contentHash = contentHash(bytes);
  return r;
}

}  // namespace meltdem
