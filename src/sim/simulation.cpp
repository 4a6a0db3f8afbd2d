// Simulation: construction, the deck's execution (with meltdem resume), and the summary.
#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "files/checkpoint.hpp"
#include "parallel/fail_everywhere.hpp"
#include "parallel/load_balance.hpp"

namespace meltdem {

Simulation::Simulation(MPI_Comm comm, io::Deck deck, RunOptions opts)
    : deck_(std::move(deck)),
      opts_(std::move(opts)),
      sc_(comm, opts_.quiet),
      guards_(sc_),
      thermo_(sc_, guards_, ThermoOptions{opts_.outDir, opts_.quiet, opts_.writeFiles, opts_.progressLine, opts_.resumeFrom}),
      checkpoints_(sc_, guards_, thermo_, deck_, opts_.outDir),
      loop_(sc_, guards_, thermo_, checkpoints_) {
  checkpoints_.attach(loop_);
  checkpoints_.probeFolders = !opts_.checkOnly;
  checkpoints_.freshRun = opts_.resumeFrom.empty();
  sc_.contact = sc_.add(std::make_unique<ContactModule>());
  // Rank 0 writes; every rank learns the outcome (no rank waits alone for a failed one).
  std::string failure;
  if (opts_.writeFiles && sc_.rank == 0) {
    std::error_code ec;
    std::filesystem::create_directories(opts_.outDir, ec);
    // The folder is this run's before anything is written into it.
    const std::string busy = ec ? std::string() : outLock_.acquire(opts_.outDir);
    if (!busy.empty()) {
      failure = "the output folder '" + opts_.outDir + "' is in use: " + busy +
                "; wait for that run to end, or give this one another --out";
    } else if (!ec) {
      // A new run first removes what the folder's last run wrote; a resume continues it.
      failure = opts_.resumeFrom.empty() ? io::unlistedRun(opts_.outDir) : std::string();
      if (failure.empty()) {
        failure = sc_.outputs.open(opts_.outDir, opts_.resumeFrom.empty(), filesTheDeckReads(), removedOutputs_);
        if (!failure.empty()) failure += ": check that --out is a folder you can write to";
      }
      sc_.outputs.add((std::filesystem::path(opts_.outDir) / "deck.resolved").string());
      sc_.outputs.add((std::filesystem::path(opts_.outDir) / "meltdem.log").string());
    }
    if (busy.empty() && failure.empty()) {
      std::ofstream resolved(std::filesystem::path(opts_.outDir) / "deck.resolved");
      resolved << deck_.resolvedText;
      resolved.flush();
      if (!resolved || ec)
        failure = "cannot write to the output folder '" + opts_.outDir + "'" + (ec ? " (" + ec.message() + ")" : std::string()) +
                  ": check that it is a folder you can write to (--out)";
    }
    // A resume into the run's own folder continues its transcript.
    if (failure.empty() &&
        !Transcript::open((std::filesystem::path(opts_.outDir) / "meltdem.log").string(), opts_.resumeFrom.empty() ? "w" : "a"))
      failure = "cannot write " + (std::filesystem::path(opts_.outDir) / "meltdem.log").string() + ": check the output folder (--out)";
    if (failure.empty() && !opts_.resumeFrom.empty()) Transcript::line("# resumed from " + opts_.resumeFrom);
  }
  failEverywhere(sc_.mpi, !failure.empty(), failure);
  if (removedOutputs_ > 0)
    sc_.log.info("removed the " + std::to_string(removedOutputs_) + " file(s) the earlier run in " + opts_.outDir + " wrote (listed in its " +
                 io::kManifestName + ")");
}

Simulation::~Simulation() = default;

std::vector<std::string> Simulation::filesTheDeckReads() const {
  std::vector<std::string> files;
  for (const io::SourceFile& f : deck_.files) files.push_back(f.path);
  for (const cmd::Command& c : deck_.commands)
    if (const auto* r = std::get_if<cmd::ReadRestart>(&c)) files.push_back(r->file);
  return files;
}

void Simulation::run() {
  // meltdem resume: replay the stored deck's setup up to the command that was running,
  // load the checkpoint there, finish that command, then go on with the deck.
  std::optional<std::size_t> resumeAt;
  bool resumeInSimulate = false;
  std::int64_t resumeLeft = 0;
  if (!opts_.resumeFrom.empty()) {
    const io::CheckpointInfo info = io::inspectCheckpoint(opts_.resumeFrom);
    auto intOf = [&](const char* k) -> std::int64_t {
      const auto it = info.ints.find(k);
      if (it == info.ints.end() || it->second.empty())
        throw InputError(SourceLoc{opts_.resumeFrom, 0, 0}, std::string("checkpoint has no state '") + k + "'",
                         "it was not written by meltdem's restart commands");
      return it->second[0];
    };
    const std::int64_t index = intOf("command_index");
    resumeInSimulate = intOf("in_simulate") != 0;
    resumeLeft = intOf("steps_left");
    const auto n = static_cast<std::int64_t>(deck_.commands.size());
    if (index < 0 || index > n || (resumeInSimulate && (index == n || resumeLeft < 0 ||
                                                        !std::holds_alternative<cmd::Simulate>(deck_.commands[static_cast<std::size_t>(index)]))))
      throw InputError(SourceLoc{opts_.resumeFrom, 0, 0},
                       "checkpoint state command_index " + std::to_string(index) + " (in_simulate " + std::to_string(resumeInSimulate) +
                           ", steps_left " + std::to_string(resumeLeft) + ") does not point into its deck of " + std::to_string(n) +
                           " commands",
                       "the file is damaged: resume an earlier checkpoint");
    resumeAt = static_cast<std::size_t>(index);
  }
  {
    // The deck's steps together, for the progress percentage.
    double dt = 0, steps = 0;
    for (const cmd::Command& c : deck_.commands) {
      if (const auto* t = std::get_if<cmd::SimulationTimestep>(&c)) dt = t->dt;
      if (const auto* s = std::get_if<cmd::Simulate>(&c))
        steps += s->timeSteps ? static_cast<double>(*s->timeSteps) : (dt > 0 ? std::max(1.0, std::round(*s->time / dt)) : 0.0);
    }
    thermo_.setDeckSteps(steps < 1e15 ? static_cast<std::int64_t>(steps) : 0);
  }
  auto load = [&]() {
    const SourceLoc at{opts_.resumeFrom, 0, 0};
    ensureDomain(at);
    checkpoints_.loadRestart(opts_.resumeFrom, at);
    checkpoints_.continueDumpsOfCheckpoint();
    if (opts_.resumeUntilTime && !(*opts_.resumeUntilTime >= sc_.time)) {
      char b[256];
      std::snprintf(b, sizeof b, "--until-time %.9g s is before the checkpoint's time %.9g s: there is nothing to run", *opts_.resumeUntilTime,
                    sc_.time);
      throw InputError(SourceLoc{"--until-time", 0, 0}, b, "give a later time, or resume an earlier checkpoint");
    }
    if (opts_.resumeSteps) loop_.stopAtStep = sc_.step + *opts_.resumeSteps;
    if (opts_.resumeUntilTime) {
      const double steps = std::round((*opts_.resumeUntilTime - sc_.time) / sc_.settings.timestep->dt);
      if (!(steps >= 1 && steps <= static_cast<double>(kMaxResumeSteps))) {
        char b[320];
        std::snprintf(b, sizeof b, "--until-time %.9g s is %.3g steps of %.4g s after the checkpoint's time %.9g s: a resume runs 1 to 1e12 steps",
                      *opts_.resumeUntilTime, steps, sc_.settings.timestep->dt, sc_.time);
        throw InputError(SourceLoc{"--until-time", 0, 0}, b, "give a time at least one step after the checkpoint's, within 1e12 steps");
      }
      loop_.stopAtStep = sc_.step + static_cast<std::int64_t>(steps);
    }
  };
  try {
    runCommands(resumeAt.has_value(), resumeAt.value_or(0), resumeInSimulate, resumeLeft, load);
  } catch (const RuntimeFailure&) {
    // An interrupted run (all ranks stop together) still leaves its summary.
    if (loop_.interrupted) {
      summary_.status = "interrupted";
      writeSummary();
    }
    throw;
  }
  writeSummary();
}

void Simulation::runCommands(bool resuming, std::size_t resumeAt, bool resumeInSimulate, std::int64_t resumeLeft,
                             const std::function<void()>& load) {
  for (std::size_t ci = 0; ci < deck_.commands.size(); ++ci) {
    checkpoints_.commandIndex = ci;
    const cmd::Command& c = deck_.commands[ci];
    if (resuming && ci < resumeAt) {
      if (isSetupCommand(c)) apply(c);
      continue;
    }
    if (resuming && ci == resumeAt) {
      resuming = false;
      load();
      if (resumeInSimulate) {
        loop_.keepLostAtNextRebuild = true;
        loop_.prepareRun(std::get<cmd::Simulate>(c).loc);
        loop_.runSteps(resumeLeft, [&] {
          if (opts_.onStep) opts_.onStep(*this);
        });
        continue;
      }
    }
    if (loop_.stopAtStep && sc_.step >= *loop_.stopAtStep) break;
    apply(c);
  }
  if (resuming) load();  // the checkpoint was taken after the last command
  // --steps / --until-time beyond the deck's end: keep going with the last settings.
  if (loop_.stopAtStep && sc_.step < *loop_.stopAtStep) {
    // A checkpoint of these steps is past the deck's end: resumed, it is done unless its
    // own resume asks for more.
    checkpoints_.commandIndex = deck_.commands.size();
    checkpoints_.pastDeckEnd = true;
    advance(*loop_.stopAtStep - sc_.step);
  }
}

void Simulation::writeSummary() {
  summary_.step = sc_.step;
  summary_.time = sc_.time;
  summary_.particles = sc_.globalCount();
  summary_.lostParticles = sc_.lostParticles;
  summary_.meltedParticles = sc_.meltedAway;
  summary_.wallSeconds = thermo_.wall().seconds();
  const ErrorTracker& e = guards_.errors;
  summary_.maxOverlapRatio = guards_.maxOverlapRatio;
  summary_.maxEnergyError = e.worstEnergyError;
  summary_.maxMassError = e.worstMassError;
  summary_.maxMechEnergyDrift = e.worstMechDrift;
  summary_.maxMomentumDrift = e.worstMomentumDrift;
  summary_.maxDtRayleighFraction = e.worstDtRayleigh;
  summary_.maxDtHertzFraction = e.worstDtHertz;
  summary_.maxDtThermalFraction = e.worstDtThermal;
  summary_.runs = thermo_.runs;
  // Particle-steps per second over all simulate commands (wall-time weighted).
  double particleSteps = 0, runWall = 0;
  for (const auto& r : summary_.runs) {
    particleSteps += r.particleStepsPerSecond * r.wallSeconds;
    runWall += r.wallSeconds;
  }
  summary_.particleStepsPerSecond = runWall > 0 ? particleSteps / runWall : 0;
  summary_.checksum = stateChecksum(sc_.mpi, sc_.store);
#if MELTDEM_THERMAL
  summary_.meltOutTime = sc_.melting ? sc_.melting->meltOutTime() : -1;
#endif
  summary_.insertions.clear();
  for (const RateInsertionModule* m : sc_.insertions) {
    const RateInsertionModule::Account a = m->account(sc_.dt);
    summary_.insertions.push_back({m->id(), a.massRate, a.scheduled, a.delivered, a.shortfall, a.count, m->melted(), m->meltOutTime()});
    const char* unit = a.massRate ? " kg" : " particle(s)";
    if (a.shortfall > 0)
      sc_.log.warn("insertion " + m->id() + " placed " + fmtG(a.delivered) + unit + " of the " + fmtG(a.scheduled) + unit +
                   " its schedule owes: " + fmtG(a.shortfall) + unit +
                   " found no room in its region (summary.json: insertions); enlarge the region, raise insertion_attempts or "
                   "run longer so that the region frees up");
  }
  bool failed = false;
  if (opts_.writeFiles && sc_.rank == 0) {
    if (!sc_.outputs.problem().empty())
      sc_.log.warn(sc_.outputs.problem() + ": a new run into this folder will not remove that file; delete it by hand then");
    sc_.outputs.add((std::filesystem::path(opts_.outDir) / "summary.json").string());
    std::ofstream js(std::filesystem::path(opts_.outDir) / "summary.json");
    js << summary_.toJson();
    js.flush();
    failed = !js;
  }
  failEverywhere(sc_.mpi, failed,
                 "cannot write " + (std::filesystem::path(opts_.outDir) / "summary.json").string() + ": the disk is full or the folder is gone");
}

void Simulation::checkPulseIntervals() const {
  // A pulse owes what earlier ones did not place, so every pulse due is taken in turn: the
  // count per step is the work, refused before step 1 when no run could finish it.
  constexpr double kMaxPulsesPerStep = 1000;
  if (!sc_.settings.timestep) return;
  const double dt = sc_.settings.timestep->dt;
  for (const auto& [loc, every] : pulseIntervals_) {
    if (dt / every <= kMaxPulsesPerStep) continue;
    char b[320];
    std::snprintf(b, sizeof b,
                  "insert_every_time %.4g s owes %.3g pulses at every time step of %.4g s, more than the %.0f a step may take", every,
                  dt / every, dt, kMaxPulsesPerStep);
    char h[160];
    std::snprintf(h, sizeof h, "give insert_every_time at least %.4g s (dt / %.0f); one pulse per step or fewer is usual", dt / kMaxPulsesPerStep,
                  kMaxPulsesPerStep);
    throw InputError(loc, b, h);
  }
  // Without the overlap check a full region does not end a pulse: it places all it owes, so
  // its size is the memory it takes.
  constexpr double kMaxPulseParticles = 1e7;
  double rowBytes = 0;  // what one particle holds
  const FieldRegistry& reg = sc_.store.registry();
  for (FieldId k = 0; k < reg.size(); ++k) rowBytes += static_cast<double>(reg.info(k).bytesPerParticle());
  for (const PulseSize& p : uncheckedPulses_) {
    const double every = p.every > 0 ? p.every : 1000 * dt;
    const double pieces = p.piecesPerSecond * every;
    if (pieces <= kMaxPulseParticles) continue;
    char b[320];
    std::snprintf(b, sizeof b,
                  "with check_overlap no a pulse places all it owes: %.3g particles every %.4g s (about %.3g GB), more than the %.0e a pulse "
                  "may place",
                  pieces, every, pieces * rowBytes / 1e9, kMaxPulseParticles);
    char h[200];
    std::snprintf(h, sizeof h, "lower the rate or insert_every_time to place at most %.0e particles a pulse, or set check_overlap yes", kMaxPulseParticles);
    throw InputError(p.loc, b, h);
  }
}

void Simulation::simulate(const cmd::Simulate& c) {
  ensureDomain(c.loc);
  checkPulseIntervals();
  loop_.prepareRun(c.loc);
  std::int64_t n = 0;
  if (c.timeSteps) {
    n = *c.timeSteps;
  } else {
    // The parser bounds time_steps; a time bounds the count only together with the step.
    const double steps = std::round(*c.time / sc_.dt);
    if (!(steps <= 1e12)) {
      char b[256];
      std::snprintf(b, sizeof b, "simulate time %.4g s needs %.3g steps of %.4g s, more than the 1e12 a run can take", *c.time,
                    steps, sc_.dt);
      throw InputError(c.loc, b, "shorten the time, or raise simulation_timestep within the limits printed at start");
    }
    n = std::max<std::int64_t>(1, static_cast<std::int64_t>(steps));
  }
  if (opts_.checkOnly) return;
  loop_.runSteps(n, [&] {
    if (opts_.onStep) opts_.onStep(*this);
  });
}

void Simulation::advance(std::int64_t n) {
  cmd::Simulate c;
  c.timeSteps = n;
  simulate(c);
}

double Simulation::globalSum(double local) const {
  double g = 0;
  MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_SUM, sc_.mpi);
  return g;
}

#if MELTDEM_THERMAL
thermal::HeatBooks Simulation::heatBooks() const {
  if (sc_.heat) return sc_.heat->books(sc_.mpi, sc_.store);
  return thermal::HeatBooks{};
}
#endif

double Simulation::imbalance() const { return imbalanceFactor(sc_.mpi, sc_.store.nOwned()); }

Vec3 Simulation::wallForce(int k) const {
  Vec3 local = Vec3::Zero(), global;
  const ContactForces* cf = sc_.contact->forcesIfAny();
  if (cf && k < static_cast<int>(cf->stats().wallForce.size())) local = cf->stats().wallForce[static_cast<std::size_t>(k)];
  MPI_Allreduce(local.data(), global.data(), 3, MPI_DOUBLE, MPI_SUM, sc_.mpi);
  return global;
}

}  // namespace meltdem
