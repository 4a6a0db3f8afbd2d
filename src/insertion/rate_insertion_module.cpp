#include "insertion/rate_insertion_module.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/timer.hpp"

namespace meltdem {

RateInsertionModule::RateInsertionModule(const cmd::RateInsertion& c, Region region, std::vector<InsertTemplate> templates,
                                         const cmd::ParticleDistribution& dist, const WallList& walls, const Vec3& domainLo,
                                         const Vec3& domainHi, std::array<bool, 3> periodic,
                                         std::function<void(ParticleStore&, int)> initialise)
    : cfg_(c),
      walls_(walls),
      domainLo_(domainLo),
      domainHi_(domainHi),
      periodic_(periodic),
      initialise_(std::move(initialise)),
      rng_(c.seed) {
  req_.region = std::move(region);
  req_.templates = std::move(templates);
  req_.fractions = dist.fractions;
  req_.massBased = dist.massBased;
  req_.massRate = c.massRate;
  req_.attempts = c.attempts;
  req_.checkOverlap = c.checkOverlap;
  req_.allIn = c.allIn;
  req_.velocityMode = c.velocityMode;
  req_.velocity = c.velocity;
  req_.velocitySpread = c.velocitySpread;
}

std::vector<Module::ParticleToCome> RateInsertionModule::particlesToCome() const {
  if (disabled_) return {};
  // Uniform spread: a half-width per axis; gaussian: three standard deviations cover it.
  const double spread = cfg_.velocitySpread.stableNorm() * (cfg_.velocityMode == cmd::VelocityMode::Gaussian ? 3.0 : 1.0);
  const double speed = cfg_.velocity.stableNorm() + (cfg_.velocityMode == cmd::VelocityMode::Constant ? 0.0 : spread);
  std::vector<ParticleToCome> out;
  for (const InsertTemplate& t : req_.templates) out.push_back({t.radius, t.material, speed});
  return out;
}

void RateInsertionModule::prepareRun(StepContext& ctx) {
  every_ = cfg_.everyTime > 0 ? cfg_.everyTime : 1000 * ctx.dt;
  if (cfg_.mode != cmd::RateMode::Stream) return;
  // The slab behind the face: what the stream's velocity carries in during one interval.
  const int a = static_cast<int>(cfg_.faceAxis);
  Vec3 lo, hi;
  req_.region.bounds(domainLo_, domainHi_, lo, hi);
  // At least one diameter deep, so a whole particle fits behind the face.
  double rmax = 0;
  for (const auto& t : req_.templates) rmax = std::max(rmax, t.radius);
  const double depth = cfg_.extrudeLength > 0 ? cfg_.extrudeLength : std::max(std::fabs(cfg_.velocity[a]) * every_, 2 * rmax);
  AxisSlab slab;
  slab.axis = a;
  slab.lo = cfg_.faceSide > 0 ? hi[a] - depth : lo[a];
  slab.hi = cfg_.faceSide > 0 ? hi[a] : lo[a] + depth;
  req_.slab = slab;
}

std::vector<Sphere> RateInsertionModule::gatherNear(const ParticleStore& s, MPI_Comm comm, const Vec3& lo,
                                                    const Vec3& hi) const {
  // Owned particles only (each once), with periodic axes tested by the nearest image.
  const Vec3 len = domainHi_ - domainLo_;
  std::vector<double> local;
  for (int i = 0; i < s.nOwned(); ++i) {
    const Vec3& x = s.x()[i];
    bool near = true;
    for (int a = 0; a < 3 && near; ++a) {
      double c = x[a];
      if (periodic_[a]) {
        const double mid = 0.5 * (lo[a] + hi[a]);
        c -= len[a] * std::round((c - mid) / len[a]);
      }
      near = c >= lo[a] && c <= hi[a];
    }
    if (near) local.insert(local.end(), {x.x(), x.y(), x.z(), s.radius()[i]});
  }
  int nranks = 1;
  MPI_Comm_size(comm, &nranks);
  int cnt = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(nranks)), displs(static_cast<std::size_t>(nranks));
  MPI_Allgather(&cnt, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < nranks; ++r) displs[static_cast<std::size_t>(r)] = total, total += counts[static_cast<std::size_t>(r)];
  std::vector<double> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(local.data(), cnt, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm);
  std::vector<Sphere> out;
  for (std::size_t k = 0; k + 3 < all.size(); k += 4) out.push_back({Vec3(all[k], all[k + 1], all[k + 2]), all[k + 3]});
  return out;
}

std::int64_t RateInsertionModule::scheduledPulses(double tol) const {
  if (!cfg_.endTime || every_ <= 0) return -1;
  // Pulse k belongs to the schedule when it starts half a step before end_time; the estimate
  // is corrected by the same comparison the pulses use.
  auto inSchedule = [&](std::int64_t k) { return pulseTime(k) < *cfg_.endTime - tol; };
  std::int64_t n = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((*cfg_.endTime - tol - cfg_.startTime) / every_)));
  while (inSchedule(n)) ++n;
  while (n > 0 && !inSchedule(n - 1)) --n;
  return n;
}

double RateInsertionModule::delivered() const { return cfg_.massRate ? insertedMass_ : static_cast<double>(inserted_); }

double RateInsertionModule::scheduledAmount(std::int64_t pulses) const {
  const double amount = cfg_.rate * every_ * static_cast<double>(pulses);
  // A total over the interval: the last pulse's interval may reach past end_time.
  return cfg_.total ? std::min(amount, *cfg_.total) : amount;
}

bool RateInsertionModule::stillOwes(double owed, bool final) const {
  if (pending_ < 0) return owed > 0;
  const double amount = cfg_.massRate ? templateMass(req_.templates[static_cast<std::size_t>(pending_)]) : 1.0;
  return placesPiece(amount, owed, final);
}

void RateInsertionModule::additions(StepContext& ctx, std::vector<NewParticle>& out) {
  // Every input of the decision is global (time, pulse count, totals), so all ranks take it together.
  const double tol = 0.5 * ctx.dt;
  const std::int64_t n = scheduledPulses(tol);
  auto due = [&](std::int64_t k) { return ctx.time >= pulseTime(k) - tol; };
  auto inSchedule = [&](std::int64_t k) { return n < 0 || k < n; };
  if (disabled_ || every_ <= 0 || !due(pulses_)) return;
  const bool late = !inSchedule(pulses_);
  // After end_time a pulse runs, on the same grid of times, only while a piece the region had
  // no room for is still owed.
  if (late && !stillOwes(scheduledAmount(n) - delivered(), true)) return;
  const WallTimer timer;
  // An interval shorter than a step: the pulses of this step at once.
  while (due(pulses_ + 1) && inSchedule(pulses_ + 1) == !late) ++pulses_;
  ++pulses_;
  req_.final = !inSchedule(pulses_);
  req_.owed = scheduledAmount(late ? n : pulses_) - delivered();
  req_.pendingTemplate = pending_;

  double rNew = 0, rLocal = 0, rAll = 0;
  for (const auto& t : req_.templates) rNew = std::max(rNew, t.radius);
  for (int i = 0; i < ctx.store.nOwned(); ++i) rLocal = std::max(rLocal, ctx.store.radius()[i]);
  MPI_Allreduce(&rLocal, &rAll, 1, MPI_DOUBLE, MPI_MAX, ctx.comm.mpi());
  Vec3 lo, hi;
  pulseBounds(req_, domainLo_, domainHi_, lo, hi);
  const Vec3 margin = Vec3::Constant(rNew + rAll);
  const std::vector<Sphere> near = req_.checkOverlap ? gatherNear(ctx.store, ctx.comm.mpi(), lo - margin, hi + margin)
                                                     : std::vector<Sphere>{};

  const PulseOutcome pulse = placePulse(req_, rng_, near, walls_, ctx.time, domainLo_, domainHi_, periodic_);
  pending_ = pulse.pendingTemplate;
  for (const auto& p : pulse.particles) {
    const InsertTemplate& t = req_.templates[static_cast<std::size_t>(p.templ)];
    out.push_back({p.x, p.v, t.radius, t.material});
    ++inserted_;
    insertedMass_ += templateMass(t);
  }
  wallSeconds_ += timer.seconds();
  const char* unit = cfg_.massRate ? " kg" : " particle(s)";
  if (pulse.full && req_.final && !reportedLate_) {
    reportedLate_ = true;
    std::ostringstream s;
    s << "step " << ctx.step << ": insertion " << cfg_.id << " reached end_time " << fmtG(*cfg_.endTime) << " owing "
      << fmtG(scheduledAmount(n) - delivered()) << unit << " of " << fmtG(scheduledAmount(n)) << ": region '" << cfg_.region
      << "' is full; it places the rest every insert_every_time as the region frees up (said once; the summary's insertions "
         "say what is still owed at the end)";
    ctx.log.warn(s.str());
  } else if (pulse.full && !reportedFull_) {
    reportedFull_ = true;
    std::ostringstream s;
    s << "step " << ctx.step << ": insertion " << cfg_.id << " found region '" << cfg_.region << "' full: placed "
      << pulse.particles.size() << " particle(s) of " << fmtG(req_.owed) << unit
      << " owed; the rest is carried to the next insertions (said once; raise insertion_attempts, enlarge the region or "
         "lower the rate)";
    ctx.log.warn(s.str());
  }
}

bool RateInsertionModule::chargeComplete(double dt) const {
  if (disabled_) return true;
  const std::int64_t n = scheduledPulses(0.5 * dt);
  return n >= 0 && pulses_ >= n && !stillOwes(scheduledAmount(n) - delivered(), true);
}

void RateInsertionModule::idsAssigned(std::int64_t first, std::int64_t count) {
  if (count <= 0) return;
  const std::size_t k = idRanges_.size();
  if (k >= 2 && idRanges_[k - 2] + idRanges_[k - 1] == first) idRanges_[k - 1] += count;
  else idRanges_.insert(idRanges_.end(), {first, count});
}

bool RateInsertionModule::ownsId(std::int64_t id) const {
  // The last range starting at or before id.
  std::size_t lo = 0, hi = idRanges_.size() / 2;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (idRanges_[2 * mid] <= id) lo = mid + 1;
    else hi = mid;
  }
  return lo > 0 && id < idRanges_[2 * (lo - 1)] + idRanges_[2 * (lo - 1) + 1];
}

void RateInsertionModule::retiring(const ParticleStore& s, const std::vector<int>& owned, MPI_Comm comm, double time,
                                   double dt) {
  std::int64_t local = 0, global = 0;
  for (int i : owned) local += ownsId(s.id()[i]) ? 1 : 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT64_T, MPI_SUM, comm);
  melted_ += global;
  if (global > 0 && melted_ == inserted_ && chargeComplete(dt)) meltOut_ = time;
}

RateInsertionModule::Account RateInsertionModule::account(double dt) const {
  Account a;
  a.massRate = cfg_.massRate;
  const std::int64_t n = scheduledPulses(0.5 * dt);
  a.scheduled = scheduledAmount(n < 0 ? pulses_ : std::min(pulses_, n));
  a.delivered = delivered();
  a.count = inserted_;
  // A rest under half the next piece is the schedule rounded to whole pieces, not a shortfall.
  // Within the schedule a piece waits for the pulse that owes all of it.
  const bool final = n >= 0 && pulses_ >= n;
  a.shortfall = disabled_ || !stillOwes(a.scheduled - a.delivered, final) ? 0.0 : a.scheduled - a.delivered;
  return a;
}

std::vector<std::string> RateInsertionModule::columns() const {
  return {"id_" + cfg_.id + ".inserted", "id_" + cfg_.id + ".inserted_mass", "id_" + cfg_.id + ".melted"};
}

void RateInsertionModule::sample(const ParticleStore&, MPI_Comm, ModuleSample& out) const {
  out.columns.emplace_back("id_" + cfg_.id + ".inserted", static_cast<double>(inserted_));
  out.columns.emplace_back("id_" + cfg_.id + ".inserted_mass", insertedMass_);
  out.columns.emplace_back("id_" + cfg_.id + ".melted", static_cast<double>(melted_));
}

void RateInsertionModule::save(const ParticleStore&, MPI_Comm, SavedState& st) const {
  const std::string k = "insertion_" + cfg_.id;
  const auto& r = rng_.state();
  st.ints[k] = {pulses_, inserted_, pending_, disabled_ ? 1 : 0, reportedFull_ ? 1 : 0,
                static_cast<std::int64_t>(r[0]), static_cast<std::int64_t>(r[1]), static_cast<std::int64_t>(r[2]),
                static_cast<std::int64_t>(r[3])};
  st.reals[k + "_mass"] = {insertedMass_};
  // A default start_time is the time of the command, which a resume's replay does not know.
  st.reals[k + "_start"] = {cfg_.startTime};
  st.ints[k + "_ids"] = idRanges_;
  st.ints[k + "_melted"] = {melted_};
  st.reals[k + "_melt_out"] = {meltOut_};
}

void RateInsertionModule::load(const SavedState& st, int, const SourceLoc& loc) {
  // A checkpoint written before this insertion existed leaves it at its start.
  const std::string k = "insertion_" + cfg_.id;
  const auto it = st.ints.find(k);
  if (it == st.ints.end()) return;
  const auto& v = it->second;
  if (v.size() != 9)
    throw InputError(loc, "checkpoint state '" + k + "' has " + std::to_string(v.size()) + " values, not 9",
                     "the checkpoint was written by another meltdem version: start the run again");
  pulses_ = v[0];
  inserted_ = v[1];
  pending_ = static_cast<int>(v[2]);
  disabled_ = v[3] != 0;
  reportedFull_ = v[4] != 0;
  rng_.setState({static_cast<std::uint64_t>(v[5]), static_cast<std::uint64_t>(v[6]), static_cast<std::uint64_t>(v[7]),
                 static_cast<std::uint64_t>(v[8])});
  insertedMass_ = st.real(k + "_mass");
  cfg_.startTime = st.real(k + "_start", cfg_.startTime);
  // Older checkpoints lack the melt-out state: their pieces count as not yet melted.
  const auto ids = st.ints.find(k + "_ids");
  idRanges_ = ids != st.ints.end() && ids->second.size() % 2 == 0 ? ids->second : std::vector<std::int64_t>{};
  melted_ = st.integer(k + "_melted", 0);
  meltOut_ = st.real(k + "_melt_out", -1);
}

}  // namespace meltdem
