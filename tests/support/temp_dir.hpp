#pragma once
// A scratch folder shared by all ranks of an MPI test: /tmp/meltdem-io-<pid of rank 0>-
// <suite>-<test>, created fresh by rank 0 before any rank uses it and removed again at the
// end (collective: every rank constructs and destroys it).
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace meltdem::testsupport {

class TempDir {
 public:
  TempDir() {
    long pid = static_cast<long>(getpid());
    MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = "/tmp/meltdem-io-" + std::to_string(pid) + "-" + t->test_suite_name() + "-" + t->name();
    if (rank() == 0) {
      std::filesystem::remove_all(path_);
      std::filesystem::create_directories(path_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
  ~TempDir() {
    MPI_Barrier(MPI_COMM_WORLD);
    if (rank() == 0) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    }
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  static int rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
  std::string path_;
};

}  // namespace meltdem::testsupport
