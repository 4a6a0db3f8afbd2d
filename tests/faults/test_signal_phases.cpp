// Signals in every phase (issue 33, item 4): SIGHUP and a closed stdout end a run as SIGTERM
// does (the interrupted checkpoint, exit 2, no NAME.tmp left), and a signal in a phase that
// reaches no step boundary (a long set-up, a step stuck in a module's loop) ends the
// process within MELTDEM_SIGNAL_GRACE_S seconds with exit 2 instead of being ignored.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;
using meltdem::testsupport::shell;

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_signal_phases", name); }

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// `script` under bash, killed after 60 s (a hang fails the test as 137). Open MPI's
// variables of this singleton test are removed so the child is a singleton of its own.
Result bash(const std::string& script) {
  std::string q;
  for (char c : script) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return shell("env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') "
               "timeout -s KILL 60 bash -c '" + q + "'");
}

int countLike(const fs::path& dir, const std::string& prefix, const std::string& ext) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(prefix, 0) == 0 && e.path().extension() == ext) ++n;
  return n;
}

std::string longDeck() {
  return meltdem::testsupport::packedBedDeck(
      50, "write_to_terminal_timestep 1e-5\nrestart every_time 1e-4 file cp_%s.h5 keep 2\nsimulate time_steps 100000000\n");
}

void expectInterrupted(const fs::path& out, const Result& r) {
  EXPECT_NE(r.output.find("rc=2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("interrupted by a signal"), std::string::npos) << r.output;
  EXPECT_EQ(countLike(out, "interrupted_", ".h5"), 1) << r.output;
  EXPECT_EQ(countLike(out, "", ".tmp"), 0) << r.output;
  EXPECT_NE(readText(out / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
}

}  // namespace

TEST(SignalPhases, HangupEndsTheRunWithItsCheckpoint) {
  const fs::path d = tempDir("hup");
  std::ofstream(d / "run.in") << longDeck();
  const std::string out = (d / "o").string();
  const Result r = bash(meltdem::testsupport::meltdemBinary() + " run " + (d / "run.in").string() + " --quiet --out " + out +
                        " & P=$!; for i in $(seq 300); do ls " + out + "/cp_*.h5 >/dev/null 2>&1 && break; sleep 0.1; done; "
                        "kill -HUP $P; wait $P; echo rc=$?");
  expectInterrupted(d / "o", r);
}

// `meltdem run x.in | head`: the first write after head has gone is a SIGPIPE, which stops
// the run at the next step with its checkpoint (the message goes to stderr).
TEST(SignalPhases, AClosedStdoutEndsTheRunWithItsCheckpoint) {
  const fs::path d = tempDir("pipe");
  std::ofstream(d / "run.in") << longDeck();
  const Result r = bash(meltdem::testsupport::meltdemBinary() + " run " + (d / "run.in").string() + " --out " + (d / "o").string() +
                        " | head -c 100 >/dev/null; echo rc=${PIPESTATUS[0]}");
  expectInterrupted(d / "o", r);
}

// Packing 400,000 beads takes about 9 s before step 1 (an include fan-out, the earlier
// long set-up, is refused before it is read): SIGTERM during that set-up ends it after the
// deadline (exit 2, the message says no checkpoint was written).
TEST(SignalPhases, TermDuringALongSetUpIsHonoured) {
  const fs::path d = tempDir("setup");
  std::string deck = meltdem::testsupport::packedBedDeck(400000, "simulate time_steps 10\n");
  for (const char* high : {"high (0.02,0.02,0.03)", "high (0.02,0.02,0.03)"}) deck.replace(deck.find(high), std::string(high).size(), "high (0.2,0.2,0.2)");
  std::ofstream(d / "run.in") << deck;
  const Result r = bash("MELTDEM_SIGNAL_GRACE_S=1 " + meltdem::testsupport::meltdemBinary() + " run " + (d / "run.in").string() +
                        " --quiet --out " + (d / "o").string() + " & P=$!; sleep 2; kill -TERM $P; wait $P; echo rc=$?");
  EXPECT_NE(r.output.find("rc=2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no checkpoint was written"), std::string::npos) << r.output;
}
