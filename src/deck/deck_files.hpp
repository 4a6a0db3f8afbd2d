#pragma once
// File access for the deck parser. Contract: readWholeFile never throws; it fails for a
// missing/unreadable path, a directory, anything but a regular file (a pipe, a device),
// or a file above kMaxDeckFileBytes (a deck or a
// particle CSV that large is a mistake, and reading it would only burn memory).
// resolvePath joins a relative path onto the folder of the file that names it.
// Every readWholeFile goes through the process's file source, which an MPI run sets so that
// rank 0 reads each file once and every rank gets its bytes (ScopedFileSource).
#include <cstddef>
#include <functional>
#include <string>

namespace meltdem::io {

inline constexpr std::size_t kMaxDeckFileBytes = std::size_t{512} << 20;

// What `why` says of a path that does not exist.
inline constexpr const char* kNoSuchFile = "no such file";

// On failure returns false and sets `why` (kNoSuchFile, "is a directory", ...).
bool readWholeFile(const std::string& path, std::string& out, std::string& why);
// The read itself, on the calling process: what readWholeFile does without a source.
bool readLocalFile(const std::string& path, std::string& out, std::string& why);

using FileSource = std::function<bool(const std::string& path, std::string& out, std::string& why)>;
// While it lives, readWholeFile calls `source` (on every rank alike when it is collective);
// it restores the source before it when it ends.
class ScopedFileSource {
 public:
  explicit ScopedFileSource(FileSource source);
  ~ScopedFileSource();
  ScopedFileSource(const ScopedFileSource&) = delete;
  ScopedFileSource& operator=(const ScopedFileSource&) = delete;

 private:
  FileSource previous_;
};

// `rel` if it is absolute or `dir` is empty, else dir/rel, lexically normalised.
std::string resolvePath(const std::string& dir, const std::string& rel);

// The folder part of `path` ("" when it has none).
std::string folderOf(const std::string& path);

}  // namespace meltdem::io
