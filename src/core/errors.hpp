#pragma once
// Errors a user can cause carry the deck location and a remedy; the program maps
// InputError -> exit 1 and RuntimeFailure -> exit 2. Deep code throws, never exits.
#include <stdexcept>
#include <string>
#include <vector>

#include "core/source_loc.hpp"

namespace meltdem {

struct Diagnostic {
  SourceLoc loc;
  std::string message;  // what is wrong, naming the offending word
  std::string hint;     // what to do about it ("did you mean ...", the limit, ...)
  std::string format() const {
    std::string s = loc.str() + ": error: " + message;
    if (!hint.empty()) s += "\n  note: " + hint;
    return s;
  }
};

// One or more input errors (a deck check collects all of them).
class InputError : public std::runtime_error {
 public:
  explicit InputError(Diagnostic d) : std::runtime_error(d.format()), diags_{std::move(d)} {}
  explicit InputError(std::vector<Diagnostic> ds)
      : std::runtime_error(join(ds)), diags_(std::move(ds)) {}
  InputError(SourceLoc loc, std::string msg, std::string hint = {})
      : InputError(Diagnostic{std::move(loc), std::move(msg), std::move(hint)}) {}
  const std::vector<Diagnostic>& diagnostics() const { return diags_; }

 private:
  static std::string join(const std::vector<Diagnostic>& ds) {
    std::string s;
    for (const auto& d : ds) {
      if (!s.empty()) s += '\n';
      s += d.format();
    }
    return s;
  }
  std::vector<Diagnostic> diags_;
};

// A failure while running (NaN, lost particle, exploding energy, I/O failure).
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace meltdem
