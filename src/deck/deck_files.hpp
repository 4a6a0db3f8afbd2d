#pragma once
// File access for the deck parser. Contract: readWholeFile never throws; it fails for a
// missing/unreadable path, a directory, anything but a regular file (a pipe, a device),
// or a file above kMaxDeckFileBytes (a deck or a
// particle CSV that large is a mistake, and reading it would only burn memory).
// resolvePath joins a relative path onto the folder of the file that names it.
#include <cstddef>
#include <string>

namespace meltdem::io {

inline constexpr std::size_t kMaxDeckFileBytes = std::size_t{512} << 20;

// On failure returns false and sets `why` ("no such file", "is a directory", ...).
bool readWholeFile(const std::string& path, std::string& out, std::string& why);

// `rel` if it is absolute or `dir` is empty, else dir/rel, lexically normalised.
std::string resolvePath(const std::string& dir, const std::string& rel);

// The folder part of `path` ("" when it has none).
std::string folderOf(const std::string& path);

}  // namespace meltdem::io
