#pragma once
// Run guards: what refuses a run before step 1 or stops it cleanly on every rank — the
// time-step limits of the contact laws (Rayleigh and Hertz times) and of melting remnants,
// the overlap warning and stop, non-finite states and particles that outrun the skin — and
// the live error measures of each log line (run_errors.hpp), whose worst values go to
// summary.json. Every check is collective and throws on all ranks together.
#include <cstdint>

#include "pipeline/module.hpp"
#include "sim/run_errors.hpp"
#include "sim/scene.hpp"

namespace meltdem {

class RunGuards {
 public:
  explicit RunGuards(Scene& scene) : sc_(scene) {}

  // Before the steps of a simulate: the time step against the Rayleigh time of the particles
  // present and still to be charged, and the Hertz contact time at the highest foreseeable speed (InputError at the
  // simulation_timestep line above 1, warnings above the check_timestep fractions).
  void checkTimestep();
  // With the global maximum overlap ratio of the force evaluation at `step`: warns once per
  // run above check_timestep maximum_overlap, stops the run above 50 %, naming the pair.
  void checkOverlap(double globalMaxRatio, std::int64_t step);
  // With the forces of the state a simulate starts from: refuses (InputError at loc, every
  // rank) an overlap above the 50 % stop (particles created in one place or inside a wall)
  // and a particle whose first step would carry it farther than the neighbour skin.
  void checkStart(const SourceLoc& loc, double skin);
  // Stops every rank: particle i (this rank; -1 elsewhere) has a non-finite state, or some
  // particle moved farther than the skin since the last rebuild.
  void failNonFinite(int i);
  void failOutranSkin();

  // One global sample of the live measures for a log line (collective; updates the tracker).
  struct LiveSample {
    MechanicsSums mech;
    ErrorTracker::Drifts drift;
    double particles = 0, maxOverlapRatio = 0;
    double dtRayleigh = 0, dtHertz = 0;
    std::vector<ModuleSample> modules;  // one per module, in module order
  };
  LiveSample liveSample();
  // Mechanical energy and momentum books of the current state over all ranks (collective).
  MechanicsSums mechanics() const;

  ErrorTracker errors;
  double maxOverlapRatio = 0;  // worst over the run, as logged

 private:
  struct ContactTimes {
    double rayleigh = 1e300, hertz = 1e300;
  };
  // Smallest Rayleigh time of the moving particles and Hertz contact time at approach
  // speeds vPair (particle pairs) and vWall (walls); 1e300 where there is none. Collective.
  ContactTimes contactTimes(double vPair, double vWall) const;
  void checkMeltingRemnants(double tRayInserted);

  Scene& sc_;
  bool overlapWarned_ = false;
};

}  // namespace meltdem
