#pragma once
// The typed commands of an input deck: the contract between the deck parser (src/io)
// and the simulation (src/sim). The parser turns every line into one of these structs,
// having validated every keyword, range and cross-reference; the simulation executes
// them in deck order and never re-checks user input. Each carries the location of its
// command word so runtime refusals (e.g. a time step too large) can still point at it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/source_loc.hpp"
#include "core/vec3.hpp"

namespace meltdem::cmd {

enum class Axis { X = 0, Y = 1, Z = 2 };

struct SimulationDomain {
  SourceLoc loc;
  Vec3 low, high;
};

struct BoundaryConditions {
  SourceLoc loc;
  std::array<bool, 3> periodic{false, false, false};
};

struct Materials {
  SourceLoc loc;
  std::vector<std::string> names;
};

// Properties of one material; optional ones stay unset when the deck omits them so
// the module that needs them can name the missing keyword.
struct MaterialProperties {
  SourceLoc loc;
  std::string name;
  int index = -1;  // position in the `materials` list
  double density = 0, youngsModulus = 0, poissonsRatio = 0;
  double coefficientRestitution = 0, coefficientFriction = 0;
  double coefficientRollingFriction = 0;
  // Added by the heat-transfer and melting issues; parsed now so decks can carry them.
  std::optional<double> thermalConductivity, thermalCapacity, youngsModulusOriginal;
  std::optional<double> latentHeat, Tmelt;
};

struct MaterialInteractionProperties {
  SourceLoc loc;
  std::string a, b;
  int indexA = -1, indexB = -1;
  double coefficientRestitution = 0, coefficientFriction = 0;
  std::optional<double> coefficientRollingFriction;
};

enum class NormalModel { Hertz, Hooke };
enum class TangentialModel { History, NoHistory };
enum class RollingModel { Off, Cdt };

struct ContactModel {
  SourceLoc loc;
  bool wall = false;  // false: particle_contact_model, true: wall_contact_model
  NormalModel normal = NormalModel::Hertz;
  TangentialModel tangential = TangentialModel::History;
  RollingModel rolling = RollingModel::Off;
  double characteristicVelocity = 1.0;  // hooke only: sets kn (keyword characteristic_velocity)
};

struct SimulationTimestep {
  SourceLoc loc;
  double dt = 0;
};

struct CheckTimestep {
  SourceLoc loc;
  double rayleighFraction = 0.2;  // warn above this fraction of the Rayleigh time
  double hertzFraction = 0.1;     // warn above this fraction of the Hertz contact time
  double maximumOverlap = 0.1;    // warn once when an overlap exceeds this fraction of the radius
};

struct NeighborSkin {
  SourceLoc loc;
  double skin = 0;
};

enum class RegionType { Block, Sphere, Cylinder };
struct Region {
  SourceLoc loc;
  std::string name;
  RegionType type = RegionType::Block;
  Vec3 low{0, 0, 0}, high{0, 0, 0};  // block
  Vec3 center{0, 0, 0};              // sphere
  double radius = 0;                 // sphere, cylinder
  Axis axis = Axis::Z;               // cylinder
  double axisCenterA = 0, axisCenterB = 0;  // cylinder: centre in the two other axes
  std::optional<double> axisLow, axisHigh;  // cylinder: extent along the axis
};

enum class WallType { Plane, Cylinder };
struct PrimitiveWall {
  SourceLoc loc;
  std::string name;
  std::string material;
  int materialIndex = -1;
  WallType type = WallType::Plane;
  Axis axis = Axis::Z;           // plane: normal_axis; cylinder: axis
  double offset = 0;             // plane
  int direction = +1;            // plane: side the particles are on (+1 above, -1 below)
  double centerA = 0, centerB = 0, radius = 0;  // cylinder (particles inside)
  std::optional<double> temperature;            // heat-transfer issue
};

struct ParticleTemplate {
  SourceLoc loc;
  std::string name;
  std::string material;
  int materialIndex = -1;
  double radius = 0;
};

struct ParticleDistribution {
  SourceLoc loc;
  std::string name;
  std::vector<std::string> templates;
  std::vector<int> templateIndices;  // index into the deck's templates in definition order
  std::vector<double> fractions;     // as given (sum to 1 within 1e-6)
  bool massBased = true;             // Aspherix default: fractions by mass
};

enum class VelocityMode { Constant, Uniform };
struct Insertion {
  SourceLoc loc;
  std::string region;
  std::string distribution;
  std::int64_t targetCount = 0;
  std::uint64_t seed = 1;
  VelocityMode velocityMode = VelocityMode::Constant;
  Vec3 velocity{0, 0, 0};
  Vec3 velocitySpread{0, 0, 0};  // uniform: each component drawn from v +- dv
};

struct CreateParticle {
  SourceLoc loc;
  std::string templateName;
  int templateIndex = -1;
  Vec3 position{0, 0, 0}, velocity{0, 0, 0}, angularVelocity{0, 0, 0};
  bool fixed = false;
};

// A particle file already read and checked by the parser (rows in file order).
struct ReadParticles {
  SourceLoc loc;
  std::string file;  // resolved against the deck's folder
  std::string templateName;
  int templateIndex = -1;
  struct Row {
    std::optional<std::int64_t> id;
    Vec3 x{0, 0, 0}, v{0, 0, 0};
    std::optional<double> radius;
  };
  std::vector<Row> rows;
};

struct EnableGravity {
  SourceLoc loc;
  Vec3 direction{0, 0, -1};  // normalised by the parser
  double magnitude = 9.81;
};

struct WriteToTerminalTimestep {
  SourceLoc loc;
  double interval = 0;
};

struct StatusStyle {
  SourceLoc loc;
  std::vector<std::string> columns;  // validated names; `id_X.member` kept verbatim
};

struct Simulate {
  SourceLoc loc;
  std::optional<double> time;             // simulate time T
  std::optional<std::int64_t> timeSteps;  // simulate time_steps N
};

// Recognised so the seed's lines parse; their physics lands with later issues.
enum class InternalTemperatureModel { Uniform, Shell };
enum class ShellSolver { Implicit, Explicit };
enum class ConductionModel { Batchelor, Liggghts };
struct EnableHeatTransfer {
  SourceLoc loc;
  double initialParticleTemperature = 0;
  std::string id = "heat";
  InternalTemperatureModel internalModel = InternalTemperatureModel::Uniform;
  int numberOfShells = 1;                    // shell model only
  ShellSolver shellSolver = ShellSolver::Implicit;  // shell model only
  ConductionModel conductionModel = ConductionModel::Batchelor;
  bool areaCorrection = false;
  std::optional<double> maximumParticleTemperature;
};
// enable_particle_melting minimum_volume V | minimum_radius R [disable_conduction yes|no]
//   [enable_liquid_solidification yes|no] [attenuate_solidification ALPHA]
// ALPHA > 0 (the seed says "larger than 1" but defaults to 1: any positive factor is taken).
struct EnableParticleMelting {
  SourceLoc loc;
  std::optional<double> minimumVolume, minimumRadius;
  bool disableConduction = false, enableLiquidSolidification = false;
  double attenuateSolidification = 1.0;
};

// processors Px Py Pz: the rank grid (product = number of MPI ranks, checked at run time).
struct Processors {
  SourceLoc loc;
  std::array<int, 3> grid{1, 1, 1};
};

// balance every N [threshold T] [weight particles|contacts]
struct Balance {
  SourceLoc loc;
  std::int64_t every = 0;   // steps
  double threshold = 1.1;   // rebalance when max/mean work exceeds this
  bool weightContacts = false;
};

// set particle_property temperature|heat_source VALUE [region NAME]
enum class ParticleProperty { Temperature, HeatSource };
struct SetParticleProperty {
  SourceLoc loc;
  ParticleProperty property = ParticleProperty::Temperature;
  double value = 0;          // K, or W per particle
  std::optional<std::string> region;
};

// enable_cfd_coupling [model builtin] fluid_temperature TF
//   [heat_transfer_coefficient H | ranz_marshall fluid_conductivity KF fluid_viscosity MU
//    fluid_density RHOF fluid_heat_capacity CF fluid_velocity (..)] [cell_size DX]
//   [initial_liquid_mass M_PER_CELL] [cell_heat_capacity C_PER_CELL]
// Without ranz_marshall, `fluid_heat_capacity C_PER_CELL` (the spelling) also sets
// cellHeatCapacity; with it, fluid_heat_capacity is the specific heat CF (parser header).
enum class HeatTransferCoefficientModel { Constant, RanzMarshall };
struct EnableCfdCoupling {
  SourceLoc loc;
  double fluidTemperature = 0;
  HeatTransferCoefficientModel htcModel = HeatTransferCoefficientModel::Constant;
  double heatTransferCoefficient = 0;  // W/(m^2 K), constant model
  double fluidConductivity = 0, fluidViscosity = 0, fluidDensity = 0, fluidHeatCapacity = 0;
  Vec3 fluidVelocity{0, 0, 0};
  std::optional<double> cellSize;            // default: 4 largest particle diameters
  double initialLiquidMass = 0;              // kg per cell
  std::optional<double> cellHeatCapacity;    // J/K per cell: fluid temperature evolves; unset = held
};

// write_restart FILE.h5 (now); restart every_time T file NAME_%s.h5 [keep K];
// read_restart FILE.h5 (resolved against the deck's folder); output_settings ...
struct WriteRestart {
  SourceLoc loc;
  std::string file;
};
struct Restart {
  SourceLoc loc;
  double everyTime = 0;
  std::string filePattern;  // contains %s (replaced by the step)
  int keep = 2;
};
struct ReadRestart {
  SourceLoc loc;
  std::string file;
};
struct OutputSettings {
  SourceLoc loc;
  std::string folder;
  bool writeParticles = true;
  std::vector<std::string> particleProperties;  // registered field names (checked at run time)
  std::optional<double> everyTime;
};

using Command =
    std::variant<SimulationDomain, BoundaryConditions, Materials, MaterialProperties,
                 MaterialInteractionProperties, ContactModel, SimulationTimestep, CheckTimestep,
                 NeighborSkin, Region, PrimitiveWall, ParticleTemplate, ParticleDistribution,
                 Insertion, CreateParticle, ReadParticles, EnableGravity,
                 WriteToTerminalTimestep, StatusStyle, Simulate, EnableHeatTransfer,
                 EnableParticleMelting, Processors, Balance, SetParticleProperty,
                 EnableCfdCoupling, WriteRestart, Restart, ReadRestart, OutputSettings>;

}  // namespace meltdem::cmd
