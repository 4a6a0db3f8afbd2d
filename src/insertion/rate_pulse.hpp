#pragma once
// One pulse of a rate insertion: place new spheres, one after another, until the amount owed
// (kg, or particles) is placed or a particle finds no free place within its attempts (the
// region is full: the rest stays owed). A pure function of its inputs and the random stream,
// so every rank that calls it with the same arguments places the same spheres; the caller
// gathers the spheres already near the region (any order: the overlap test does not depend on
// it) and keeps the generator state between pulses.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "config/particles.hpp"
#include "core/rng.hpp"
#include "insertion/insertion.hpp"
#include "insertion/region.hpp"
#include "walls/wall.hpp"

namespace meltdem {

// Candidate centres along one axis are limited to [lo, hi] (stream: the slab behind the face).
struct AxisSlab {
  int axis = 2;
  double lo = 0, hi = 0;
};

struct PulseRequest {
  Region region;
  std::optional<AxisSlab> slab;
  std::vector<InsertTemplate> templates;
  std::vector<double> fractions;
  bool massBased = true;   // the distribution's fractions are by mass
  bool massRate = true;    // `owed` is kg (else a number of particles)
  double owed = 0;
  // The last pulse of the schedule (or one placing what it still owes after end_time): it
  // rounds to the nearest piece, placing one more when that overshoots the schedule by less
  // than stopping would fall short of it, so the charge ends within half a piece.
  bool final = false;
  int pendingTemplate = -1;  // the template drawn for the next particle (-1: none yet)
  std::int64_t attempts = 1000;
  bool checkOverlap = true;
  bool allIn = true;
  cmd::VelocityMode velocityMode = cmd::VelocityMode::Constant;
  Vec3 velocity{0, 0, 0}, velocitySpread{0, 0, 0};
};

struct PulseOutcome {
  std::vector<InsertedParticle> particles;
  double placed = 0;         // kg, or particles
  int pendingTemplate = -1;  // drawn but not placed: the next pulse places it first
  bool full = false;         // a particle found no place: the region cannot take the rest
};

double templateMass(const InsertTemplate& t);

// Whether a pulse places a piece of `amount` (kg, or 1 particle) when `remaining` is still
// owed: a whole piece must fit, or, on the final pulse, more than half of one. The relative
// slack absorbs the round-off of rate * time, so a rate that asks for a whole number of
// particles gets every one of them.
bool placesPiece(double amount, double remaining, bool final);

// The walls are taken where they are at `time` (the pulse's step).
PulseOutcome placePulse(const PulseRequest& req, Rng& rng, const std::vector<Sphere>& existing, const WallList& walls,
                        double time, const Vec3& domainLo, const Vec3& domainHi, const std::array<bool, 3>& periodic);

// The box that holds every candidate centre and, widened by `margin`, every sphere that
// could overlap one.
void pulseBounds(const PulseRequest& req, const Vec3& domainLo, const Vec3& domainHi, Vec3& lo, Vec3& hi);

}  // namespace meltdem
