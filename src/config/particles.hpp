#pragma once
// Particle templates and distributions, insertion, single particles, particle files
// and per-particle property settings.
// Plain settings, validated by the deck parser; physics modules read them and never parse.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/axis.hpp"
#include "core/source_loc.hpp"
#include "core/vec3.hpp"

namespace meltdem::cmd {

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

enum class VelocityMode { Constant, Uniform, Gaussian };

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

// insertion mode rate_in_region|stream: particles added while the run goes on, a pulse every
// insert_every_time from start_time until end_time or disable_command.
enum class RateMode { RateInRegion, Stream };

struct RateInsertion {
  SourceLoc loc;
  std::string id;  // thermo columns id_ID.inserted, id_ID.inserted_mass; disable_command id ID
  RateMode mode = RateMode::RateInRegion;
  std::string region;
  std::string distribution;
  bool massRate = true;             // mass_rate (kg/s) or particle_rate (1/s)
  double rate = 0;                  // with `total`: total / (end_time - start_time), set by the scene
  // mass M / particle_count N: the charge over [start_time, end_time); the schedule reaches
  // it at end_time and owes no more (unset: rate x the pulses).
  std::optional<double> total;
  double everyTime = 0;             // s between pulses; 0: 1000 time steps
  double startTime = 0;             // s (absolute simulated time); < 0: the time of the command
  std::optional<double> endTime;    // s: no pulse at or after it
  bool checkOverlap = true;
  std::int64_t attempts = 1000;     // candidate positions per particle before the pulse stops
  bool allIn = true;                // whole sphere inside the region (no: the centre only)
  std::uint64_t seed = 1;
  VelocityMode velocityMode = VelocityMode::Constant;
  Vec3 velocity{0, 0, 0};
  Vec3 velocitySpread{0, 0, 0};     // uniform: half-width; gaussian: standard deviation
  std::optional<double> temperature;  // set_particle_property_scalar temperature (K)
  // stream: the face of the region particles enter through (axis, +1 high / -1 low face) and
  // the depth of the slab behind it where they are placed (0: the larger of |v.n|
  // insert_every_time and the largest diameter).
  Axis faceAxis = Axis::Z;
  int faceSide = +1;
  double extrudeLength = 0;
};

// disable_command id ID: stops the command with that id (a rate insertion).
struct DisableCommand {
  SourceLoc loc;
  std::string id;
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
  bool deferred = false;  // the file is read when the command runs, not when the deck is parsed
};

// set particle_property temperature|heat_source VALUE [region NAME]
enum class ParticleProperty { Temperature, HeatSource };

struct SetParticleProperty {
  SourceLoc loc;
  ParticleProperty property = ParticleProperty::Temperature;
  double value = 0;          // K, or W per particle
  std::optional<std::string> region;
};

}  // namespace meltdem::cmd
