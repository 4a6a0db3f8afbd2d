#pragma once
// The files a run writes into its --out, listed in the folder's `.meltdem.files` as it goes:
// a name is listed before its file is created, so a run that crashes leaves nothing
// unlisted. A new run into the folder first removes every file the list names (and the
// folders that held them, once empty), so its outputs never mix with an earlier run's; a
// resume continues the list. Only names inside the folder are listed, and the list never
// names itself or the lock. A folder an earlier run wrote without a list (a meltdem before
// the list, or the list deleted) cannot be told apart from the user's files: a new run
// refuses it (unlistedRun). Plain file I/O on the calling process (rank 0).
#include <cstdio>
#include <set>
#include <string>
#include <vector>

namespace meltdem::io {

inline constexpr const char* kManifestName = ".meltdem.files";

// For a new run into `folder`: "" when the folder has a list or holds none of the files
// every run writes (deck.resolved, meltdem.log, thermo.csv, summary.json); else the
// refusal, naming the file found and the remedy.
std::string unlistedRun(const std::string& folder);

// A file of `dir` named prefix + digits + suffix (a dump's or a checkpoint's name with its
// step), "" when there is none. A folder outside --out holds no list: such a file there is
// an earlier run's, which a new run neither removes nor mixes with.
std::string steppedFileIn(const std::string& dir, const std::string& prefix, const std::string& suffix);
// Whether `path` lies inside `folder` (after resolving the folder's own links).
bool isInside(const std::string& folder, const std::string& path);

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
