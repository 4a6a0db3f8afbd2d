#pragma once
// The files a run writes into its --out, listed in the folder's `.meltdem.files` as it goes:
// a name is listed before its file is created, so a run that crashes leaves nothing
// unlisted. A new run into the folder first removes every file the list names (and the
// folders that held them, once empty), so its outputs never mix with an earlier run's; a
// resume continues the list. Only names inside the folder are listed, and the list never
// names itself or the lock. Plain file I/O on the calling process (rank 0).
#include <cstdio>
#include <set>
#include <string>
#include <vector>

namespace meltdem::io {

inline constexpr const char* kManifestName = ".meltdem.files";

class OutputManifest {
 public:
  OutputManifest() = default;
  OutputManifest(const OutputManifest&) = delete;
  OutputManifest& operator=(const OutputManifest&) = delete;
  ~OutputManifest();

  // fresh (a new run): removes the files of the folder's list but those in `keep` (files
  // the new run reads), then starts an empty list; else continues the list. Returns "" or
  // what failed; `removed` counts the files removed.
  std::string open(const std::string& folder, bool fresh, const std::vector<std::string>& keep, int& removed);
  // Lists `path` (a file about to be written) when it lies inside the folder. A name that
  // cannot be listed is kept in problem() for the run's final warning.
  void add(const std::string& path);
  bool isOpen() const { return file_ != nullptr; }
  const std::string& problem() const { return problem_; }

 private:
  std::string folder_;
  std::FILE* file_ = nullptr;
  std::set<std::string> listed_;
  std::string problem_;
};

}  // namespace meltdem::io
