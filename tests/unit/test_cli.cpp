// The meltdem command line as a user meets it: exit codes (0 ok, 1 input error, 2 runtime
// failure), messages that name deck:line:col, and the files a run leaves in --out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {
using meltdem::testsupport::Result;
Result run(const std::string& args) { return meltdem::testsupport::runMeltdem(args); }
fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_cli", name); }

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const char* kGoodDeck =
    "# two spheres\n"
    "simulation_domain low (-0.02,-0.02,-0.02) high (0.02,0.02,0.02)\n"
    "boundary_conditions x fixed y fixed z fixed\n"
    "materials {steel}\n"
    "material_properties steel density 7800 youngsModulus 2e11 poissonsRatio 0.3 &\n"
    "    coefficientRestitution 0.9 coefficientFriction 0.3\n"
    "particle_template id ball material steel radius 0.005\n"
    "create_particle template ball position (-0.0050005,0,0) velocity (0.5,0,0)\n"
    "create_particle template ball position (0.0050005,0,0) velocity (-0.5,0,0)\n"
    "variable dt equal 1e-8\n"
    "simulation_timestep ${dt}\n"
    "write_to_terminal_timestep 1e-5\n"
    "status_style {time,step,ke}\n"
    "simulate time 4e-5\n";
}  // namespace

TEST(Cli, VersionNamesMpiAndHdf5) {
  const Result r = run("version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("meltdem"), std::string::npos);
  EXPECT_NE(r.output.find("MPI:"), std::string::npos);
  EXPECT_NE(r.output.find("HDF5:"), std::string::npos);
}

// The commit comes from git, outside the binary: the one HEAD names when the test runs.
// Built from a checkout, the binary must name it (with "+dirty" for uncommitted changes),
// so a benchmark log or a checkpoint says which code produced it. A commit made after the
// last build fails this test until the next build, which is what the test is for.
TEST(Cli, VersionNamesTheCommitItWasBuiltFrom) {
  if (std::getenv("MELTDEM_BINARY")) GTEST_SKIP() << "an installed binary: its commit is not this checkout's";
  const std::string git = "git -C '" + std::string(MELTDEM_SOURCE_DIR) + "' ";
  Result head;
  {
    FILE* p = popen((git + "rev-parse --short=12 HEAD 2>/dev/null").c_str(), "r");
    ASSERT_NE(p, nullptr);
    char buf[128];
    while (std::fgets(buf, sizeof buf, p)) head.output += buf;
    head.code = pclose(p);
  }
  if (head.code != 0 || head.output.size() < 12) GTEST_SKIP() << "not a git checkout";
  const std::string commit = head.output.substr(0, 12);
  const Result r = run("version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("(git " + commit), std::string::npos)
      << "HEAD is " << commit << "; rebuild if you committed since the last build:\n" << r.output;
}

TEST(Cli, TopLevelVersionAndShortHelp) {
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0) << v.output;
  EXPECT_NE(v.output.find("HDF5:"), std::string::npos) << v.output;
  const Result h = run("-h");
  EXPECT_EQ(h.code, 0) << h.output;
  EXPECT_NE(h.output.find("Usage"), std::string::npos) << h.output;
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "run ", "check ", "version "}) {
    const Result r = run(std::string(sub) + "--help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub << r.output;
  }
  EXPECT_EQ(run("").code, 1);  // no subcommand is a usage error
}

TEST(Cli, RunWritesLogSummaryAndResolvedDeck) {
  const fs::path d = tempDir("run");
  write(d / "good.in", kGoodDeck);
  const Result r = run("run " + (d / "good.in").string() + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream csv(d / "out" / "thermo.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header, "time,step,ke");  // status_style's order and spelling
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_EQ(rows, 5);  // t = 0, 1e-5, 2e-5, 3e-5, 4e-5
  std::stringstream js;
  js << std::ifstream(d / "out" / "summary.json").rdbuf();
  for (const char* key : {"\"step\": 4000", "\"particles\": 2", "\"checksum\"", "\"runs\"", "\"wall_s\"", "\"particle_steps_per_s\""})
    EXPECT_NE(js.str().find(key), std::string::npos) << key << "\n" << js.str();
  std::stringstream resolved;
  resolved << std::ifstream(d / "out" / "deck.resolved").rdbuf();
  EXPECT_NE(resolved.str().find("simulation_timestep 1e-08"), std::string::npos) << resolved.str();
}

TEST(Cli, CheckReportsEveryErrorWithLocation) {
  const fs::path d = tempDir("check");
  std::string deck = kGoodDeck;
  deck.replace(deck.find("youngsModulus"), 13, "youngModulus");          // line 5
  deck.replace(deck.find("radius 0.005"), 12, "radius -0.005");          // line 7
  write(d / "bad.in", deck);
  const Result r = run("check " + (d / "bad.in").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("bad.in:5:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("youngsModulus"), std::string::npos) << r.output;  // did you mean
  EXPECT_NE(r.output.find("bad.in:7:"), std::string::npos) << r.output;
  EXPECT_EQ(run("check " + (d / "missing.in").string()).code, 1);
  write(d / "good.in", kGoodDeck);
  EXPECT_EQ(run("check " + (d / "good.in").string()).code, 0);
}

TEST(Cli, TimestepAboveRayleighTimeIsRefusedBeforeStepOne) {
  const fs::path d = tempDir("dt");
  std::string deck = kGoodDeck;
  deck.replace(deck.find("1e-8"), 4, "1e-5");  // Rayleigh time of this steel ball: 5.4 us
  write(d / "dt.in", deck);
  const Result r = run("run " + (d / "dt.in").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("dt.in:11:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Rayleigh"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
}

// One validation path: whatever `run` refuses before its first step, `check` refuses with
// the same message (it carries out the set-up and stops before each simulate's steps).
TEST(Cli, CheckRefusesWhatRunRefusesBeforeStepOne) {
  const fs::path d = tempDir("checkrun");
  struct Case {
    const char* name;
    std::string from, to, where;
  };
  const std::vector<Case> cases = {
      {"rayleigh", "simulation_timestep ${dt}", "simulation_timestep 1e-5", ":11:"},
      {"column", "status_style {time,step,ke}", "status_style {time,step,molten_mass}", ":13:"},
      {"dump", "status_style", "output_settings folder dumps particle_properties {temperature}\nstatus_style", ":13:"},
      {"same_place", "position (0.0050005,0,0)", "position (-0.0050005,0,0)", ":14:"},
      {"skin", "status_style", "neighbor_skin 1e-9\nstatus_style", ":15:"},
  };
  for (const Case& c : cases) {
    std::string deck = kGoodDeck;
    ASSERT_NE(deck.find(c.from), std::string::npos) << c.name;
    deck.replace(deck.find(c.from), c.from.size(), c.to);
    const fs::path file = d / (std::string(c.name) + ".in");
    write(file, deck);
    const Result checked = run("check " + file.string());
    const Result ran = run("run " + file.string() + " --out " + (d / c.name).string());
    EXPECT_EQ(checked.code, 1) << c.name << "\n" << checked.output;
    EXPECT_EQ(ran.code, 1) << c.name << "\n" << ran.output;
    EXPECT_NE(checked.output.find(std::string(c.name) + ".in" + c.where), std::string::npos) << c.name << "\n" << checked.output;
    const auto firstError = [](const std::string& out) {
      const auto b = out.find("error:");
      return b == std::string::npos ? std::string("no error") : out.substr(b, out.find('\n', b) - b);
    };
    EXPECT_EQ(firstError(checked.output), firstError(ran.output)) << c.name;
  }
}

TEST(Cli, RuntimeFailureExitsTwoAndNamesTheParticles) {
  const fs::path d = tempDir("overlap");
  // A very soft ball hitting another at 60 m/s overlaps by far more than half its radius.
  std::string deck = kGoodDeck;
  deck.replace(deck.find("2e11"), 4, "1e5");
  deck.replace(deck.find("velocity (0.5,0,0)"), 18, "velocity (30,0,0)");
  deck.replace(deck.find("velocity (-0.5,0,0)"), 19, "velocity (-30,0,0)");
  deck.replace(deck.find("simulate time 4e-5"), 18, "simulate time 4e-4");
  write(d / "soft.in", deck);
  const Result r = run("run " + (d / "soft.in").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("overlap"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle 1"), std::string::npos) << r.output;
}

TEST(Cli, MeltingRemnantsBelowTheRayleighLimitAreWarnedWithTheRadiusThatFixesIt) {
  // Ice (E = 5 MPa, nu = 0.3, rho = 917), dt = 1e-5 s. The Rayleigh time
  // t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766) is proportional to r, so the radius at
  // which dt is rayleigh_fraction (0.2) of t_R is r = 0.2^-1 dt (0.1631 nu + 0.8766) /
  // (pi sqrt(rho / G)) = 0.6755 mm, computed here by hand from the formula.
  const double G = 5e6 / (2 * 1.3), rOk = 1e-5 * (0.1631 * 0.3 + 0.8766) / (0.2 * M_PI * std::sqrt(917 / G));
  ASSERT_NEAR(rOk, 6.755e-4, 1e-6);
  const fs::path d = tempDir("remnant");
  const std::string deck =
      "simulation_domain low (-0.01,-0.01,-0.01) high (0.01,0.01,0.01)\n"
      "boundary_conditions x fixed y fixed z fixed\n"
      "materials {ice}\n"
      "material_properties ice density 917 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.3 &\n"
      "    coefficientFriction 0.5 thermalConductivity 2.2 thermalCapacity 2100 latentHeat 334000 Tmelt 273.15\n"
      "enable_heat_transfer initial_particle_temperature 263 id heat\n"
      "enable_particle_melting MINIMUM\n"
      "particle_template id ball material ice radius 0.002\n"
      "create_particle template ball position (0,0,0)\n"
      "simulation_timestep 1e-5\n"
      "simulate time 1e-4\n";
  auto withMinimum = [&](const std::string& m) {
    std::string t = deck;
    t.replace(t.find("MINIMUM"), 7, m);
    return t;
  };
  write(d / "small.in", withMinimum("minimum_volume 1e-11"));  // r = 0.134 mm
  const Result r = run("run " + (d / "small.in").string() + " --out " + (d / "o1").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("small.in:7:1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("threshold radius"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("raise minimum_radius to 0.000675"), std::string::npos) << r.output;
  write(d / "large.in", withMinimum("minimum_radius 0.0007"));
  const Result ok = run("run " + (d / "large.in").string() + " --out " + (d / "o2").string());
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(ok.output.find("threshold radius"), std::string::npos) << ok.output;
}

// A run that melts away: the temperatures of an empty run are empty fields (NaN for pandas),
// not 0 K, and the particle-step rate counts the particle-steps done, not the particles left
// (0) times the steps. Reference: the particle counts of the log rows (every 5,000 steps),
// integrated by the trapezoid rule; the rate x wall time agrees within 25 % (the count
// falls between rows).
TEST(Cli, MeltedAwayRunLogsNoTemperatureAndCountsItsParticleSteps) {
  const fs::path d = tempDir("meltaway");
  const Result r = run("run " + std::string(MELTDEM_SOURCE_DIR) + "/tests/paraview/melt_away.in --quiet --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream csv(d / "thermo.csv");
  std::string header, row, last;
  std::getline(csv, header);
  auto column = [&](const std::string& name) {
    int k = 0;
    for (std::size_t at = 0, next; ; at = next + 1, ++k) {
      next = header.find(',', at);
      if (header.substr(at, next - at) == name) return k;
      if (next == std::string::npos) return -1;
    }
  };
  auto field = [](const std::string& line, int k) {
    std::size_t at = 0;
    for (int i = 0; i < k; ++i) at = line.find(',', at) + 1;
    return line.substr(at, line.find(',', at) - at);
  };
  const int cStep = column("step"), cN = column("particles"), cT = column("id_heat.mean_temperature");
  ASSERT_GE(cT, 0) << header;
  double particleSteps = 0, prevStep = 0, prevN = -1;
  while (std::getline(csv, row)) {
    const double step = std::stod(field(row, cStep)), n = std::stod(field(row, cN));
    if (prevN >= 0) particleSteps += 0.5 * (n + prevN) * (step - prevStep);
    prevStep = step, prevN = n;
    last = row;
  }
  ASSERT_EQ(prevN, 0) << "the deck must melt every particle";
  EXPECT_EQ(field(last, cT), "") << last;
  std::stringstream js;
  js << std::ifstream(d / "summary.json").rdbuf();
  const std::string s = js.str();
  const auto num = [&](const std::string& key) { return std::stod(s.substr(s.find("\"" + key + "\": ") + key.size() + 4)); };
  const double rate = num("particle_steps_per_s"), wall = num("wall_s");
  ASSERT_GT(rate, 0) << s;
  // wall_s covers the whole process; the rate covers the simulate commands only.
  EXPECT_NEAR(rate * wall / particleSteps, 1.0, 0.25) << s;
}

// The progress line covers the whole deck (two simulate commands of 2,000 steps: the first
// ends at 50 %), with the rates beside it; meltdem.log holds it even under --quiet.
TEST(Cli, ProgressCoversTheWholeDeckAndShowsTheRates) {
  const fs::path d = tempDir("progress");
  std::string deck = kGoodDeck;
  deck.replace(deck.find("simulate time 4e-5"), 18, "simulate time_steps 2000\nsimulate time_steps 2000");
  write(d / "two.in", deck);
  const Result r = run("run " + (d / "two.in").string() + " --quiet --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::stringstream log;
  log << std::ifstream(d / "out" / "meltdem.log").rdbuf();
  const std::string t = log.str();
  EXPECT_NE(t.find("[ 50.0%] time 2e-05  step 2000"), std::string::npos) << t;
  EXPECT_NE(t.find("[100.0%] time 4e-05  step 4000"), std::string::npos) << t;
  EXPECT_NE(t.find(" steps/s  "), std::string::npos) << t;
  EXPECT_NE(t.find(" particle-steps/s  ETA "), std::string::npos) << t;
}

// A hopper that discharges loses particles at every rebuild: the log names the first loss
// and sums the rest once, at the end of the simulate, with the same total as summary.json.
TEST(Cli, ParticlesLeavingThroughTheFloorAreSummedNotListed) {
  const fs::path d = tempDir("lost");
  const Result r =
      run("run " + std::string(MELTDEM_SOURCE_DIR) + "/inputs/hopper_stream.in --quiet --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream log(d / "out" / "meltdem.log");
  std::string line, last;
  int lines = 0;
  while (std::getline(log, line))
    if (line.find("left through") != std::string::npos) ++lines, last = line;
  EXPECT_EQ(lines, 2) << last;
  std::stringstream js;
  js << std::ifstream(d / "out" / "summary.json").rdbuf();
  const std::string s = js.str();
  const auto at = s.find("\"lost_particles\": ");
  ASSERT_NE(at, std::string::npos) << s;
  const std::string total = s.substr(at + 18, s.find(',', at) - at - 18);
  EXPECT_GT(std::stoll(total), 100);
  EXPECT_NE(last.find(" " + total + " particle(s) left through fixed boundaries during this simulate"), std::string::npos) << last;
}
