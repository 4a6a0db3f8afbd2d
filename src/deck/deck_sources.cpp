#include "deck/deck_sources.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "core/content_hash.hpp"
#include "deck/deck_files.hpp"

namespace meltdem::io {

namespace fs = std::filesystem;

std::string escapeLineText(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '%') out += "%25";
    else if (ch == '\n') out += "%0A";
    else if (ch == '\r') out += "%0D";
    else out += ch;
  }
  return out;
}

namespace {

std::string unescape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      const std::string hex(s.substr(i + 1, 2));
      char* end = nullptr;
      const long v = std::strtol(hex.c_str(), &end, 16);
      if (end == hex.c_str() + 2) {
        out += static_cast<char>(v);
        i += 2;
        continue;
      }
    }
    out += s[i];
  }
  return out;
}

std::string absolutePath(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (ec ? fs::path(path) : p).lexically_normal().string();
}

}  // namespace

void noteSourceFile(std::vector<SourceFile>& files, const std::string& path, const std::string& hash) {
  const std::string p = absolutePath(path);
  for (auto& f : files)
    if (f.path == p) {
      f.hash = hash;
      return;
    }
  files.push_back({p, hash});
}

std::string absoluteFolder(const std::string& dir) {
  std::error_code ec;
  const fs::path base = dir.empty() ? fs::current_path(ec) : fs::absolute(dir, ec);
  if (ec) return dir;
  std::string s = base.lexically_normal().string();
  if (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string sourcesHeader(const std::string& folder, const std::vector<SourceFile>& files) {
  std::string h = "# deck_dir " + escapeLineText(folder) + "\n";
  for (const auto& f : files) h += "# deck_file " + f.hash + " " + escapeLineText(f.path) + "\n";
  return h;
}

StoredSources readSourcesHeader(const std::string& deckText, const std::string& checkpointPath) {
  StoredSources s;
  std::istringstream in(deckText);
  std::string line;
  while (std::getline(in, line) && line.rfind("# deck_", 0) == 0) {
    if (line.rfind("# deck_dir ", 0) == 0) {
      fs::path dir(unescape(std::string_view(line).substr(11)));
      if (dir.is_relative()) {
        std::error_code ec;
        const fs::path cp = fs::absolute(checkpointPath, ec);
        dir = cp.parent_path() / dir;
      }
      s.folder = absoluteFolder(dir.string());
    } else if (line.rfind("# deck_file ", 0) == 0) {
      const std::string rest = line.substr(12);
      const auto sp = rest.find(' ');
      if (sp == std::string::npos) continue;
      s.files.push_back({unescape(std::string_view(rest).substr(sp + 1)), rest.substr(0, sp)});
    }
  }
  return s;
}

std::vector<ChangedFile> changedSourceFiles(const std::vector<SourceFile>& files) {
  std::vector<ChangedFile> out;
  for (const auto& f : files) {
    // Read even to learn that it is gone: an MPI run reads on rank 0 alone, so every rank
    // takes the same branch.
    std::string text, why;
    if (!readWholeFile(f.path, text, why)) {
      if (why == kNoSuchFile) continue;
      out.push_back({f.path, "cannot be read: it " + why});
      continue;
    }
    const std::string now = contentHash(text);
    if (now != f.hash) out.push_back({f.path, "its content differs from what the run read (hash " + now + ", recorded " + f.hash + ")"});
  }
  return out;
}

}  // namespace meltdem::io
