// The checkpoint fuzzer (ctest -L faults): a valid checkpoint mutated many ways (bytes
// flipped, the file truncated, datasets resized or declared larger than what is stored,
// values replaced by extremes) is fed to `meltdem info` and `meltdem resume`. Every case
// must end in bounded time with exit 0 (the mutation hit nothing that matters), 1 or 2, and
// a message when it is not 0: never a crash, a hang or an unbounded allocation. The
// mutations are a fixed sequence (one seed); the test runs its cases in order for 60 s
// (MELTDEM_FUZZ_SECONDS), at least 20, so case N is always the same file and a failure
// reproduces by its number whatever the machine's speed (MELTDEM_FUZZ_SEED: another sequence).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdint>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;
using meltdem::testsupport::Result;

namespace {

Result run(const std::string& args, int seconds) {
  // This test is an MPI singleton: its Open MPI variables must not reach the child.
  const std::string clean =
      "env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') ";
  return meltdem::testsupport::shell(clean + "timeout -s KILL " + std::to_string(seconds) + " " +
                                     meltdem::testsupport::meltdemBinary() + " " + args + " </dev/null");
}

std::vector<char> bytesOf(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& p, const std::vector<char>& b, std::size_t n) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(b.data(), static_cast<std::streamsize>(n));
}

// The datasets of a checkpoint of the heat deck below, with their element types.
struct Dset {
  const char* path;
  bool isInt;
};
const std::vector<Dset> kDatasets = {
    {"particles/x", false},         {"particles/v", false},         {"particles/radius", false},
    {"particles/mass", false},      {"particles/material", true},   {"particles/id", true},
    {"particles/temperature", false}, {"contacts/id_i", true},      {"contacts/id_j", true},
    {"contacts/history", false},    {"state/time", false},          {"state/int/step", true},
    {"state/int/command_index", true}, {"state/int/steps_left", true}, {"state/int/in_simulate", true},
};

// Replaces dataset `name` by one of `rows` rows (same width), or, with `declaredOnly`, by one
// that declares `rows` rows but stores nothing (late allocation, never written).
void resize(const fs::path& file, const Dset& ds, hsize_t rows, bool declaredOnly) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  hsize_t dims[2] = {1, 1};
  int nd = 1;
  if (H5Lexists(f, ds.path, H5P_DEFAULT) > 0) {
    const hid_t d = H5Dopen2(f, ds.path, H5P_DEFAULT);
    const hid_t sp = H5Dget_space(d);
    nd = H5Sget_simple_extent_ndims(sp);
    if (nd < 1 || nd > 2) nd = 1;
    H5Sget_simple_extent_dims(sp, dims, nullptr);
    H5Sclose(sp);
    H5Dclose(d);
    H5Ldelete(f, ds.path, H5P_DEFAULT);
  }
  dims[0] = rows;
  const hid_t sp = H5Screate_simple(nd, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE);
  H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
  const hid_t type = ds.isInt ? H5T_STD_I64LE : H5T_IEEE_F64LE;
  const hid_t d = H5Dcreate2(f, ds.path, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (d >= 0 && !declaredOnly && rows <= 1u << 20) {
    std::vector<double> zeros(static_cast<std::size_t>(rows * (nd == 2 ? dims[1] : 1)), 0.5);
    H5Dwrite(d, ds.isInt ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
  }
  if (d >= 0) H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(sp);
  H5Fclose(f);
}

// Writes one element of a dataset, bit pattern `bits` (a double or an int64).
void poke(const fs::path& file, const Dset& ds, std::uint64_t index, std::uint64_t bits) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  const hid_t d = H5Lexists(f, ds.path, H5P_DEFAULT) > 0 ? H5Dopen2(f, ds.path, H5P_DEFAULT) : -1;
  if (d >= 0) {
    const hid_t sp = H5Dget_space(d);
    const hssize_t n = H5Sget_simple_extent_npoints(sp);
    if (n > 0) {
      const int nd = H5Sget_simple_extent_ndims(sp);
      hsize_t dims[2] = {1, 1};
      H5Sget_simple_extent_dims(sp, dims, nullptr);
      const hsize_t flat = index % static_cast<hsize_t>(n);
      hsize_t coord[2] = {nd == 2 ? flat / dims[1] : flat, nd == 2 ? flat % dims[1] : 0};
      H5Sselect_elements(sp, H5S_SELECT_SET, 1, coord);
      const hsize_t one = 1;
      const hid_t mem = H5Screate_simple(1, &one, nullptr);
      H5Dwrite(d, ds.isInt ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, mem, sp, H5P_DEFAULT, &bits);
      H5Sclose(mem);
    }
    H5Sclose(sp);
    H5Dclose(d);
  }
  H5Fclose(f);
}

std::uint64_t bitsOf(double v) {
  std::uint64_t b;
  static_assert(sizeof b == sizeof v);
  std::memcpy(&b, &v, sizeof b);
  return b;
}

}  // namespace

TEST(CheckpointFuzz, MutatedCheckpointsEndWithOneTwoOrZeroNeverACrash) {
  const fs::path d = meltdem::testsupport::scratchDir("meltdem_fuzz_checkpoint", "run");
  // Heat and contacts, so that every group of the file holds data.
  {
    std::string text = meltdem::testsupport::packedBedDeck(40, "");
    text.replace(text.find("coefficientFriction 0.5"), 23, "coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 800");
    text += "enable_heat_transfer initial_particle_temperature 300\nsimulate time_steps 200\nwrite_restart good.h5\nsimulate time_steps 20\n";
    std::ofstream(d / "run.in") << text;
  }
  const Result made = run("run " + (d / "run.in").string() + " --quiet --out " + d.string(), 120);
  ASSERT_EQ(made.code, 0) << made.output;
  const std::vector<char> good = bytesOf(d / "good.h5");
  ASSERT_GT(good.size(), 1000u);

  const char* env = std::getenv("MELTDEM_FUZZ_SECONDS");
  const double budget = env ? std::atof(env) : 60.0;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  int cases = 0;
  // Fixed, so that a failing case number reproduces; MELTDEM_FUZZ_SEED explores other files.
  const char* seedEnv = std::getenv("MELTDEM_FUZZ_SEED");
  std::mt19937_64 rng(seedEnv ? std::strtoull(seedEnv, nullptr, 10) : 20261218ull);
  auto pick = [&](std::uint64_t n) { return static_cast<std::uint64_t>(rng() % n); };
  const double extremes[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -1.0, 0.0,
                             1e308, -1e308, 5e-324, 1e12};
  const std::int64_t intExtremes[] = {-1, 0, 1, 1000, std::numeric_limits<std::int64_t>::max(),
                                      std::numeric_limits<std::int64_t>::min(), 1LL << 40, 7};
  int exits[3] = {0, 0, 0};
  for (int c = 0; c < 20 || elapsed() < budget; ++c, ++cases) {
    const fs::path f = d / ("case_" + std::to_string(c) + ".h5");
    writeBytes(f, good, good.size());
    std::string what;
    switch (pick(5)) {
      case 0: {  // flip bytes
        std::vector<char> b = good;
        const int flips = 1 + static_cast<int>(pick(8));
        for (int k = 0; k < flips; ++k) b[pick(b.size())] ^= static_cast<char>(1 + pick(255));
        writeBytes(f, b, b.size());
        what = std::to_string(flips) + " bytes flipped";
        break;
      }
      case 1: {  // truncate
        const std::size_t n = pick(good.size());
        writeBytes(f, good, n);
        what = "truncated to " + std::to_string(n) + " bytes";
        break;
      }
      case 2: {  // a dataset with another row count
        const Dset& ds = kDatasets[pick(kDatasets.size())];
        const hsize_t rows = pick(2) ? pick(200) : (1ull << (20 + pick(24)));
        const bool declaredOnly = rows > (1u << 20) || pick(2);
        resize(f, ds, rows, declaredOnly);
        what = std::string(ds.path) + " resized to " + std::to_string(rows) + (declaredOnly ? " rows (none stored)" : " rows");
        break;
      }
      default: {  // a value replaced by an extreme
        const Dset& ds = kDatasets[pick(kDatasets.size())];
        const std::uint64_t index = rng();
        const std::uint64_t bits = ds.isInt ? static_cast<std::uint64_t>(intExtremes[pick(8)]) : bitsOf(extremes[pick(8)]);
        poke(f, ds, index, bits);
        what = std::string(ds.path) + " value replaced";
        break;
      }
    }
    // info on every case; resume (a few steps, one rank) on every third.
    std::vector<std::string> commands = {"info " + f.string()};
    if (c % 3 == 0) commands.push_back("resume " + f.string() + " --steps 3 --quiet --out " + (d / ("o" + std::to_string(c))).string());
    for (const auto& cmd : commands) {
      const Result r = run(cmd, 30);
      const bool allowed = r.code == 0 || r.code == 1 || r.code == 2;
      EXPECT_TRUE(allowed) << "case " << c << " (" << what << "): exit " << r.code
                           << (r.code == -1 ? " (killed by a signal: a crash, or the 30 s bound)" : "") << "\n" << cmd << "\n" << r.output;
      if (r.code == 1 || r.code == 2) {
        EXPECT_NE(r.output.find("error"), std::string::npos) << "case " << c << ": " << r.output;
      }
      if (allowed) ++exits[r.code];
      if (!allowed) fs::copy_file(f, d / ("failing_" + std::to_string(c) + ".h5"), fs::copy_options::overwrite_existing);
    }
    fs::remove(f);
  }
  std::printf("checkpoint fuzzer: %d cases in %.0f s; exits 0: %d, 1: %d, 2: %d\n", cases, elapsed(), exits[0], exits[1], exits[2]);
}
