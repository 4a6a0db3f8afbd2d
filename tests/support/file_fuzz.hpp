#pragma once
// Test support for the input-file fuzzers (tests/faults/test_*_fuzz.cpp): a fixed sequence
// of mutations of a valid file's bytes, and the loop that feeds each case to `meltdem check`
// under a time bound. Every case must end with exit 0 (the file is still valid) or 1 with a
// located error ("FILE:LINE:COL: error: "), never a crash, a hang or an unbounded allocation.
// Case N is always the same bytes (one seed, MELTDEM_FUZZ_SEED for another), and the loop
// runs at least 20 cases, then on for MELTDEM_FUZZ_SECONDS (default 30).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace meltdem::testsupport {

// Words that break parsers: extremes, non-numbers, separators, a byte order mark.
inline const std::vector<std::string> kHostileWords = {
    "nan", "-inf", "inf", "1e308", "-1e308", "1e309", "5e-324", "0", "-0", "9223372036854775808", "-9223372036854775809",
    "1e99999", "0x10", "", " ", ",", ",,", "\"", "\r", "\t", "\xEF\xBB\xBF", "\x01", "solid", "facet", "endloop", "vertex",
    "endsolid", "outer", "4294967295", "18446744073709551615", std::string(5000, '9')};

// One mutation of `good`, chosen by `rng`; `what` describes it for the failure message.
inline std::string mutateBytes(const std::string& good, std::mt19937_64& rng, std::string& what) {
  auto pick = [&](std::uint64_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  std::string b = good;
  switch (pick(6)) {
    case 0: {  // flip bytes
      const int flips = 1 + static_cast<int>(pick(8));
      for (int k = 0; k < flips && !b.empty(); ++k) b[pick(b.size())] ^= static_cast<char>(1 + pick(255));
      what = std::to_string(flips) + " bytes flipped";
      break;
    }
    case 1: {  // truncate
      b.resize(pick(b.size()));
      what = "truncated to " + std::to_string(b.size()) + " bytes";
      break;
    }
    case 2: {  // a hostile word in place of a run of bytes
      const std::size_t at = pick(b.size()), n = pick(12);
      const std::string& w = kHostileWords[pick(kHostileWords.size())];
      b.replace(at, n, w);
      what = "bytes " + std::to_string(at) + "+" + std::to_string(n) + " replaced by a hostile word";
      break;
    }
    case 3: {  // a line removed or repeated
      const std::size_t at = b.find('\n', pick(b.size()));
      const std::size_t end = at == std::string::npos ? std::string::npos : b.find('\n', at + 1);
      if (at != std::string::npos && end != std::string::npos) {
        const std::string line = b.substr(at + 1, end - at);
        if (pick(2)) b.erase(at + 1, end - at);
        else for (int k = 0, n = 1 + static_cast<int>(pick(50)); k < n; ++k) b.insert(at + 1, line);
      }
      what = "a line removed or repeated";
      break;
    }
    case 4: {  // line ends changed
      for (std::size_t at = b.find('\n'); at != std::string::npos; at = b.find('\n', at + 2)) b.replace(at, 1, pick(2) ? "\r\n" : "\r");
      what = "line ends changed";
      break;
    }
    default: {  // random bytes appended or inserted
      std::string junk(pick(64) + 1, '\0');
      for (char& c : junk) c = static_cast<char>(pick(256));
      b.insert(pick(b.size() + 1), junk);
      what = std::to_string(junk.size()) + " random bytes inserted";
      break;
    }
  }
  return b;
}

// Runs `meltdem check deck` on case after case: `makeCase(k, rng, what)` writes case k's
// file(s) beside the deck. Exit 0, or 1 with a located error, in at most 20 s each.
inline void fuzzCheck(const std::filesystem::path& deck, std::uint64_t seed,
                      const std::function<void(int, std::mt19937_64&, std::string&)>& makeCase, const char* name) {
  const char* env = std::getenv("MELTDEM_FUZZ_SECONDS");
  const double budget = env ? std::atof(env) : 30.0;
  const char* seedEnv = std::getenv("MELTDEM_FUZZ_SEED");
  std::mt19937_64 rng(seedEnv ? std::strtoull(seedEnv, nullptr, 10) : seed);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  // This test is an MPI singleton: its Open MPI variables must not reach the child.
  const std::string clean =
      "env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') ";
  int cases = 0, valid = 0;
  for (int c = 0; c < 20 || elapsed() < budget; ++c, ++cases) {
    std::string what;
    makeCase(c, rng, what);
    const Result r = shell(clean + "timeout -s KILL 20 " + meltdemBinary() + " check " + deck.string() + " </dev/null");
    const bool located = std::regex_search(r.output, std::regex(R"([^\s:]+:[0-9]+:[0-9]+: error: )"));
    EXPECT_TRUE(r.code == 0 || (r.code == 1 && located))
        << name << " case " << c << " (" << what << "): exit " << r.code
        << (r.code == -1 ? " (killed by a signal: a crash, or the 20 s bound)" : "") << "\n" << r.output;
    if (r.code == 0) ++valid;
    if (::testing::Test::HasFailure()) break;  // the case's files stay for a look
  }
  std::printf("%s fuzzer: %d cases in %.0f s; %d still valid, %d refused\n", name, cases, elapsed(), valid, cases - valid);
}

}  // namespace meltdem::testsupport
