#include "deck/deck_files.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace meltdem::io {

namespace fs = std::filesystem;

namespace {
FileSource& currentSource() {
  static FileSource source;
  return source;
}
}  // namespace

ScopedFileSource::ScopedFileSource(FileSource source) : previous_(std::move(currentSource())) { currentSource() = std::move(source); }

ScopedFileSource::~ScopedFileSource() { currentSource() = std::move(previous_); }

bool readWholeFile(const std::string& path, std::string& out, std::string& why) {
  const FileSource& source = currentSource();
  return source ? source(path, out, why) : readLocalFile(path, out, why);
}

bool readLocalFile(const std::string& path, std::string& out, std::string& why) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    why = kNoSuchFile;
    return false;
  }
  if (fs::is_directory(st)) {
    why = "is a directory, not a file";
    return false;
  }
  // A pipe or a device may block for ever (a FIFO nobody writes to), gives each rank
  // other bytes (/dev/stdin on two ranks), and has no size to bound up front.
  if (!fs::is_regular_file(st)) {
    why = std::string("is not a regular file (") + (fs::is_fifo(st) ? "a pipe" : "a device or socket") +
          "): copy its content into a file and name that";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = "cannot be opened for reading";
    return false;
  }
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxDeckFileBytes) {
    why = "is larger than " + std::to_string(kMaxDeckFileBytes >> 20) + " MB";
    return false;
  }
  out.clear();
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    out.append(buf, static_cast<std::size_t>(in.gcount()));
    if (out.size() > kMaxDeckFileBytes) {  // the file grew while it was read
      why = "is larger than " + std::to_string(kMaxDeckFileBytes >> 20) + " MB";
      return false;
    }
  }
  return true;
}

std::string resolvePath(const std::string& dir, const std::string& rel) {
  const fs::path r(rel);
  if (r.is_absolute() || dir.empty()) return r.lexically_normal().string();
  return (fs::path(dir) / r).lexically_normal().string();
}

std::string folderOf(const std::string& path) { return fs::path(path).parent_path().string(); }

}  // namespace meltdem::io
