// The fault suite (ctest -L faults): whatever the deck, the file or the disk, a run ends in
// bounded time with exit 1 (input) or 2 (runtime), a message that names the cause, and the
// last good checkpoint still readable. Every case runs the real program, on 2 MPI ranks
// where a rank could be left waiting; `timeout` bounds each so a hang fails the test.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;
using meltdem::testsupport::shell;

// exit 124 is timeout's: the run hung. This test is itself an MPI process (a singleton),
// whose Open MPI variables would make a child mpirun think it runs inside this job: the
// child gets an environment without them.
Result launch(const std::string& args, int ranks = 1, int seconds = 120) {
  const std::string launch = ranks > 1 ? "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " " : "";
  const std::string clean =
      "env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') ";
  return shell(clean + "timeout " + std::to_string(seconds) + " " + launch + meltdem::testsupport::meltdemBinary() + " " + args);
}

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_faults", name); }

std::string deck(int n, const std::string& tail) { return meltdem::testsupport::packedBedDeck(n, tail); }

bool isRoot() { return ::geteuid() == 0; }

// Overwrites one value of a dataset (HDF5's own API, outside meltdem's reader).
template <class T>
void poke(const fs::path& file, const char* dataset, hid_t type, std::size_t index, T value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << file;
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  ASSERT_GE(d, 0) << dataset;
  const hid_t space = H5Dget_space(d);
  const hsize_t start[2] = {index, 0}, count[2] = {1, 1};
  const int rank = H5Sget_simple_extent_ndims(space);
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hsize_t one = 1;
  const hid_t mem = H5Screate_simple(1, &one, nullptr);
  (void)rank;
  EXPECT_GE(H5Dwrite(d, type, mem, space, H5P_DEFAULT, &value), 0);
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

}  // namespace

TEST(Faults, OutputFolderThatIsAFileEndsEveryRank) {
  const fs::path d = tempDir("outfile");
  std::ofstream(d / "run.in") << deck(50, "simulate time_steps 10\n");
  std::ofstream(d / "taken") << "a file, not a folder\n";
  const Result r = launch("run " + (d / "run.in").string() + " --quiet --out " + (d / "taken").string(), 2);
  EXPECT_EQ(r.code, 2) << r.output;  // not 124: no rank waits for the failed one
  EXPECT_NE(r.output.find("cannot write to the output folder"), std::string::npos) << r.output;
}

TEST(Faults, ReadOnlyOutputFolderEndsEveryRank) {
  if (!isRoot()) GTEST_SKIP() << "mounting a read-only tmpfs needs root";
  const fs::path d = tempDir("readonly");
  fs::create_directories(d / "ro");
  ASSERT_EQ(::mount("tmpfs", (d / "ro").c_str(), "tmpfs", MS_RDONLY, "size=1m"), 0);
  std::ofstream(d / "run.in") << deck(50, "simulate time_steps 10\n");
  const Result r = launch("run " + (d / "run.in").string() + " --quiet --out " + (d / "ro" / "out").string(), 2);
  ::umount((d / "ro").c_str());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("output folder"), std::string::npos) << r.output;
}

// A disk that fills during the run: the failed write names its file, the run ends with 2,
// and the last checkpoint that was written whole is still read by meltdem info.
TEST(Faults, FullDiskIsARuntimeFailureAndKeepsTheLastCheckpoint) {
  if (!isRoot()) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const fs::path d = tempDir("full");
  fs::create_directories(d / "small");
  ASSERT_EQ(::mount("tmpfs", (d / "small").c_str(), "tmpfs", 0, "size=4m"), 0);
  std::ofstream(d / "run.in") << deck(400, "write_to_terminal_timestep 1e-4\nrestart every_time 2e-4 file cp_%s.h5 keep 1000\n"
                                           "simulate time_steps 20000\n");
  const Result r = launch("run " + (d / "run.in").string() + " --quiet --out " + (d / "small").string(), 2, 300);
  std::vector<fs::path> whole;
  for (const auto& e : fs::directory_iterator(d / "small"))
    if (e.path().extension() == ".h5") whole.push_back(e.path());
  std::string infos;
  bool allRead = !whole.empty();
  for (const auto& p : whole) {
    const Result i = launch("info " + p.string());
    allRead = allRead && i.code == 0;
    infos += i.output;
  }
  ::umount((d / "small").c_str());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(r.output.find("No space left") != std::string::npos || r.output.find("disk is full") != std::string::npos ||
              r.output.find("cannot write") != std::string::npos)
      << r.output;
  EXPECT_TRUE(allRead) << "a checkpoint left behind is not readable:\n" << infos;
}

// A pipe (or a device) as an include, a mesh or a particle file: refused at the deck line
// that names it, at once. Read, it could block for ever (nobody writes to it) or give
// each rank other bytes (/dev/stdin on two ranks).
TEST(Faults, PipesAsIncludeMeshOrParticleFileAreRefused) {
  const fs::path d = tempDir("fifo");
  ASSERT_EQ(::mkfifo((d / "pipe").c_str(), 0600), 0);
  std::string csv = deck(50, "simulate time_steps 10\n");
  csv.replace(csv.find("insertion"), csv.find('\n', csv.find("insertion")) - csv.find("insertion"), "read_particles file pipe template b");
  std::string mesh = deck(50, "simulate time_steps 10\n");
  mesh.replace(mesh.find("primitive_wall"), mesh.find('\n', mesh.find("primitive_wall")) - mesh.find("primitive_wall"),
               "mesh id floor file pipe material m");
  struct Case {
    const char* name;
    std::string text, at, says;
  };
  const std::vector<Case> cases = {
      {"include", "include pipe\n" + deck(50, "simulate time_steps 10\n"), "run.in:1:", "is not a regular file (a pipe)"},
      {"stdin", "include /dev/stdin\n" + deck(50, "simulate time_steps 10\n"), "run.in:1:", "is not a regular file"},
      {"csv", csv, "run.in:9:", "is not a regular file (a pipe)"},
      {"mesh", mesh, "run.in:5:", "not a regular file"},
  };
  for (const Case& c : cases) {
    std::ofstream(d / "run.in") << c.text;
    // The mesh is read at set-up, which a run on 2 ranks also goes through.
    std::vector<std::string> how = {"check " + (d / "run.in").string()};
    if (std::string(c.name) == "mesh") how.push_back("run " + (d / "run.in").string() + " --quiet --out " + (d / "o").string());
    for (const std::string& args : how) {
      const Result r = launch(args, args[0] == 'r' ? 2 : 1, 30);
      EXPECT_EQ(r.code, 1) << c.name << " " << args << "\n" << r.output;
      EXPECT_NE(r.output.find(c.at), std::string::npos) << c.name << "\n" << r.output;
      EXPECT_NE(r.output.find(c.says), std::string::npos) << c.name << "\n" << r.output;
    }
  }
}

// A checkpoint damaged value by value: each is an input error naming what is wrong (exit 1),
// never a crash (rc 139) or a silent run.
TEST(Faults, CorruptedCheckpointValuesAreRefused) {
  const fs::path d = tempDir("corrupt");
  std::ofstream(d / "run.in") << deck(50, "simulate time_steps 20\nwrite_restart good.h5\nsimulate time_steps 20\n");
  ASSERT_EQ(launch("run " + (d / "run.in").string() + " --quiet --out " + d.string()).code, 0);
  struct Case {
    const char* name;
    std::function<void(const fs::path&)> damage;
    const char* says;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {"material", [](const fs::path& f) { poke<std::int64_t>(f, "particles/material", H5T_NATIVE_INT64, 3, 7); }, "material index 7"},
      {"material_negative", [](const fs::path& f) { poke<std::int64_t>(f, "particles/material", H5T_NATIVE_INT64, 0, -1); },
       "material index -1"},
      {"x_nan", [&](const fs::path& f) { poke<double>(f, "particles/x", H5T_NATIVE_DOUBLE, 5, nan); }, "non-finite"},
      {"x_far", [](const fs::path& f) { poke<double>(f, "particles/x", H5T_NATIVE_DOUBLE, 5, 5.0); }, "outside the deck's simulation_domain"},
      {"time_nan", [&](const fs::path& f) { poke<double>(f, "state/time", H5T_NATIVE_DOUBLE, 0, nan); }, "not a valid clock"},
      {"command_far", [](const fs::path& f) { poke<std::int64_t>(f, "state/int/command_index", H5T_NATIVE_INT64, 0, 1000); },
       "does not point into its deck"},
      {"command_negative", [](const fs::path& f) { poke<std::int64_t>(f, "state/int/command_index", H5T_NATIVE_INT64, 0, -1); },
       "does not point into its deck"},
      {"radius", [](const fs::path& f) { poke<double>(f, "particles/radius", H5T_NATIVE_DOUBLE, 2, -1.0); }, "radius"},
  };
  for (const Case& c : cases) {
    const fs::path f = d / (std::string(c.name) + ".h5");
    fs::copy_file(d / "good.h5", f, fs::copy_options::overwrite_existing);
    c.damage(f);
    const Result r = launch("resume " + f.string() + " --quiet --out " + (d / c.name).string(), 2);
    EXPECT_EQ(r.code, 1) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.name << "\n" << r.output;
  }
  EXPECT_EQ(launch("resume " + (d / "good.h5").string() + " --quiet --out " + (d / "good").string(), 2).code, 0);
}

TEST(Faults, ReadRestartIntoASmallerDomainIsRefused) {
  const fs::path d = tempDir("domain");
  std::ofstream(d / "write.in") << deck(50, "simulate time_steps 10\nwrite_restart state.h5\n");
  ASSERT_EQ(launch("run " + (d / "write.in").string() + " --quiet --out " + d.string()).code, 0);
  std::ofstream(d / "read.in") << "simulation_domain low (0,0,0) high (0.01,0.01,0.01)\n"
                                  "boundary_conditions x periodic y periodic z fixed\n"
                                  "materials {m}\n"
                                  "material_properties m density 2500 youngsModulus 5e6 poissonsRatio 0.25 "
                                  "coefficientRestitution 0.5 coefficientFriction 0.5\n"
                                  "simulation_timestep 1e-5\n"
                                  "read_restart " + (d / "state.h5").string() + "\n"
                                  "simulate time_steps 10\n";
  const Result r = launch("run " + (d / "read.in").string() + " --quiet --out " + (d / "o").string(), 2);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("read.in:6:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outside the deck's simulation_domain"), std::string::npos) << r.output;
}

namespace {

// Two beads of radius 1 mm touching with a 0.1 % overlap, gravity off; `material` ends the
// material_properties line and `tail` the deck.
std::string pairDeck(const std::string& material, const std::string& tail) {
  return "simulation_domain low (0,0,0) high (0.02,0.02,0.03)\n"
         "boundary_conditions x periodic y periodic z fixed\n"
         "materials {m}\n"
         "material_properties m density 2500 youngsModulus 5e6 poissonsRatio 0.25 coefficientRestitution 0.5 "
         "coefficientFriction 0.5" + material + "\n"
         "particle_template id b material m radius 0.001\n"
         "create_particle template b position (0.01,0.01,0.01)\n"
         "create_particle template b position (0.01,0.01,0.011998)\n"
         "simulation_timestep 1e-5\n" + tail;
}

// The first number after `after` in text (NaN when there is none).
double numberAfter(const std::string& text, const std::string& after) {
  const auto at = text.find(after);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + after.size(), nullptr);
}

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string summaryChecksum(const fs::path& out) {
  const std::string s = readText(out / "summary.json");
  const auto at = s.find("\"checksum\": \"");
  return at == std::string::npos ? std::string() : s.substr(at + 13, s.find('"', at + 13) - at - 13);
}

}  // namespace

// The heat sub-cycle count of a conductivity of 1e5 W/(m K) and a specific heat of 8e-10
// J/(kg K) (as fast as 1e17 and 800) is about 1e10, beyond an int: it is refused before step
// 1 at enable_heat_transfer, with the count and the remedy. The count is checked against
// physics the code does not compute this way: the sub-step is proportional to the heat
// capacity over the contact conductance, so a specific heat of 8e-10 needs ten times the
// sub-steps of 8e-9 (to 1e-6 relative: the ceiling adds at most one sub-step in ~1e9).
TEST(Faults, HeatSubCycleCountBeyondAnIntIsRefusedAtTheDeck) {
  const fs::path d = tempDir("subcycles");
  double counts[2] = {0, 0};
  const char* cp[2] = {"8e-10", "8e-9"};
  for (int c = 0; c < 2; ++c) {
    const std::string in = (d / ("k" + std::to_string(c) + ".in")).string();
    std::ofstream(in) << pairDeck(std::string(" thermalConductivity 1e5 thermalCapacity ") + cp[c],
                                  "enable_heat_transfer initial_particle_temperature 300\nsimulate time_steps 10\n");
    const Result r = launch("run " + in + " --quiet --out " + (d / ("o" + std::to_string(c))).string(), 2);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(".in:9:1: error: heat conduction"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("lower thermalConductivity"), std::string::npos) << r.output;
    counts[c] = numberAfter(r.output, "would need ");
  }
  EXPECT_GT(counts[0], 2147483647.0) << "the count must be the real one, not a wrapped int";
  EXPECT_NEAR(counts[0] / counts[1], 10.0, 1e-5);
}

// A ghost cutoff wider than a subdomain (processors 1 1 2 over a 10 mm box: 5 mm slabs) was
// a runtime failure of the first rebuild, exit 2, without a location, even from check, and
// its message called the cutoff "2 x largest radius + skin" when radiation set it. Now both
// are input errors before step 1: radiation's max_relative_radius 40 (a 40.9 mm cutoff) at
// enable_heat_transfer's line, with the largest R that fits (the cutoff 2 r + skin + (R - 2)
// r + (R + 2) 0.01 r = 5 mm gives R = 4.43 for r = 1 mm and the 0.5 mm skin), which then
// runs; beads of r = 3 mm alone (a 7.5 mm cutoff) at the simulate line, the remedy the ranks.
TEST(Faults, AGhostCutoffWiderThanASubdomainIsRefusedAtTheLineThatSetsIt) {
  const fs::path d = tempDir("cutoff");
  auto box = [](const std::string& r, const std::string& heat) {
    return "simulation_domain low (0,0,0) high (0.01,0.01,0.01)\nmaterials {m}\n"
           "material_properties m density 7800 youngsModulus 1e7 poissonsRatio 0.3 coefficientRestitution 0.5 "
           "coefficientFriction 0.5 thermalConductivity 30 thermalCapacity 500 emissivity 0.5\n" +
           heat + "particle_template id p material m radius " + r + "\nprocessors 1 1 2\n"
           "create_particle template p position (0.005,0.005,0.005)\nsimulation_timestep 1e-5\nsimulate time_steps 5\n";
  };
  const std::string rad = "enable_heat_transfer initial_particle_temperature 300 enable_radiation yes max_relative_radius ";
  std::ofstream(d / "wide.in") << box("0.001", rad + "40\n");
  std::ofstream(d / "fits.in") << box("0.001", rad + "4.43\n");
  std::ofstream(d / "big.in") << box("0.003", "");
  for (const char* how : {"check", "run"}) {
    const std::string out = std::string(how) == "run" ? " --quiet --out " + (d / "o").string() : "";
    Result r = launch(std::string(how) + " " + (d / "wide.in").string() + out, 2);
    EXPECT_EQ(r.code, 1) << how << "\n" << r.output;
    EXPECT_NE(r.output.find("wide.in:4:1: error: a subdomain is 0.005 m thin in z"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("radiation's reach 0.03842 m (its pairs to max_relative_radius 40 mean radii)"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("lower max_relative_radius to 4.43 or less"), std::string::npos) << r.output;
    r = launch(std::string(how) + " " + (d / "fits.in").string() + out, 2);
    EXPECT_EQ(r.code, 0) << how << "\n" << r.output;
    r = launch(std::string(how) + " " + (d / "big.in").string() + out, 2);
    EXPECT_EQ(r.code, 1) << how << "\n" << r.output;
    EXPECT_NE(r.output.find("big.in:8:1: error: a subdomain is 0.005 m thin in z"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("2 x the largest radius 0.003 m + the neighbor skin 0.0015 m"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("use fewer ranks along z"), std::string::npos) << r.output;
  }
}

// Numbers outside their physical range (config/physical_limits.hpp) are input errors at the
// number, with the range; sizes that make no sense for the run at their line.
TEST(Faults, ValuesOutsideTheirPhysicalRangeAreRefusedWhereWritten) {
  const fs::path d = tempDir("ranges");
  struct Case {
    const char* name;
    std::string deck;
    const char* at;    // file:line:col (or line:) of the report
    const char* says;
  };
  const std::string pair = pairDeck("", "simulate time_steps 10\n");
  auto replaced = [](std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  const std::vector<Case> cases = {
      {"density", replaced(pair, "density 2500", "density 1e308"), "density.in:4:", "'density' must be in (0, "},
      {"spin", replaced(pair, "position (0.01,0.01,0.01)", "position (0.01,0.01,0.01) angular_velocity (1e300,0,0)"),
       "spin.in:6:", "angular_velocity' must be in"},
      {"domain", replaced(pair, "low (0,0,0) high (0.02,0.02,0.03)", "low (-1e308,-1e308,-1e308) high (1e308,1e308,1e308)"),
       "domain.in:1:", "component 1 of low' must be in"},
      {"speed", replaced(pair, "position (0.01,0.01,0.01)", "position (0.01,0.01,0.01) velocity (0,0,-1e9)"), "speed.in:6:",
       "the speed of light"},
      {"skin", replaced(pair, "simulate", "neighbor_skin 1\nsimulate"), "skin.in:9:1:", "larger than the whole domain"},
      {"skin_periodic", replaced(pair, "simulate", "neighbor_skin 0.009\nsimulate"), "skin_periodic.in:9:1:",
       "use a neighbor_skin below 0.008"},
      {"same_place", replaced(pair, "0.011998", "0.01"), "same_place.in:9:1:", "created in one place"},
      {"in_wall", replaced(pair, "coefficientFriction 0.5\n", "coefficientFriction 0.5\nprimitive_wall id floor material m type plane normal_axis z offset 0.0102\n"),
       "in_wall.in:10:1:", "inside a wall"},
  };
  for (const Case& c : cases) {
    const fs::path in = d / (std::string(c.name) + ".in");
    std::ofstream(in) << c.deck;
    // One process: each is a check every rank makes alike (the collective path is above).
    const Result r = launch("run " + in.string() + " --quiet --out " + (d / c.name).string(), 1);
    EXPECT_EQ(r.code, 1) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find(c.at), std::string::npos) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.name << "\n" << r.output;
    EXPECT_EQ(r.output.find("-inf"), std::string::npos) << c.name << "\n" << r.output;
  }
  // The same bound for a particle file.
  std::ofstream(d / "far.csv") << "x,y,z\n0.01,0.01,1e300\n";
  std::ofstream(d / "csv.in") << replaced(pair, "create_particle template b position (0.01,0.01,0.01)\n", "read_particles file far.csv template b\n");
  const Result r = launch("check " + (d / "csv.in").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("far.csv:2:11:"), std::string::npos) << r.output;
}

// Output folders named by the deck are checked before step 1, at their command.
TEST(Faults, UnwritableDumpAndCheckpointFoldersAreFoundBeforeStepOne) {
  const fs::path d = tempDir("folders");
  std::ofstream(d / "taken") << "a file\n";
  const std::string pair = pairDeck("", "");
  std::ofstream(d / "dump.in") << pair << "output_settings folder " << (d / "taken" / "dumps").string() << "\nsimulate time_steps 10\n";
  Result r = launch("run " + (d / "dump.in").string() + " --quiet --out " + (d / "o1").string(), 2);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("dump.in:9:1: error: cannot write particle dumps into the folder"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  std::ofstream(d / "cp.in") << pair << "restart every_time 5e-5 file " << (d / "taken" / "cp_%s.h5").string()
                             << "\nsimulate time_steps 10\n";
  r = launch("run " + (d / "cp.in").string() + " --quiet --out " + (d / "o2").string(), 2);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("cp.in:9:1: error: cannot write checkpoints into the folder"), std::string::npos) << r.output;
  // A missing (creatable) checkpoint folder is created, not met at the first checkpoint.
  std::ofstream(d / "sub.in") << pair << "restart every_time 5e-5 file later/cp_%s.h5\nsimulate time_steps 10\n";
  r = launch("run " + (d / "sub.in").string() + " --quiet --out " + (d / "o3").string(), 2);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::is_directory(d / "o3" / "later") && !fs::is_empty(d / "o3" / "later")) << r.output;
}

// A resume into the run's own --out: thermo.csv keeps the rows up to the checkpoint, marks
// the resume, and the rows after it are the resumed run's. Restarts are bit-identical, so
// the file then equals the straight run's row for row in every simulated column.
TEST(Faults, ResumeIntoItsOwnOutputContinuesThermoCsv) {
  const fs::path d = tempDir("append");
  std::ofstream(d / "run.in") << deck(50, "write_to_terminal_timestep 1e-4\nrestart every_time 4e-4 file cp_%s.h5 keep 10\n"
                                          "simulate time_steps 200\n");
  ASSERT_EQ(launch("run " + (d / "run.in").string() + " --quiet --out " + (d / "o").string(), 2).code, 0);
  const std::string straight = readText(d / "o" / "thermo.csv");
  // An interrupted run leaves rows after its last checkpoint, the last one cut short.
  std::ofstream(d / "o" / "thermo.csv", std::ios::app) << "0.5,99999,50,1";
  const Result r = launch("resume " + (d / "o" / "cp_80.h5").string() + " --quiet --out " + (d / "o").string(), 2);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string resumed = readText(d / "o" / "thermo.csv");
  // The rows without their two wall-clock columns (wall_s, steps_per_s: the last two).
  auto simulated = [](const std::string& csv, int& markers) {
    std::vector<std::string> rows;
    std::stringstream ss(csv);
    std::string line;
    markers = 0;
    while (std::getline(ss, line)) {
      if (!line.empty() && line[0] == '#') {
        ++markers;
        continue;
      }
      auto cut = line.rfind(',');
      cut = line.rfind(',', cut - 1);
      rows.push_back(line.substr(0, cut));
    }
    return rows;
  };
  int m0 = 0, m1 = 0;
  const auto a = simulated(straight, m0), b = simulated(resumed, m1);
  EXPECT_EQ(m0, 0);
  EXPECT_EQ(m1, 1) << resumed;
  EXPECT_NE(resumed.find("# resumed from " + (d / "o" / "cp_80.h5").string() + " at step 80\n"), std::string::npos) << resumed;
  EXPECT_EQ(a, b) << "straight:\n" << straight << "\nresumed:\n" << resumed;
}

// A deck with `processors 2 1 1` resumes on 1 and 4 ranks (re-decomposed, with a warning),
// and without its read_particles file: the checkpoint holds the particles. The end state
// is the straight run's (the checksum is the same on any rank count).
TEST(Faults, ResumeOnAnotherRankCountWithoutTheParticleFile) {
  const fs::path d = tempDir("ranks");
  std::ofstream(d / "beads.csv") << "x,y,z\n0.005,0.005,0.005\n0.015,0.015,0.005\n0.01,0.01,0.015\n";
  const std::string text = deck(1, "restart every_time 2e-4 file cp_%s.h5 keep 10\nsimulate time_steps 100\n");
  std::string withFile = text;
  withFile.replace(withFile.find("insertion"), withFile.find('\n', withFile.find("insertion")) - withFile.find("insertion"),
                   "read_particles file beads.csv template b");
  withFile.insert(withFile.find("materials"), "processors 2 1 1\n");
  std::ofstream(d / "run.in") << withFile;
  ASSERT_EQ(launch("run " + (d / "run.in").string() + " --quiet --out " + (d / "o").string(), 2).code, 0);
  const std::string straight = summaryChecksum(d / "o");
  ASSERT_FALSE(straight.empty());
  fs::rename(d / "beads.csv", d / "moved.csv");
  for (int ranks : {1, 4}) {
    const fs::path out = d / ("r" + std::to_string(ranks));
    const Result r = launch("resume " + (d / "o" / "cp_40.h5").string() + " --out " + out.string(), ranks);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("so the domain is decomposed as"), std::string::npos) << r.output;
    EXPECT_EQ(summaryChecksum(out), straight) << r.output;
  }
}

namespace {

// Starts a long run under mpirun on 2 ranks in the background, waits until it has written a
// checkpoint, then `signal_how` (a shell fragment using $P, mpirun's pid) signals it; the
// result is mpirun's exit code as a batch script sees it ($?).
Result signalledRun(const fs::path& d, const std::string& signalHow) {
  std::ofstream(d / "run.in") << deck(50, "restart every_time 1e-4 file cp_%s.h5 keep 3\nsimulate time_steps 100000000\n");
  const std::string clean =
      "env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') ";
  const std::string out = (d / "o").string();
  const std::string script =
      clean + "mpirun --allow-run-as-root --oversubscribe -np 2 " + meltdem::testsupport::meltdemBinary() + " run " +
      (d / "run.in").string() + " --quiet --out " + out + " & P=$!; " +
      // A watchdog: a hang fails the test (exit 124 below) instead of blocking CI. It holds
      // none of the test's pipes, and its sleep is ended with the run (CTest waits for every
      // process that holds one).
      "( exec </dev/null >/dev/null 2>&1; sleep 120 && touch " + (d / "hung").string() + " && kill -KILL $P ) & W=$!; "
      "for i in $(seq 600); do ls " + out + "/cp_*.h5 >/dev/null 2>&1 && break; sleep 0.1; done; " + signalHow +
      "; wait $P; rc=$?; pkill -P $W sleep; kill $W 2>/dev/null; [ -e " + (d / "hung").string() + " ] && rc=124; exit $rc";
  return shell("bash -c '" + [&] {
    std::string q;
    for (char c : script) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q;
  }() + "'");
}

std::vector<fs::path> filesLike(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(prefix, 0) == 0 && e.path().extension() == ".h5") v.push_back(e.path());
  return v;
}

}  // namespace

// What a batch script sees when a run is signalled (README, "Exit codes under faults"): the
// ranks write interrupted_STEP.h5 and exit 2. Signalled directly (as Slurm signals the
// tasks), mpirun passes the 2 on; signalled itself, Open MPI 4.1's mpirun exits 1 whatever
// the ranks returned, so summary.json's status is the reliable sign. Either way the
// checkpoint resumes.
TEST(Faults, SignalsEndTheRunWithACheckpointAndADocumentedExitCode) {
  struct Case {
    const char* name;
    std::string how;
    int code;
  };
  const std::vector<Case> cases = {
      {"ranks", "for c in $(pgrep -P $P); do kill -TERM $c; done", 2},
      {"mpirun_term", "kill -TERM $P", 1},
      {"mpirun_int", "kill -INT $P", 1},
  };
  for (const Case& c : cases) {
    const fs::path d = tempDir(std::string("signal_") + c.name);
    const Result r = signalledRun(d, c.how);
    EXPECT_EQ(r.code, c.code) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find("interrupted by a signal"), std::string::npos) << c.name << "\n" << r.output;
    EXPECT_NE(readText(d / "o" / "summary.json").find("\"status\": \"interrupted\""), std::string::npos) << c.name;
    const auto cps = filesLike(d / "o", "interrupted_");
    ASSERT_EQ(cps.size(), 1u) << c.name << "\n" << r.output;
    const Result resumed = launch("resume " + cps[0].string() + " --steps 5 --quiet --out " + (d / "o").string(), 2);
    EXPECT_EQ(resumed.code, 0) << c.name << "\n" << resumed.output;
  }
}

// A rank killed outright cannot write anything: mpirun ends the others in bounded time with
// a non-zero code (Open MPI 4.1: 137, 128 + SIGKILL), and the periodic checkpoints written
// before stay readable.
TEST(Faults, AKilledRankEndsTheRunAndLeavesTheCheckpoints) {
  const fs::path d = tempDir("killed");
  const Result r = signalledRun(d, "kill -KILL $(pgrep -P $P | head -1)");
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.code, 124) << "the other rank hung:\n" << r.output;
  std::printf("a killed rank: mpirun exits %d\n", r.code);
  const auto cps = filesLike(d / "o", "cp_");
  ASSERT_FALSE(cps.empty()) << r.output;
  for (const auto& p : cps) EXPECT_EQ(launch("info " + p.string()).code, 0) << p;
}

// The builtin fluid's grid is bounded (1e7 cells) and sized before it is allocated: a cell
// size that makes 1e13 cells, or a 1 km domain at the default cell size, is an input error
// at enable_cfd_coupling with the cell count and the memory, by `run` and by `check`. A grid
// that dwarfs the particles is reported before step 1.
TEST(Faults, BuiltinFluidGridsBeyondTheirBoundAreRefusedBeforeAllocation) {
  const fs::path d = tempDir("fluid");
  const std::string heat = " thermalConductivity 1 thermalCapacity 800";
  const std::string tail = "enable_heat_transfer initial_particle_temperature 300\n"
                           "enable_cfd_coupling fluid_temperature 350 heat_transfer_coefficient 10";
  std::ofstream(d / "tiny.in") << pairDeck(heat, tail + " cell_size 1e-6\nsimulate time_steps 10\n");
  std::string km = pairDeck(heat, tail + "\nsimulate time_steps 10\n");
  km.replace(km.find("high (0.02,0.02,0.03)"), 21, "high (1000,1000,1000)");
  std::ofstream(d / "km.in") << km;
  for (const char* name : {"tiny", "km"}) {
    const std::string in = (d / (std::string(name) + ".in")).string();
    for (const std::string& how : {"run " + in + " --quiet --out " + (d / name).string(), "check " + in}) {
      const Result r = launch(how, how[0] == 'r' ? 2 : 1, 60);
      EXPECT_EQ(r.code, 1) << how << "\n" << r.output;
      EXPECT_NE(r.output.find(std::string(name) + ".in:10:1: error: the builtin fluid grid"), std::string::npos) << how << "\n" << r.output;
      EXPECT_NE(r.output.find("MB on every rank, beyond the bound of 1e7 cells"), std::string::npos) << how << "\n" << r.output;
      EXPECT_NE(r.output.find("raise cell_size to at least"), std::string::npos) << how << "\n" << r.output;
    }
  }
  // 0.02 x 0.02 x 0.03 m of 1 um cells: 2e4 x 2e4 x 3e4 = 1.2e13 cells.
  const Result r = launch("check " + (d / "tiny.in").string(), 1, 60);
  EXPECT_NE(r.output.find("1.2e+13 cells (2e+04 x 2e+04 x 3e+04"), std::string::npos) << r.output;
  // A 1 m box for two beads at the default 8 mm cells: 125^3 cells, allowed but reported.
  std::string big = pairDeck(heat, tail + "\nsimulate time_steps 10\n");
  big.replace(big.find("high (0.02,0.02,0.03)"), 21, "high (1,1,1)");
  std::ofstream(d / "big.in") << big;
  const Result w = launch("check " + (d / "big.in").string(), 1, 60);
  EXPECT_EQ(w.code, 0) << w.output;
  EXPECT_NE(w.output.find("grid has 1.95e+06 cells for 2 particles"), std::string::npos) << w.output;
}
