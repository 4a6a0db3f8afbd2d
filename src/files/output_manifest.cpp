#include "files/output_manifest.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace meltdem::io {

namespace fs = std::filesystem;

namespace {

// One name a line: '%', CR and LF are written %25, %0D, %0A.
std::string encode(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '%' ? "%25" : c == '\r' ? "%0D" : c == '\n' ? "%0A" : std::string(1, c);
  return o;
}

std::string decode(const std::string& s) {
  std::string o;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::string code = s.substr(k, 3);
    if (code == "%25" || code == "%0D" || code == "%0A") {
      o += code == "%25" ? '%' : code == "%0D" ? '\r' : '\n';
      k += 2;
    } else {
      o += s[k];
    }
  }
  return o;
}

// `path` relative to `folder` when it lies inside it (lexically, after resolving the
// folder's own links), else "".
std::string inside(const fs::path& folder, const fs::path& path) {
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(folder, ec);
  if (ec) return {};
  const fs::path full = fs::weakly_canonical(path.is_absolute() ? path : fs::current_path(ec) / path, ec);
  if (ec) return {};
  const fs::path rel = full.lexically_relative(base);
  if (rel.empty() || rel == "." || *rel.begin() == "..") return {};
  return rel.string();
}

bool isOwnFile(const std::string& rel) { return rel == kManifestName || rel == ".meltdem.lock"; }

}  // namespace

std::string steppedFileIn(const std::string& dir, const std::string& prefix, const std::string& suffix) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() <= prefix.size() + suffix.size() || n.compare(0, prefix.size(), prefix) != 0 ||
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string step = n.substr(prefix.size(), n.size() - prefix.size() - suffix.size());
    if (std::all_of(step.begin(), step.end(), [](char c) { return c >= '0' && c <= '9'; })) return n;
  }
  return {};
}

bool isInside(const std::string& folder, const std::string& path) { return !inside(folder, path).empty(); }

std::string unlistedRun(const std::string& folder) {
  std::error_code ec;
  if (fs::exists(fs::path(folder) / kManifestName, ec)) return {};
  for (const char* f : {"deck.resolved", "meltdem.log", "thermo.csv", "summary.json"})
    if (fs::exists(fs::path(folder) / f, ec))
      return "the output folder '" + folder + "' holds the outputs of an earlier run (" + f + ") but no " + kManifestName +
             ", the list of the files that run wrote (a meltdem before the list wrote them, or the list was removed): this "
             "run cannot tell them from your files, and its outputs would mix with them; move what you want to keep and "
             "remove the folder (rm -r '" + folder + "'), or give this run another --out";
  return {};
}

OutputManifest::~OutputManifest() {
  if (file_) std::fclose(file_);
}

std::string OutputManifest::open(const std::string& folder, bool fresh, const std::vector<std::string>& keep, int& removed) {
  removed = 0;
  folder_ = folder;
  const fs::path list = fs::path(folder) / kManifestName;
  if (fresh) {
    std::set<std::string> kept;
    for (const std::string& k : keep)
      if (const std::string rel = inside(folder, k); !rel.empty()) kept.insert(rel);
    std::ifstream in(list);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const fs::path rel(decode(line));
      // Only names the list could have held: relative, inside, not the folder's own files.
      if (rel.is_absolute() || inside(folder, fs::path(folder) / rel) != rel.lexically_normal().string() || isOwnFile(rel.string()) ||
          kept.count(rel.lexically_normal().string()))
        continue;
      std::error_code ec;
      const fs::path p = fs::path(folder) / rel;
      if (!fs::is_regular_file(fs::symlink_status(p, ec)) && !fs::is_symlink(fs::symlink_status(p, ec))) continue;
      if (fs::remove(p, ec)) ++removed;
      else if (ec) return "cannot remove " + p.string() + " of the earlier run (" + ec.message() + ")";
      // Its folders inside --out go too once empty (remove refuses a folder that is not).
      for (fs::path d = rel.parent_path(); !d.empty(); d = d.parent_path()) fs::remove(fs::path(folder) / d, ec);
    }
  }
  file_ = std::fopen(list.c_str(), fresh ? "w" : "a");
  if (!file_) return "cannot write " + list.string() + ": " + std::strerror(errno);
  if (fresh) std::fputs("# the files the run in this folder writes; a new run into the folder removes them first\n", file_);
  if (std::fflush(file_) != 0) return "cannot write " + list.string() + ": " + std::strerror(errno);
  return {};
}

void OutputManifest::add(const std::string& path) {
  if (!file_) return;
  const std::string rel = inside(folder_, path);
  if (rel.empty() || isOwnFile(rel) || !listed_.insert(rel).second) return;
  if (std::fprintf(file_, "%s\n", encode(rel).c_str()) < 0 || std::fflush(file_) != 0)
    if (problem_.empty()) problem_ = "cannot list " + rel + " in " + (fs::path(folder_) / kManifestName).string() + ": " + std::strerror(errno);
}

}  // namespace meltdem::io
