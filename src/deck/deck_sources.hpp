#pragma once
// The folder a deck came from and every file it read (the deck, its includes, particle
// CSVs, STL meshes), by absolute path and content hash. A checkpoint carries them as the
// first comment lines of its stored deck, so a resume finds the same files from any folder
// and after any number of resumes, and notices a file edited since: a resume on other input
// is not the run it claims to continue. The header escapes '%', CR and LF, so no path can
// turn into a deck line.
#include <string>
#include <string_view>
#include <vector>

namespace meltdem::io {

struct SourceFile {
  std::string path;  // absolute, lexically normal
  std::string hash;  // contentHash of the bytes read (core/content_hash.hpp)
};

// Records `path` (made absolute against the current folder) with the contentHash of the
// bytes read (core/content_hash.hpp); a path read again replaces its earlier entry.
void noteSourceFile(std::vector<SourceFile>& files, const std::string& path, const std::string& hash);

// '%', CR and LF as %25, %0D, %0A: a name written into a comment line stays on that line.
std::string escapeLineText(std::string_view s);

// `dir` made absolute ("" is the current folder), lexically normal.
std::string absoluteFolder(const std::string& dir);

// "# deck_dir DIR\n" then "# deck_file HASH PATH\n" per file.
std::string sourcesHeader(const std::string& folder, const std::vector<SourceFile>& files);

struct StoredSources {
  std::string folder;  // absolute; "" when the text has no header
  std::vector<SourceFile> files;
};
// The header of a checkpoint's stored deck. A relative deck_dir (files written before the
// folder was stored absolute) is taken from the checkpoint's folder.
StoredSources readSourcesHeader(const std::string& deckText, const std::string& checkpointPath);

struct ChangedFile {
  std::string path;
  std::string why;  // "its content differs (HASH, recorded HASH)", "cannot be read: ..."
};
// The recorded files that exist now and differ from what was read. A file that is gone is
// left to whoever needs it (a resume does not read its deck, includes, or the CSVs of
// commands before the checkpoint).
std::vector<ChangedFile> changedSourceFiles(const std::vector<SourceFile>& files);

}  // namespace meltdem::io
