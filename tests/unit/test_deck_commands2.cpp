// The parallel, fluid, restart and output commands: every field from a good deck, then
// every error class of each with its exact file:line:col, one diagnostic per bad word.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "deck/deck.hpp"

namespace {

using namespace meltdem;
namespace fs = std::filesystem;

// A folder holding the files the decks refer to: ckpt/start.h5, p.csv, and a directory
// named dir.h5. Created once for the whole executable, removed at the end.
class Files : public ::testing::Environment {
 public:
  static fs::path dir() {
    static const fs::path d = fs::temp_directory_path() / ("meltdem_deck_cmd2_" + std::to_string(::getpid()));
    return d;
  }
  void SetUp() override {
    fs::remove_all(dir());
    fs::create_directories(dir() / "ckpt");
    fs::create_directories(dir() / "dir.h5");
    std::ofstream(dir() / "ckpt/start.h5") << "not really HDF5: only existence is checked\n";
    std::ofstream(dir() / "p.csv") << "x,y,z\n0.5,0.5,0.5\n";
  }
  void TearDown() override { fs::remove_all(dir()); }
};
[[maybe_unused]] ::testing::Environment* const kFiles = ::testing::AddGlobalTestEnvironment(new Files);

io::Deck parse(const std::string& text) { return io::parseDeckString(text, "deck.in", Files::dir().string(), {}); }

std::vector<Diagnostic> errorsOf(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

std::string all(const std::vector<Diagnostic>& ds) { return ds.empty() ? "no error" : InputError(ds).what(); }

void expectOne(const std::string& text, const std::string& loc, std::initializer_list<std::string> words) {
  const auto ds = errorsOf(text);
  ASSERT_EQ(ds.size(), 1u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), loc) << ds[0].format();
  for (const auto& w : words)
    EXPECT_NE(ds[0].format().find(w), std::string::npos) << "missing '" << w << "' in " << ds[0].format();
}

void expectNone(const std::string& text) {
  const auto ds = errorsOf(text);
  EXPECT_TRUE(ds.empty()) << all(ds);
}

// Four lines: errors in appended text start at line 5.
const std::string kPre =
    "simulation_domain low (0,0,0) high (1,1,1)\n"
    "materials {steel}\n"
    "material_properties steel density 7800 youngsModulus 2e11 poissonsRatio 0.3 "
    "coefficientRestitution 0.9 coefficientFriction 0.5\n"
    "simulation_timestep 1e-6\n";
// Five lines: kPre and a heat transfer (appended text starts at line 6).
const std::string kHeat = kPre + "enable_heat_transfer initial_particle_temperature 300\n";
// Seven lines: kHeat, a region `box` and a template `t` (appended text starts at line 8).
const std::string kHeatBox = kHeat +
                             "region id box type block low (0,0,0) high (1,1,1)\n"
                             "particle_template id t material steel radius 0.01\n";
const std::string kCfd = "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 10\n";

// ---------------------------------------------------------------- a good deck

const std::string kGood =
    "processors 2 1 3\n"                                                               // 1
    "balance every 100 threshold 1.5 weight contacts\n"                                // 2
    "simulation_domain low (0,0,0) high (1,1,1)\n"                                     // 3
    "materials {steel}\n"                                                              // 4
    "material_properties steel density 7800 youngsModulus 2e11 poissonsRatio 0.3 "     // 5
    "coefficientRestitution 0.9 coefficientFriction 0.5\n"
    "simulation_timestep 1e-6\n"                                                       // 6
    "region id box type block low (0,0,0) high (1,1,0.5)\n"                            // 7
    "enable_heat_transfer initial_particle_temperature 300\n"                          // 8
    "enable_particle_melting minimum_volume 1e-11 enable_liquid_solidification yes\n"  // 9
    "read_restart ckpt/start.h5\n"                                                     // 10
    "set particle_property temperature 350 region box\n"                               // 11
    "set particle_property heat_source -0.5\n"                                         // 12
    "enable_cfd_coupling model builtin fluid_temperature 400 ranz_marshall fluid_conductivity 0.6 &\n"  // 13
    "   fluid_viscosity 1e-3 fluid_density 1000 fluid_heat_capacity 4180 fluid_velocity (0,0,-0.1) &\n"
    "   cell_size 0.05 initial_liquid_mass 0.002 cell_heat_capacity 10\n"
    "write_restart out/final.h5\n"                                                     // 16
    "restart every_time 0.01 file ck_%s.h5 keep 3\n"                                   // 17
    "output_settings folder dumps write_particles no particle_properties {temperature, radius} every_time 0.005\n"  // 18
    "simulate time 0.1\n";                                                             // 19

// Defaults: every optional keyword left out.
const std::string kDefaults = kPre +
                              "processors 1 1 1\n"
                              "balance every 7\n"
                              "enable_heat_transfer initial_particle_temperature 300\n"
                              "enable_cfd_coupling fluid_temperature 290 heat_transfer_coefficient 25\n"
                              "restart every_time 1 file a_%s.h5\n"
                              "output_settings folder out\n";

template <class T>
const T& nth(const io::Deck& d, int n = 0) {
  for (const auto& c : d.commands)
    if (auto* t = std::get_if<T>(&c))
      if (n-- == 0) return *t;
  throw std::runtime_error("no such command");
}

TEST(DeckCommands2, GoodDeckParses) {
  const auto ds = errorsOf(kGood);
  ASSERT_TRUE(ds.empty()) << all(ds);
  EXPECT_EQ(parse(kGood).commands.size(), 17u);  // 19 lines, one continued over three
}

TEST(DeckCommands2, ProcessorsAndBalance) {
  const auto d = parse(kGood);
  const auto& p = nth<cmd::Processors>(d);
  EXPECT_EQ(p.loc.str(), "deck.in:1:1");
  EXPECT_EQ(p.grid, (std::array<int, 3>{2, 1, 3}));
  const auto& b = nth<cmd::Balance>(d);
  EXPECT_EQ(b.loc.str(), "deck.in:2:1");
  EXPECT_EQ(b.every, 100);
  EXPECT_DOUBLE_EQ(b.threshold, 1.5);
  EXPECT_TRUE(b.weightContacts);
  const auto dd = parse(kDefaults);
  EXPECT_EQ(nth<cmd::Processors>(dd).grid, (std::array<int, 3>{1, 1, 1}));
  EXPECT_EQ(nth<cmd::Balance>(dd).every, 7);
  EXPECT_DOUBLE_EQ(nth<cmd::Balance>(dd).threshold, 1.1);
  EXPECT_FALSE(nth<cmd::Balance>(dd).weightContacts);
  EXPECT_FALSE(nth<cmd::Balance>(parse(kPre + "balance weight particles every 1\n")).weightContacts);
}

TEST(DeckCommands2, SetParticleProperty) {
  const auto d = parse(kGood);
  const auto& t = nth<cmd::SetParticleProperty>(d, 0);
  EXPECT_EQ(t.loc.str(), "deck.in:11:1");
  EXPECT_EQ(t.property, cmd::ParticleProperty::Temperature);
  EXPECT_DOUBLE_EQ(t.value, 350);
  EXPECT_EQ(t.region, std::optional<std::string>("box"));
  const auto& q = nth<cmd::SetParticleProperty>(d, 1);
  EXPECT_EQ(q.loc.str(), "deck.in:12:1");
  EXPECT_EQ(q.property, cmd::ParticleProperty::HeatSource);
  EXPECT_DOUBLE_EQ(q.value, -0.5);
  EXPECT_FALSE(q.region.has_value());
}

TEST(DeckCommands2, EnableCfdCouplingRanzMarshall) {
  const auto d = parse(kGood);
  const auto& f = nth<cmd::EnableCfdCoupling>(d);
  EXPECT_EQ(f.loc.str(), "deck.in:13:1");
  EXPECT_DOUBLE_EQ(f.fluidTemperature, 400);
  EXPECT_EQ(f.htcModel, cmd::HeatTransferCoefficientModel::RanzMarshall);
  EXPECT_DOUBLE_EQ(f.heatTransferCoefficient, 0);
  EXPECT_DOUBLE_EQ(f.fluidConductivity, 0.6);
  EXPECT_DOUBLE_EQ(f.fluidViscosity, 1e-3);
  EXPECT_DOUBLE_EQ(f.fluidDensity, 1000);
  EXPECT_DOUBLE_EQ(f.fluidHeatCapacity, 4180);
  EXPECT_EQ(f.fluidVelocity, Vec3(0, 0, -0.1));
  EXPECT_EQ(f.cellSize, std::optional<double>(0.05));
  EXPECT_DOUBLE_EQ(f.initialLiquidMass, 0.002);
  EXPECT_EQ(f.cellHeatCapacity, std::optional<double>(10));
}

TEST(DeckCommands2, EnableCfdCouplingConstantDefaults) {
  const auto dd = parse(kDefaults);
  const auto& f = nth<cmd::EnableCfdCoupling>(dd);
  EXPECT_EQ(f.loc.str(), "deck.in:8:1");
  EXPECT_DOUBLE_EQ(f.fluidTemperature, 290);
  EXPECT_EQ(f.htcModel, cmd::HeatTransferCoefficientModel::Constant);
  EXPECT_DOUBLE_EQ(f.heatTransferCoefficient, 25);
  EXPECT_DOUBLE_EQ(f.fluidConductivity, 0);
  EXPECT_EQ(f.fluidVelocity, Vec3(0, 0, 0));
  EXPECT_FALSE(f.cellSize.has_value());
  EXPECT_DOUBLE_EQ(f.initialLiquidMass, 0);
  EXPECT_FALSE(f.cellHeatCapacity.has_value());
  // h = 0 is allowed (no particle-fluid exchange).
  EXPECT_DOUBLE_EQ(nth<cmd::EnableCfdCoupling>(parse(kHeat + "enable_cfd_coupling heat_transfer_coefficient 0 fluid_temperature 1\n"))
                       .heatTransferCoefficient, 0);
}

// fluid_heat_capacity: the per-cell capacity without ranz_marshall, the
// specific heat with it; both spellings of the per-cell capacity at once are refused.
TEST(DeckCommands2, FluidHeatCapacityMeaningFollowsRanzMarshall) {
  const std::string e = kHeat + "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 10 ";  // col 72
  const auto& perCell = nth<cmd::EnableCfdCoupling>(parse(e + "fluid_heat_capacity 25\n"));
  EXPECT_EQ(perCell.cellHeatCapacity, std::optional<double>(25));
  EXPECT_DOUBLE_EQ(perCell.fluidHeatCapacity, 0);
  expectOne(e + "cell_heat_capacity 25 fluid_heat_capacity 25\n", "deck.in:6:94",
            {"'fluid_heat_capacity' and 'cell_heat_capacity' both set the heat capacity per fluid cell", "keep one"});
  expectOne(e + "fluid_heat_capacity 0\n", "deck.in:6:92", {"'fluid_heat_capacity' must be in (0, 1e+33] J/K"});
  const auto& ranz = nth<cmd::EnableCfdCoupling>(parse(
      kHeat + "enable_cfd_coupling fluid_temperature 300 ranz_marshall fluid_conductivity 0.6 fluid_viscosity 1e-3 "
              "fluid_density 1000 fluid_heat_capacity 4180 fluid_velocity (0,0,0) cell_heat_capacity 7\n"));
  EXPECT_DOUBLE_EQ(ranz.fluidHeatCapacity, 4180);
  EXPECT_EQ(ranz.cellHeatCapacity, std::optional<double>(7));
}

TEST(DeckCommands2, RestartCommands) {
  const auto d = parse(kGood);
  const auto& r = nth<cmd::ReadRestart>(d);
  EXPECT_EQ(r.loc.str(), "deck.in:10:1");
  EXPECT_EQ(r.file, (Files::dir() / "ckpt/start.h5").lexically_normal().string());  // against the deck's folder
  const auto& w = nth<cmd::WriteRestart>(d);
  EXPECT_EQ(w.loc.str(), "deck.in:16:1");
  EXPECT_EQ(w.file, "out/final.h5");  // as written: the engine resolves it against --out
  const auto& p = nth<cmd::Restart>(d);
  EXPECT_EQ(p.loc.str(), "deck.in:17:1");
  EXPECT_DOUBLE_EQ(p.everyTime, 0.01);
  EXPECT_EQ(p.filePattern, "ck_%s.h5");
  EXPECT_EQ(p.keep, 3);
  const auto dd = parse(kDefaults);
  const auto& q = nth<cmd::Restart>(dd);
  EXPECT_EQ(q.filePattern, "a_%s.h5");
  EXPECT_EQ(q.keep, 2);
  // An absolute path stays as it is.
  const std::string abs = (Files::dir() / "ckpt/start.h5").string();
  EXPECT_EQ(nth<cmd::ReadRestart>(parse(kPre + "read_restart " + abs + "\n")).file, abs);
}

TEST(DeckCommands2, OutputSettings) {
  const auto d = parse(kGood);
  const auto& o = nth<cmd::OutputSettings>(d);
  EXPECT_EQ(o.loc.str(), "deck.in:18:1");
  EXPECT_EQ(o.folder, "dumps");
  EXPECT_FALSE(o.writeParticles);
  EXPECT_EQ(o.particleProperties, (std::vector<std::string>{"temperature", "radius"}));
  EXPECT_EQ(o.everyTime, std::optional<double>(0.005));
  const auto dd = parse(kDefaults);
  const auto& dflt = nth<cmd::OutputSettings>(dd);
  EXPECT_EQ(dflt.folder, "out");
  EXPECT_TRUE(dflt.writeParticles);
  EXPECT_TRUE(dflt.particleProperties.empty());
  EXPECT_FALSE(dflt.everyTime.has_value());
}

TEST(DeckCommands2, NewCommandsInDidYouMean) {
  expectOne(kPre + "procesors 2 2 1\n", "deck.in:5:1", {"unknown command 'procesors'", "did you mean 'processors'?"});
  expectOne(kPre + "read_restrat a.h5\n", "deck.in:5:1", {"did you mean 'read_restart'?"});
  expectOne(kPre + "enable_cfd_couplng\n", "deck.in:5:1", {"did you mean 'enable_cfd_coupling'?"});
  expectOne(kPre + "output_setings folder x\n", "deck.in:5:1", {"did you mean 'output_settings'?"});
  expectOne(kPre + "write_restrat x.h5\n", "deck.in:5:1", {"did you mean 'write_restart'?"});
  expectOne(kPre + "balence every 1\n", "deck.in:5:1", {"did you mean 'balance'?"});
}

// ---------------------------------------------------------------- processors

TEST(DeckCommands2, ProcessorsValues) {
  expectOne(kPre + "processors 0 1 1\n", "deck.in:5:12", {"'Px' must be in [1, 1048576], got '0'"});
  expectOne(kPre + "processors 2 x 1\n", "deck.in:5:14", {"expected an integer for 'Py', got 'x'"});
  expectOne(kPre + "processors 2 1 1.5\n", "deck.in:5:16", {"'Pz' must be a whole number, got '1.5'"});
  expectOne(kPre + "processors 2 2\n", "deck.in:5:1", {"processors needs three rank counts Px Py Pz, got 2"});
  expectOne(kPre + "processors\n", "deck.in:5:1", {"got 0"});
  expectOne(kPre + "processors 2 2 1 4\n", "deck.in:5:18", {"unexpected '4'", "takes 3 values"});
  expectOne(kPre + "processors (2,2,1)\n", "deck.in:5:12", {"not a vector", "processors 2 2 1"});
  expectOne(kPre + "processors 65536 65536 2\n", "deck.in:5:1", {"8589934592 ranks"});
  expectOne(kPre + "processors 2 1 1\nprocessors 2 1 1\n", "deck.in:6:1", {"processors given twice", "deck.in:5:1"});
}

TEST(DeckCommands2, ProcessorsBeforeParticlesRestartAndSimulate) {
  expectNone("processors 2 1 1\n" + kPre);  // before the domain is fine
  const std::string pre = kPre + "particle_template id t material steel radius 0.01\n";  // 5 lines
  expectOne(pre + "create_particle template t position (0.5,0.5,0.5)\nprocessors 2 1 1\n", "deck.in:7:1",
            {"processors must come before create_particle", "deck.in:6:1"});
  expectOne(pre + "read_particles file p.csv template t\nprocessors 2 1 1\n", "deck.in:7:1",
            {"processors must come before read_particles", "deck.in:6:1"});
  expectOne(pre + "region id box type block low (0,0,0) high (1,1,1)\n"
                  "particle_distribution id d templates {t} fractions {1}\n"
                  "insertion mode pack region box particle_distribution d target_particle_count 5\n"
                  "processors 2 1 1\n",
            "deck.in:9:1", {"processors must come before insertion", "deck.in:8:1"});
  expectOne(kPre + "read_restart ckpt/start.h5\nprocessors 2 1 1\n", "deck.in:6:1",
            {"processors must come before read_restart", "deck.in:5:1"});
  expectOne(kPre + "simulate time 1\nprocessors 2 1 1\n", "deck.in:6:1",
            {"processors must come before simulate", "deck.in:5:1"});
}

// ---------------------------------------------------------------- balance

TEST(DeckCommands2, BalanceErrors) {
  expectOne(kPre + "balance\n", "deck.in:5:1", {"missing the required keyword 'every'"});
  expectOne(kPre + "balance every 0\n", "deck.in:5:15", {"'every' must be in [1, "});
  expectOne(kPre + "balance every 2.5\n", "deck.in:5:15", {"'every' must be a whole number"});
  expectOne(kPre + "balance every 10 threshold 0.9\n", "deck.in:5:28", {"'threshold' must be >= 1, got '0.9'"});
  expectOne(kPre + "balance every 10 weight contact\n", "deck.in:5:25",
            {"invalid value 'contact' for 'weight'", "did you mean 'contacts'?"});
  expectOne(kPre + "balance evry 10\n", "deck.in:5:9", {"unknown keyword 'evry'", "did you mean 'every'?"});
  expectOne(kPre + "balance every 10 treshold 2\n", "deck.in:5:18", {"did you mean 'threshold'?"});
}

// ---------------------------------------------------------------- set particle_property

TEST(DeckCommands2, SetNeedsHeatTransfer) {
  expectOne(kPre + "set particle_property temperature 300\n", "deck.in:5:1",
            {"set particle_property needs an enable_heat_transfer command before it",
             "enable_heat_transfer initial_particle_temperature"});
  // After it is fine; a second offending line is not reported again.
  expectNone(kHeat + "set particle_property temperature 300\n");
  const auto ds = errorsOf(kPre + "set particle_property temperature 300\nset particle_property temperature 300\n");
  EXPECT_EQ(ds.size(), 1u) << all(ds);
}

TEST(DeckCommands2, SetValues) {
  expectOne(kHeat + "set particle_property temperature 0\n", "deck.in:6:35", {"'temperature' must be in (0, 1000000000] K, got '0'"});
  expectOne(kHeat + "set particle_property temperature -5\n", "deck.in:6:35", {"'temperature' must be in (0, 1000000000] K"});
  expectOne(kHeat + "set particle_property heat_source inf\n", "deck.in:6:35",
            {"expected a number for 'heat_source'", "NaN and infinity are not allowed"});
  expectNone(kHeat + "set particle_property heat_source 0\n");
  expectOne(kHeat + "set particle_property temperature\n", "deck.in:6:23", {"missing value for keyword 'temperature'"});
}

TEST(DeckCommands2, SetRegion) {
  expectOne(kHeatBox + "set particle_property temperature 300 region bx\n", "deck.in:8:46",
            {"undefined region 'bx'", "did you mean 'box'?"});
  expectOne(kHeat + "set particle_property temperature 300 region box\n", "deck.in:6:46",
            {"undefined region 'box'", "define it first"});
  expectNone(kHeatBox + "set particle_property region box heat_source 1e-3\n");
}

TEST(DeckCommands2, SetShape) {
  expectOne(kHeat + "set particle_propertie temperature 300\n", "deck.in:6:5",
            {"unknown 'set' target 'particle_propertie'", "did you mean 'particle_property'?"});
  expectOne(kHeat + "set velocity (1,2,3) 4 5\n", "deck.in:6:5",
            {"unknown 'set' target 'velocity'", "set particle_property temperature|heat_source"});
  expectOne(kHeat + "set temperature 300\n", "deck.in:6:5",
            {"missing 'particle_property' after 'set'", "found the keyword 'temperature'"});
  expectOne(kHeat + "set\n", "deck.in:6:1", {"missing 'particle_property' after 'set'"});
  expectOne(kHeat + "set particle_property\n", "deck.in:6:1", {"needs 'temperature T' or 'heat_source Q'"});
  expectOne(kHeat + "set particle_property heat_source 1 temperature 300\n", "deck.in:6:37",
            {"'temperature' or 'heat_source', not both"});
  expectOne(kHeat + "set particle_property temprature 300\n", "deck.in:6:23",
            {"unknown keyword 'temprature'", "did you mean 'temperature'?"});
  expectOne(kHeat + "set particle_property temperature 300 temperature 310\n", "deck.in:6:39",
            {"keyword 'temperature' given twice"});
}

// ---------------------------------------------------------------- enable_cfd_coupling

TEST(DeckCommands2, CfdOrderAndOnce) {
  expectOne(kPre + kCfd, "deck.in:5:1",
            {"enable_cfd_coupling needs an enable_heat_transfer command before it"});
  expectOne(kHeat + kCfd + kCfd, "deck.in:7:1", {"enable_cfd_coupling given twice", "deck.in:6:1"});
}

TEST(DeckCommands2, CfdValues) {
  const std::string e = kHeat + "enable_cfd_coupling ";  // keywords start at column 21
  expectOne(e + "model openfoam fluid_temperature 300 heat_transfer_coefficient 10\n", "deck.in:6:27",
            {"invalid value 'openfoam' for 'model'", "expected one of: builtin"});
  expectOne(e + "heat_transfer_coefficient 10\n", "deck.in:6:1",
            {"missing the required keyword 'fluid_temperature'"});
  expectOne(e + "fluid_temperature 0 heat_transfer_coefficient 10\n", "deck.in:6:39",
            {"'fluid_temperature' must be in (0, 1000000000] K"});
  expectOne(e + "fluid_temperature 300 heat_transfer_coefficient -1\n", "deck.in:6:69",
            {"'heat_transfer_coefficient' must be in [0, 1000000000] W/(m^2 K), got '-1'"});
  expectOne(e + "fluid_temperature 300 heat_transfer_coefficient 10 cell_size 0\n", "deck.in:6:82",
            {"'cell_size' must be in (0, 1000000] m"});
  expectOne(e + "fluid_temperature 300 heat_transfer_coefficient 10 initial_liquid_mass -1\n", "deck.in:6:92",
            {"'initial_liquid_mass' must be in [0, 1e+27] kg"});
  expectNone(e + "fluid_temperature 300 heat_transfer_coefficient 10 initial_liquid_mass 0\n");
  expectOne(e + "fluid_temperature 300 heat_transfer_coefficient 10 cell_heat_capacity 0\n", "deck.in:6:91",
            {"'cell_heat_capacity' must be in (0, 1e+33] J/K"});
  expectOne(e + "fluid_temperature 300 heat_transfer_coefficient 10 cell_size\n", "deck.in:6:72",
            {"missing value for keyword 'cell_size'"});
}

TEST(DeckCommands2, CfdHeatTransferModelChoice) {
  const std::string e = kHeat + "enable_cfd_coupling fluid_temperature 300 ";  // col 43 onwards
  const std::string ranz = "ranz_marshall fluid_conductivity 0.6 fluid_viscosity 1e-3 fluid_density 1000 "
                           "fluid_heat_capacity 4180 fluid_velocity (0,0,0)";
  expectOne(e + "\n", "deck.in:6:1", {"needs 'heat_transfer_coefficient H' or 'ranz_marshall ...'"});
  expectOne(e + "heat_transfer_coefficient 10 " + ranz + "\n", "deck.in:6:72",
            {"'heat_transfer_coefficient' or 'ranz_marshall', not both", "mutually exclusive"});
  expectOne(e + ranz + " heat_transfer_coefficient 10\n", "deck.in:6:168", {"not both"});
  // A misspelt choice is one error, not also "needs one of them".
  expectOne(e + "heat_transfer_coeficient 10\n", "deck.in:6:43",
            {"unknown keyword 'heat_transfer_coeficient'", "did you mean 'heat_transfer_coefficient'?"});
  expectOne(e + "ranz_marshal fluid_conductivity 0.6\n", "deck.in:6:43", {"did you mean 'ranz_marshall'?"});
}

TEST(DeckCommands2, CfdForceKeywords) {
  const std::string e = kHeat + "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 10 ";  // col 72 on
  // fluid_density turns the forces on, with or without ranz_marshall.
  expectNone(e + "fluid_density 1000\n");
  expectNone(e + "fluid_density 1000 fluid_viscosity 1e-3 fluid_velocity (0,0,0.1) liquid_level -0.5\n");
  // Without fluid_density the liquid only exchanges heat: its force keywords are refused.
  expectOne(e + "fluid_viscosity 1e-3\n", "deck.in:6:72",
            {"'fluid_viscosity' does not apply to enable_cfd_coupling without 'fluid_density'", "add 'fluid_density RHOF'"});
  expectOne(e + "liquid_level 0.2\n", "deck.in:6:72", {"'liquid_level' does not apply"});
  expectOne(e + "fluid_density 1000 liquid_level x\n", "deck.in:6:104", {"liquid_level"});
}

// The gas above the level: its temperature and h (or Ranz-Marshall with its properties).
TEST(DeckCommands2, CfdGasKeywords) {
  const std::string f = kHeat + "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 10 fluid_density 1000 ";
  const std::string l = f + "liquid_level 0 ";  // col 106 on
  expectNone(l + "gas_temperature 900 gas_heat_transfer_coefficient 30\n");
  expectNone(l + "gas_temperature 900 gas_ranz_marshall gas_conductivity 0.08 gas_viscosity 5e-5 gas_density 0.3 "
                 "gas_heat_capacity 1200 gas_velocity (0,0,1)\n");
  expectOne(f + "gas_temperature 900 gas_heat_transfer_coefficient 30\n", "deck.in:6:91",
            {"no liquid_level is given", "add 'liquid_level H'"});
  expectOne(l + "gas_temperature 900\n", "deck.in:6:106", {"needs 'gas_heat_transfer_coefficient HG' or 'gas_ranz_marshall"});
  expectOne(l + "gas_heat_transfer_coefficient 30\n", "deck.in:6:106",
            {"'gas_heat_transfer_coefficient' does not apply", "add 'gas_temperature TG'"});
  expectOne(l + "gas_temperature 900 gas_heat_transfer_coefficient 30 gas_density 0.3\n", "deck.in:6:159",
            {"'gas_density' does not apply to enable_cfd_coupling without 'gas_ranz_marshall'"});
  expectOne(l + "gas_temperature 900 gas_ranz_marshall gas_conductivity 0.08 gas_viscosity 5e-5 gas_density 0.3\n",
            "deck.in:6:126", {"'gas_ranz_marshall' needs the keyword 'gas_heat_capacity'"});
  expectOne(l + "gas_temperature 900 gas_heat_transfer_coefficient 30 gas_ranz_marshall\n", "deck.in:6:159",
            {"not both"});
  expectOne(l + "gas_temperature 0 gas_heat_transfer_coefficient 30\n", "deck.in:6:122", {"'gas_temperature' must be in (0, 1000000000] K"});
}

TEST(DeckCommands2, CfdBedAndLevelKeywords) {
  const std::string e = kHeat + "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 10 ";  // col 72 on
  const std::string f = e + "fluid_density 1000 ";                                                          // col 91 on
  expectNone(f + "fluid_viscosity 1e-3 drag_model di_felice liquid_level 0.05 liquid_cross_section 0.01\n");
  expectNone(f + "fluid_viscosity 1e-3 drag_model schiller_naumann\n");
  expectOne(f + "drag_model di_felice\n", "deck.in:6:91", {"drag_model needs fluid_viscosity", "add 'fluid_viscosity MU'"});
  expectOne(f + "fluid_viscosity 1e-3 drag_model felice\n", "deck.in:6:123", {"drag_model", "di_felice"});
  expectOne(f + "liquid_cross_section 0.01\n", "deck.in:6:91", {"no liquid_level is given", "add 'liquid_level H'"});
  expectOne(f + "liquid_level 0 liquid_cross_section 0\n", "deck.in:6:127", {"liquid_cross_section"});
  expectOne(e + "drag_model di_felice\n", "deck.in:6:72", {"'drag_model' does not apply"});
}

TEST(DeckCommands2, CfdRanzMarshallSubKeywords) {
  const std::string e = kHeat + "enable_cfd_coupling fluid_temperature 300 ranz_marshall ";  // col 57 onwards
  // Each missing sub-keyword is reported at ranz_marshall (column 43).
  expectOne(e + "fluid_conductivity 0.6 fluid_viscosity 1e-3 fluid_heat_capacity 4180 fluid_velocity (0,0,0)\n",
            "deck.in:6:43", {"'ranz_marshall' needs the keyword 'fluid_density'", "fluid_density a number > 0"});
  const auto ds = errorsOf(e + "\n");
  ASSERT_EQ(ds.size(), 5u) << all(ds);
  for (const auto& d : ds) EXPECT_EQ(d.loc.str(), "deck.in:6:43");
  EXPECT_NE(ds[4].message.find("fluid_velocity"), std::string::npos);
  const std::string ok = "fluid_viscosity 1e-3 fluid_density 1000 fluid_heat_capacity 4180 fluid_velocity (0,0,0)";
  expectOne(e + "fluid_conductivity 0 " + ok + "\n", "deck.in:6:76", {"'fluid_conductivity' must be in (0, 1000000] W/(m K)"});
  expectOne(e + "fluid_conductivity 0.6 fluid_viscosity -1 fluid_density 1000 fluid_heat_capacity 4180 "
                "fluid_velocity (0,0,0)\n",
            "deck.in:6:96", {"'fluid_viscosity' must be in (0, 1000000000000000] Pa s"});
  expectOne(e + "fluid_conductivity 0.6 fluid_viscosity 1e-3 fluid_density 0 fluid_heat_capacity 4180 "
                "fluid_velocity (0,0,0)\n",
            "deck.in:6:115", {"'fluid_density' must be in (0, 1000000000] kg/m^3"});
  expectOne(e + "fluid_conductivity 0.6 fluid_viscosity 1e-3 fluid_density 1000 fluid_heat_capacity 0 "
                "fluid_velocity (0,0,0)\n",
            "deck.in:6:140", {"'fluid_heat_capacity' must be in (0, 1000000] J/(kg K)"});
  expectOne(e + "fluid_conductivity 0.6 fluid_viscosity 1e-3 fluid_density 1000 fluid_heat_capacity 4180 "
                "fluid_velocity (0,0)\n",
            "deck.in:6:160", {"'fluid_velocity' needs 3 components"});
  expectOne(e + "fluid_conductivity 0.6 fluid_viscosity 1e-3 fluid_density 1000 fluid_heat_capacity 4180 "
                "fluid_velocity (0,0,nan)\n",
            "deck.in:6:165", {"component 3 of fluid_velocity", "NaN and infinity are not allowed"});
  // The flag takes no value.
  expectOne(kHeat + "enable_cfd_coupling fluid_temperature 300 ranz_marshall yes fluid_conductivity 0.6 " + ok + "\n",
            "deck.in:6:57", {"'ranz_marshall' takes no value, got 'yes'", "it is a flag"});
  // Sub-keywords without the flag.
  expectOne(kHeat + "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 10 fluid_conductivity 1\n",
            "deck.in:6:72", {"'fluid_conductivity' does not apply to enable_cfd_coupling without 'ranz_marshall'"});
  // Sub-keywords before the flag are accepted (keywords are in any order).
  expectNone(kHeat + "enable_cfd_coupling fluid_temperature 300 " + ok + " fluid_conductivity 1 ranz_marshall\n");
}

// ---------------------------------------------------------------- write_restart, restart

TEST(DeckCommands2, WriteRestartErrors) {
  expectOne(kPre + "write_restart final.hdf5\n", "deck.in:5:15",
            {"write_restart file 'final.hdf5' must end in .h5", "checkpoints are HDF5 files"});
  expectOne(kPre + "write_restart final.H5\n", "deck.in:5:15", {"must end in .h5"});
  expectOne(kPre + "write_restart\n", "deck.in:5:1", {"missing the file name FILE.h5 after 'write_restart'"});
  expectOne(kPre + "write_restart a.h5 b.h5\n", "deck.in:5:20", {"unexpected 'b.h5'", "takes 1 value"});
  expectOne(kPre + "write_restart (1,2)\n", "deck.in:5:15", {"expected a name for 'write_restart file'"});
}

TEST(DeckCommands2, RestartErrors) {
  expectOne(kPre + "restart every_time 0 file a_%s.h5\n", "deck.in:5:20", {"'every_time' must be > 0"});
  expectOne(kPre + "restart file a_%s.h5\n", "deck.in:5:1", {"missing the required keyword 'every_time'"});
  expectOne(kPre + "restart every_time 1\n", "deck.in:5:1", {"missing the required keyword 'file'"});
  expectOne(kPre + "restart every_time 1 file a.h5\n", "deck.in:5:27",
            {"restart 'file' 'a.h5' must contain %s exactly once, found 0", "restart_%s.h5"});
  expectOne(kPre + "restart every_time 1 file a_%s_%s.h5\n", "deck.in:5:27", {"exactly once, found 2"});
  expectOne(kPre + "restart every_time 1 file a_%d_%s.h5\n", "deck.in:5:29", {"has a '%' that is not %s"});
  expectOne(kPre + "restart every_time 1 file a_%s.hdf5\n", "deck.in:5:27", {"'a_%s.hdf5' must end in .h5"});
  expectOne(kPre + "restart every_time 1 file a_%s.h5 keep 0\n", "deck.in:5:40", {"'keep' must be in [1, 1000000]"});
  expectOne(kPre + "restart every_time 1 file a_%s.h5 keep two\n", "deck.in:5:40", {"expected an integer for 'keep'"});
  expectOne(kPre + "restart every_time 1 file a_%s.h5 kep 3\n", "deck.in:5:35", {"did you mean 'keep'?"});
  expectOne(kPre + "restart every_time 1 file a_%s.h5\nrestart every_time 2 file b_%s.h5\n", "deck.in:6:1",
            {"restart given twice", "deck.in:5:1"});
}

// ---------------------------------------------------------------- read_restart

TEST(DeckCommands2, ReadRestartFile) {
  expectOne(kPre + "read_restart ckpt/missing.h5\n", "deck.in:5:14",
            {"cannot read restart file", "missing.h5", "no such file", "relative to the folder of the deck file"});
  expectOne(kPre + "read_restart dir.h5\n", "deck.in:5:14", {"is a directory"});
  expectOne(kPre + "read_restart p.csv\n", "deck.in:5:14", {"read_restart file 'p.csv' must end in .h5"});
  expectOne(kPre + "read_restart\n", "deck.in:5:1", {"missing the file name FILE.h5 after 'read_restart'"});
  expectOne(kPre + "read_restart ckpt/start.h5 again\n", "deck.in:5:28", {"unexpected 'again'"});
}

TEST(DeckCommands2, ReadRestartOrder) {
  const std::string rr = "read_restart ckpt/start.h5\n";
  expectOne(kPre + rr + rr, "deck.in:6:1", {"read_restart given twice", "deck.in:5:1"});
  expectOne(kPre + "simulate time 1\n" + rr, "deck.in:6:1",
            {"read_restart must come before the first simulate", "deck.in:5:1"});
  const std::string pre = kPre + "particle_template id t material steel radius 0.01\n";  // 5 lines
  expectOne(pre + "create_particle template t position (0.5,0.5,0.5)\n" + rr, "deck.in:7:1",
            {"read_restart cannot follow create_particle (deck.in:6:1)", "read_restart replaces insertion"});
  expectOne(pre + "read_particles file p.csv template t\n" + rr, "deck.in:7:1",
            {"read_restart cannot follow read_particles (deck.in:6:1)"});
  expectOne(pre + "region id box type block low (0,0,0) high (1,1,1)\n"
                  "particle_distribution id d templates {t} fractions {1}\n"
                  "insertion mode pack region box particle_distribution d target_particle_count 5\n" + rr,
            "deck.in:9:1", {"read_restart cannot follow insertion (deck.in:8:1)"});
  // Particles and a simulate after it are fine.
  expectNone(pre + rr + "create_particle template t position (0.5,0.5,0.5)\nsimulate time 1\n");
}

// ---------------------------------------------------------------- output_settings

TEST(DeckCommands2, OutputSettingsErrors) {
  expectOne(kPre + "output_settings every_time 1\n", "deck.in:5:1", {"missing the required keyword 'folder'"});
  expectOne(kPre + "output_settings folder out every_time 0\n", "deck.in:5:39", {"'every_time' must be > 0"});
  expectOne(kPre + "output_settings folder out write_particles maybe\n", "deck.in:5:44",
            {"invalid value 'maybe' for 'write_particles'", "expected one of: yes, no"});
  expectOne(kPre + "output_settings folder out particle_properties temperature\n", "deck.in:5:48",
            {"expected a list {a,b,...} for 'particle_properties'"});
  expectOne(kPre + "output_settings folder out particle_properties {}\n", "deck.in:5:48", {"is empty"});
  expectOne(kPre + "output_settings folder out particle_properties {radius, radius}\n", "deck.in:5:57",
            {"particle property 'radius' is listed twice"});
  expectOne(kPre + "output_settings folder out particle_properties {radius, 2x}\n", "deck.in:5:57",
            {"particle property '2x' is not a valid name"});
  expectOne(kPre + "output_settings folder (1,2)\n", "deck.in:5:24", {"expected a name for 'folder'"});
  expectOne(kPre + "output_settings foldr out\n", "deck.in:5:17", {"did you mean 'folder'?"});
}

// ---------------------------------------------------------------- melting

TEST(DeckCommands2, LiquidSolidificationNeedsCfdCouplingAnywhere) {
  const std::string melt = "enable_particle_melting minimum_radius 1e-3 enable_liquid_solidification yes\n";
  // Missing: reported at the enable_liquid_solidification keyword.
  expectOne(kHeat + melt, "deck.in:6:45",
            {"enable_liquid_solidification yes needs an enable_cfd_coupling command in the deck",
             "before or after this line"});
  expectNone(kHeat + melt + kCfd);  // after
  expectNone(kHeat + kCfd + melt);  // before
  expectNone(kHeat + "enable_particle_melting minimum_radius 1e-3 enable_liquid_solidification no\n");
  // In an include: reported in that file.
  const std::string inc = (Files::dir() / "melt.in").string();
  std::ofstream(inc) << melt;
  expectOne(kHeat + "include melt.in\n", inc + ":1:45", {"needs an enable_cfd_coupling"});
  fs::remove(inc);
}

TEST(DeckCommands2, MeltingMinimumSizes) {
  expectOne(kHeat + "enable_particle_melting minimum_volume 0\n", "deck.in:6:40", {"'minimum_volume' must be in (0, 1e+18] m^3"});
  expectOne(kHeat + "enable_particle_melting minimum_radius -1e-3\n", "deck.in:6:40", {"'minimum_radius' must be in (0, 1000000] m"});
  expectOne(kHeat + "enable_particle_melting minimum_radius 0\n", "deck.in:6:40", {"'minimum_radius' must be in (0, 1000000] m"});
}

}  // namespace

// Where the grammar expects a name, any word is one, keywords of the same command included.
TEST(DeckNames, IdsThatAreKeywordsAreValidIds) {
  const io::Deck d = parse(
      "simulation_domain low (-0.02,-0.02,-0.02) high (0.02,0.02,0.02)\n"
      "materials {type}\n"
      "material_properties type density 7800 youngsModulus 2e7 poissonsRatio 0.3 coefficientRestitution 0.9 "
      "coefficientFriction 0.3\n"
      "particle_template id radius material type radius 0.005\n"
      "region id low type block low (0,0,0) high (0.01,0.01,0.01)\n"
      "create_particle template radius position (0,0,0)\n");
  bool sawRegion = false, sawTemplate = false;
  for (const auto& c : d.commands) {
    if (const auto* r = std::get_if<cmd::Region>(&c)) {
      EXPECT_EQ(r->name, "low");
      EXPECT_EQ(r->low.x(), 0.0);
      EXPECT_EQ(r->high.x(), 0.01);
      sawRegion = true;
    }
    if (const auto* t = std::get_if<cmd::ParticleTemplate>(&c)) {
      EXPECT_EQ(t->name, "radius");
      EXPECT_EQ(t->material, "type");
      EXPECT_EQ(t->radius, 0.005);
      sawTemplate = true;
    }
  }
  EXPECT_TRUE(sawRegion && sawTemplate);
}
