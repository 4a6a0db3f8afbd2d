#pragma once
// Log: messages to the user, printed once (by rank 0). Warnings and errors always print;
// info lines are silenced by --quiet. Every rank may call; only rank 0 writes. A warning
// prints once per run: its text again (each simulate checks the same deck) is dropped, and
// warnOnce drops every later warning under the same key (the same finding with new numbers).
// The transcript: everything rank 0 prints (info lines even under --quiet, warnings,
// progress lines, the final error) also goes to OUT/meltdem.log when a run opens one, as
// LIGGGHTS writes log.liggghts, so a batch job's warnings are not lost with its terminal.
#include <cstdio>
#include <set>
#include <string>

namespace meltdem {

class Transcript {
 public:
  // Replaces the open transcript, if any ("w" starts a new file, "a" continues one).
  static bool open(const std::string& path, const char* mode) {
    close();
    file() = std::fopen(path.c_str(), mode);
    return file() != nullptr;
  }
  static void close() {
    if (file()) std::fclose(file());
    file() = nullptr;
  }
  static void line(const std::string& s) {
    if (!file()) return;
    std::fprintf(file(), "%s\n", s.c_str());
    std::fflush(file());
  }

 private:
  static std::FILE*& file() {
    static std::FILE* f = nullptr;
    return f;
  }
};

class Log {
 public:
  Log(int rank, bool quiet) : rank0_(rank == 0), quiet_(quiet) {}
  void info(const std::string& s) const {
    if (!rank0_) return;
    Transcript::line(s);
    if (!quiet_) std::printf("%s\n", s.c_str()), std::fflush(stdout);
  }
  void warn(const std::string& s) const {
    if (!rank0_ || !warned_.insert(s).second) return;
    Transcript::line("warning: " + s);
    std::fprintf(stderr, "warning: %s\n", s.c_str()), std::fflush(stderr);
  }
  void warnOnce(const std::string& key, const std::string& s) const {
    if (warnedKeys_.insert(key).second) warn(s);
  }
  bool rank0() const { return rank0_; }
  bool quiet() const { return quiet_; }

 private:
  bool rank0_;
  bool quiet_;
  mutable std::set<std::string> warned_, warnedKeys_;  // rank 0's: other ranks print nothing
};
}  // namespace meltdem
