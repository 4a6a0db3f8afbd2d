// Checkpoints as a user meets them on the command line: `meltdem resume` continues a run
// from the deck stored in the checkpoint, `meltdem info` describes a file, broken files
// are input errors (exit 1) naming the file, SIGTERM leaves a checkpoint to resume from,
// and kill -9 during checkpointing never leaves a torn file behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {
using meltdem::testsupport::Result;
using meltdem::testsupport::shell;
Result run(const std::string& args) { return meltdem::testsupport::runMeltdem(args); }
fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_cli_cp", name); }

std::string summaryChecksum(const fs::path& dir) {
  std::stringstream js;
  js << std::ifstream(dir / "summary.json").rdbuf();
  const std::string s = js.str();
  const auto at = s.find("\"checksum\": \"");
  return at == std::string::npos ? "" : s.substr(at + 13, 16);
}

std::string deck(int n, const std::string& tail) { return meltdem::testsupport::packedBedDeck(n, tail); }
}  // namespace

TEST(CliCheckpoint, ResumeContinuesTheStoredDeck) {
  const fs::path d = tempDir("resume");
  std::ofstream(d / "straight.in") << deck(300, "simulate time_steps 800\n");
  std::ofstream(d / "split.in") << deck(300, "simulate time_steps 300\nwrite_restart half.h5\nsimulate time_steps 500\n");
  ASSERT_EQ(run("run " + (d / "straight.in").string() + " --quiet --out " + (d / "a").string()).code, 0);
  ASSERT_EQ(run("run " + (d / "split.in").string() + " --quiet --out " + (d / "b").string()).code, 0);
  ASSERT_TRUE(fs::exists(d / "b" / "half.h5"));
  // No deck given: the rest of the stored deck (simulate 500) runs.
  const Result r = run("resume " + (d / "b" / "half.h5").string() + " --quiet --out " + (d / "c").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(summaryChecksum(d / "c"), summaryChecksum(d / "a"));
  EXPECT_EQ(summaryChecksum(d / "b"), summaryChecksum(d / "a"));
  // --steps runs exactly that many steps from the checkpoint.
  ASSERT_EQ(run("resume " + (d / "b" / "half.h5").string() + " --steps 100 --quiet --out " + (d / "e").string()).code, 0);
  std::stringstream js;
  js << std::ifstream(d / "e" / "summary.json").rdbuf();
  EXPECT_NE(js.str().find("\"step\": 400"), std::string::npos) << js.str();
  // A time before the checkpoint's (300 steps of 1e-5 s = 3 ms) is refused, not a silent no-op.
  const Result early = run("resume " + (d / "b" / "half.h5").string() + " --until-time 0.002 --quiet --out " + (d / "f").string());
  EXPECT_EQ(early.code, 1) << early.output;
  EXPECT_NE(early.output.find("before the checkpoint's time 0.003"), std::string::npos) << early.output;

  // The stored deck: the resolved text under a header that names the deck's folder and
  // each file it read, absolute (a resume from any folder finds them) with a content hash.
  const Result stored = run("info --deck " + (d / "b" / "half.h5").string());
  EXPECT_EQ(stored.code, 0) << stored.output;
  EXPECT_EQ(stored.output.rfind("# deck_dir " + d.string() + "\n# deck_file ", 0), 0u) << stored.output;
  EXPECT_NE(stored.output.find(" " + (d / "split.in").string() + "\n"), std::string::npos) << stored.output;
  EXPECT_NE(stored.output.find("write_restart half.h5"), std::string::npos) << stored.output;
  const Result info = run("info " + (d / "b" / "half.h5").string());
  EXPECT_EQ(info.code, 0) << info.output;
  for (const char* w : {"format version 1", "step 300", "300 particles", "x (3", "force"}) EXPECT_NE(info.output.find(w), std::string::npos) << w << "\n" << info.output;
}

// Read with h5dump (hdf5-tools), not meltdem's reader: every dataset carries `units` and
// `description`, the books are named, and the deck is a UTF-8 string.
TEST(CliCheckpoint, EveryDatasetSaysWhatItHolds) {
  const fs::path d = tempDir("attrs");
  std::ofstream(d / "run.in") << deck(50, "simulate time_steps 10\nwrite_restart full.h5\n");
  ASSERT_EQ(run("run " + (d / "run.in").string() + " --quiet --out " + d.string()).code, 0);
  const Result dump = shell("h5dump -A " + (d / "full.h5").string());
  ASSERT_EQ(dump.code, 0) << dump.output;
  std::istringstream lines(dump.output);
  std::string line, current;
  int datasets = 0;
  bool units = false, description = false;
  auto close = [&] {
    if (current.empty()) return;
    ++datasets;
    EXPECT_TRUE(units && description) << "dataset " << current << " lacks units or description";
  };
  while (std::getline(lines, line)) {
    const auto ds = line.find("DATASET \"");
    if (ds != std::string::npos || line.find("GROUP \"") != std::string::npos) {
      close();
      current = ds != std::string::npos ? line.substr(ds + 9) : "";
      units = description = false;
    }
    units = units || line.find("ATTRIBUTE \"units\"") != std::string::npos;
    description = description || line.find("ATTRIBUTE \"description\"") != std::string::npos;
  }
  close();
  EXPECT_GT(datasets, 20);
  EXPECT_NE(dump.output.find("worst_energy_error"), std::string::npos);
  EXPECT_NE(dump.output.find("H5T_CSET_UTF8"), std::string::npos);
  EXPECT_EQ(dump.output.find("H5T_CSET_ASCII"), std::string::npos);
}

TEST(CliCheckpoint, BrokenFilesAreInputErrors) {
  const fs::path d = tempDir("broken");
  std::ofstream(d / "text.h5") << "this is not HDF5\n";
  Result r = run("resume " + (d / "text.h5").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("text.h5"), std::string::npos) << r.output;
  r = run("info " + (d / "missing.h5").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.h5"), std::string::npos) << r.output;
  // A checkpoint cut in half.
  std::ofstream(d / "run.in") << deck(200, "simulate time_steps 10\nwrite_restart full.h5\n");
  ASSERT_EQ(run("run " + (d / "run.in").string() + " --quiet --out " + d.string()).code, 0);
  fs::copy_file(d / "full.h5", d / "half.h5");
  fs::resize_file(d / "half.h5", fs::file_size(d / "full.h5") / 2);
  r = run("resume " + (d / "half.h5").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("half.h5"), std::string::npos) << r.output;
}

TEST(CliCheckpoint, SigtermWritesACheckpointAndKill9LeavesNoTornFile) {
  const fs::path d = tempDir("signals");
  std::ofstream(d / "long.in") << deck(600, "restart every_time 0.0005 file cp_%s.h5 keep 3\nsimulate time_steps 2000000\n");
  for (int sig : {SIGTERM, SIGKILL}) {
    const fs::path out = d / (sig == SIGTERM ? "term" : "kill");
    fs::create_directories(out);
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string deckPath = (d / "long.in").string(), outPath = out.string();
      execl(MELTDEM_BINARY_PATH, MELTDEM_BINARY_PATH, "run", deckPath.c_str(), "--quiet", "--out", outPath.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    if (sig == SIGTERM) {
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
    }
    int checkpoints = 0;
    for (const auto& e : fs::directory_iterator(out)) {
      if (e.path().extension() != ".h5") continue;
      ++checkpoints;
      // Every complete-named file is a whole checkpoint: info reads it.
      const Result r = run("info " + e.path().string());
      EXPECT_EQ(r.code, 0) << e.path() << "\n" << r.output;
    }
    EXPECT_GT(checkpoints, 0);
    if (sig == SIGTERM) {
      bool interrupted = false;
      for (const auto& e : fs::directory_iterator(out))
        interrupted = interrupted || e.path().filename().string().rfind("interrupted_", 0) == 0;
      EXPECT_TRUE(interrupted) << "no final checkpoint after SIGTERM";
      // The summary and the transcript are written after an interrupt too.
      std::stringstream js, log;
      js << std::ifstream(out / "summary.json").rdbuf();
      log << std::ifstream(out / "meltdem.log").rdbuf();
      EXPECT_NE(js.str().find("\"status\": \"interrupted\""), std::string::npos) << js.str();
      EXPECT_NE(log.str().find("interrupted by a signal"), std::string::npos) << log.str();
      EXPECT_NE(log.str().find("checkpoint"), std::string::npos) << log.str();
    }
  }
}
