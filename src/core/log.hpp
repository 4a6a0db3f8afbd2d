#pragma once
// Log: messages to the user, printed once (by rank 0). Warnings and errors always print;
// info lines are silenced by --quiet. Every rank may call; only rank 0 writes.
#include <cstdio>
#include <string>

namespace meltdem {
class Log {
 public:
  Log(int rank, bool quiet) : rank0_(rank == 0), quiet_(quiet) {}
  void info(const std::string& s) const {
    if (rank0_ && !quiet_) std::printf("%s\n", s.c_str()), std::fflush(stdout);
  }
  void warn(const std::string& s) const {
    if (rank0_) std::fprintf(stderr, "warning: %s\n", s.c_str()), std::fflush(stderr);
  }
  bool rank0() const { return rank0_; }
  bool quiet() const { return quiet_; }

 private:
  bool rank0_;
  bool quiet_;
};
}  // namespace meltdem
