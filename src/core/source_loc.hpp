#pragma once
// SourceLoc: where in which deck file a word came from (1-based line and column).
#include <string>

namespace meltdem {
struct SourceLoc {
  std::string file;  // as the user named it (or the include path as resolved)
  int line = 0;
  int col = 0;
  bool valid() const { return line > 0; }
  std::string str() const {
    if (!valid()) return file.empty() ? std::string("<input>") : file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(col);
  }
};
}  // namespace meltdem
