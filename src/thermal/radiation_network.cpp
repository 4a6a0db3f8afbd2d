#include "thermal/radiation_network.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <mpi.h>

#include "core/errors.hpp"

namespace meltdem::thermal {

namespace {
double pow4(double T) {
  const double t2 = T * T;
  return t2 * t2;
}
// The references of local particle i: x_ref (3 doubles), then r_ref.
Vec3 refPosition(const double* ref, int i) {
  const double* q = ref + 4 * static_cast<std::size_t>(i);
  return {q[0], q[1], q[2]};
}
double refRadius(const double* ref, int i) { return ref[4 * static_cast<std::size_t>(i) + 3]; }
}  // namespace

RadiationNetwork::RadiationNetwork(RadiationSettings settings, FieldId scaleField, FieldId refField, FieldId farField,
                                   FieldId farRefField)
    : set_(std::move(settings)), fScale_(scaleField), fRef_(refField), fFar_(farField), fFarRef_(farRefField) {
  env4_ = pow4(set_.surroundings);
}

double RadiationNetwork::listReach(double rmax) const {
  // A selected pair is within R/2 (ra + rb) of each other at the references; each reference
  // lags its particle by up to kRefresh r in position and in radius.
  const double R = set_.maxRelativeRadius;
  return (R - 2) * rmax + (R + 2) * kRefresh * rmax;
}

double RadiationNetwork::relativeRadiusWithin(double reach, double rmax) {
  return (reach / rmax + 2 - 2 * kRefresh) / (1 + kRefresh);  // listReach solved for R
}

namespace {
constexpr char kRef = 1, kFractions = 2, kUsed = 4;  // what a build must redo for a particle
}  // namespace

void RadiationNetwork::rebuildPairs(const ParticleStore& s, const NeighborList& list) {
  // The contact pairs and the far ones merged in the list's canonical order (the lower
  // rank of the two ends, then the higher): each particle meets its partners in increasing
  // rank, whichever list holds them.
  const auto& near = list.pairs();
  const auto& far = list.farPairs();
  const int* rk = list.canonicalRank().data();
  auto key = [&](const NeighborList::Pair& p) {
    return rk[p.a] < rk[p.b] ? std::pair{rk[p.a], rk[p.b]} : std::pair{rk[p.b], rk[p.a]};
  };
  pairs_.clear();
  std::size_t in = 0, jf = 0;
  while (in < near.size() || jf < far.size()) {
    const bool fromNear = jf == far.size() || (in < near.size() && key(near[in]) < key(far[jf]));
    const NeighborList::Pair& pr = fromNear ? near[in++] : far[jf++];
    pairs_.emplace_back(pr.a, pr.b);
  }
  const std::size_t nl = static_cast<std::size_t>(s.size()), np = pairs_.size();
  adjStart_.assign(nl + 1, 0);
  for (const auto& [a, b] : pairs_) {
    ++adjStart_[static_cast<std::size_t>(a) + 1];
    ++adjStart_[static_cast<std::size_t>(b) + 1];
  }
  for (std::size_t i = 0; i < nl; ++i) adjStart_[i + 1] += adjStart_[i];
  adj_.resize(2 * np);
  std::vector<int> at(adjStart_.begin(), adjStart_.end() - 1);
  for (std::size_t k = 0; k < np; ++k) {
    adj_[static_cast<std::size_t>(at[static_cast<std::size_t>(pairs_[k].first)]++)] = static_cast<int>(k);
    adj_[static_cast<std::size_t>(at[static_cast<std::size_t>(pairs_[k].second)]++)] = static_cast<int>(k);
  }
  af_.assign(np, 0.0);
  afScaled_.assign(np, 0.0);
  // One link per pair, G = 0 beyond the cutoff: a pair crossing it (some pair does at most
  // steps of a bed of thousands) changes a coefficient, not the list. Zero links add +0.
  links_.resize(np);
  for (std::size_t k = 0; k < np; ++k) links_[k] = {pairs_[k].first, pairs_[k].second, 0.0};
  pairF_.assign(nl, 0.0);
  used_.assign(nl, 0.0);
  area_.assign(nl, 0.0);
  refSeen_.clear();
  scaleSeen_.clear();
  pairsStale_ = false;
}

std::size_t RadiationNetwork::refreshReferences(ParticleStore& s, Comm& comm) {
  const int n = s.nOwned();
  double* ref = s.col<double>(fRef_);
  for (int i = 0; i < n; ++i) {
    double* q = ref + 4 * static_cast<std::size_t>(i);
    const double r = s.radius()[i], tol = kRefresh * r;
    const Vec3& x = s.x()[i];
    if ((x - refPosition(ref, i)).squaredNorm() > tol * tol || std::abs(r - q[3]) > tol) {
      q[0] = x[0], q[1] = x[1], q[2] = x[2], q[3] = r;
    }
  }
  comm.updateGhosts(s, {fRef_});
  ref = s.col<double>(fRef_);
  // The local particles whose references differ from those the cache holds (all of them
  // after a rebuild).
  const std::size_t nl = static_cast<std::size_t>(s.size());
  const bool all = refSeen_.size() != 4 * nl;
  if (all) refSeen_.assign(4 * nl, 0.0);
  dirty_.assign(nl, 0);
  dirtyList_.clear();
  for (std::size_t i = 0; i < nl; ++i) {
    const double* q = ref + 4 * i;
    double* seen = refSeen_.data() + 4 * i;
    if (!all && q[0] == seen[0] && q[1] == seen[1] && q[2] == seen[2] && q[3] == seen[3]) continue;
    std::copy_n(q, 4, seen);
    dirty_[i] = kRef | kFractions | kUsed;
    dirtyList_.push_back(static_cast<int>(i));
  }
  return dirtyList_.size();
}

double RadiationNetwork::pairArea(const ParticleStore& s, std::size_t k) const {
  // Within the cutoff at the references (a rule on per-particle values carried through
  // restarts, so no rebuild or restart changes it): the unblocked exchange area, else 0.
  const double* ref = s.col<double>(fRef_);
  const int a = pairs_[k].first, b = pairs_[k].second;
  const double ra = refRadius(ref, a), rb = refRadius(ref, b);
  const double cut = 0.5 * set_.maxRelativeRadius * (ra + rb);
  const double d2 = ((refPosition(ref, a) - refPosition(ref, b)) + (s.shift()[a] - s.shift()[b])).squaredNorm();
  return d2 > cut * cut ? 0.0 : table_.exchangeArea(ra, rb, std::sqrt(d2));
}

double RadiationNetwork::sumPairFractions(int i, const double* perPair) const {
  // Over i's pairs in the list's order: the same bits however the cache got here.
  double sum = 0;
  const double A = area_[static_cast<std::size_t>(i)];
  for (int e = adjStart_[static_cast<std::size_t>(i)]; e < adjStart_[static_cast<std::size_t>(i) + 1]; ++e)
    sum += perPair[adj_[static_cast<std::size_t>(e)]] / A;
  return sum;
}

void RadiationNetwork::build(ParticleStore& s, Comm& comm, const NeighborList& list, const ContactForces& contacts,
                             double time) {
  const int n = s.nOwned();
  const std::size_t nl = static_cast<std::size_t>(s.size());
  const std::int64_t* mat = s.material();
  const std::vector<double>& eps = set_.emissivity;
  auto epsOf = [&](int i) { return eps[static_cast<std::size_t>(mat[i])]; };
  if (pairsStale_ || adjStart_.size() != nl + 1) rebuildPairs(s, list);
  refreshReferences(s, comm);
  char* flag = dirty_.data();
  const double* ref = s.col<double>(fRef_);
  for (const int i : dirtyList_) {
    const double ri = refRadius(ref, i);
    area_[static_cast<std::size_t>(i)] = 4 * M_PI * ri * ri;
  }
  // The view factors of the pairs with a moved end; a changed one changes both ends' sums.
  for (const int i : dirtyList_)
    for (int e = adjStart_[static_cast<std::size_t>(i)]; e < adjStart_[static_cast<std::size_t>(i) + 1]; ++e) {
      const std::size_t k = static_cast<std::size_t>(adj_[static_cast<std::size_t>(e)]);
      const int a = pairs_[k].first, b = pairs_[k].second, other = a == i ? b : a;
      if ((flag[other] & kRef) && other < i) continue;  // done from the other end
      const double AF = pairArea(s, k);
      if (AF == af_[k]) continue;
      af_[k] = AF;
      flag[a] |= kFractions;
      flag[b] |= kFractions;
    }
  for (std::size_t i = 0; i < nl; ++i)
    if (flag[i] & kFractions) pairF_[i] = sumPairFractions(static_cast<int>(i), af_.data());
  // Each particle's unscaled view sum, and the ghosts' from their owners: its scale and how
  // much of its view its neighbours fill (the reflections' share that stays among them).
  viewSum_.assign(pairF_.begin(), pairF_.begin() + n);
  double* sum = s.col<double>(fScale_);
  std::copy(viewSum_.begin(), viewSum_.end(), sum);
  comm.updateGhosts(s, {fScale_});
  sum = s.col<double>(fScale_);
  auto scaleOf = [&](int i) { return 1 / std::max(1.0, sum[i]); };
  auto fillOf = [&](int i) { return std::min(1.0, sum[i]); };
  // The scaled pairs of every particle whose view sum or view factors changed.
  const bool allScales = scaleSeen_.size() != nl;
  if (allScales) scaleSeen_.assign(nl, 0.0);
  for (std::size_t i = 0; i < nl; ++i) {
    if (!allScales && scaleSeen_[i] == sum[i] && !(flag[i] & kFractions)) continue;
    scaleSeen_[i] = sum[i];
    for (int e = adjStart_[i]; e < adjStart_[i + 1]; ++e) {
      const std::size_t k = static_cast<std::size_t>(adj_[static_cast<std::size_t>(e)]);
      const int a = pairs_[k].first, b = pairs_[k].second;
      afScaled_[k] = af_[k] * std::min(scaleOf(a), scaleOf(b));
      flag[a] |= kUsed;
      flag[b] |= kUsed;
      links_[k].G = kStefanBoltzmann * pairGreyFactor(epsOf(a), epsOf(b), fillOf(a), fillOf(b)) * afScaled_[k];
    }
  }
  // What each changed particle's fractions leave is its far field.
  for (int i = 0; i < n; ++i)
    if (flag[i] & kUsed) used_[static_cast<std::size_t>(i)] = sumPairFractions(i, afScaled_.data());
  setScene(comm, contacts, time);
  const std::size_t stride = scene_.surfaces.size() + 1;
  if (stride > kFarSlots)
    // Refused before step 1 (HeatModule::checkRadiatingSurfaces); reached only when the
    // liquid's surface starts to radiate mid-run beside as many walls as the field holds.
    throw RuntimeFailure("radiation sees " + std::to_string(stride - 1) +
                         " surfaces (walls held at a temperature or refractory, and the liquid's surface once the pool "
                         "holds melt), more than " + std::to_string(kFarSlots - 1) +
                         ": join some walls into one mesh (a mesh is one surface however many triangles it has)");
  farStride_ = stride;
  farBase_.resize(static_cast<std::size_t>(n));
  farWalls_.resize(static_cast<std::size_t>(n));
  fEnv_.resize(static_cast<std::size_t>(n));
  // A particle is traced again when surfaces move, or its own trace is stale: the surfaces
  // changed (their count, the bath's level), it moved, its radius or its far fraction
  // changed beyond the tolerance (RadiationSettings::farTolerance), or it had no far field
  // (all taken by neighbours, or under the liquid) and has one now. The rule reads only the
  // particle's own fields: the same on any rank count and after a restart.
  const bool all = std::any_of(scene_.surfaces.begin(), scene_.surfaces.end(), [](const FarSurface& f) { return f.moves(); });
  const double level = free_ ? free_->level : 0.0;
  const double* farRef = s.col<double>(fFarRef_);
  stale_.assign(static_cast<std::size_t>(n), 0);
  bool anyStale = false;
  for (int i = 0; i < n; ++i) {
    const std::size_t iu = static_cast<std::size_t>(i);
    const double f = std::max(0.0, 1 - used_[iu]), r = refRadius(ref, i);
    const double* q = farRef + kFarRefSlots * iu;
    const double T = set_.farTolerance, tol = T * std::max(r, q[7]), fe = farFraction(i, f);
    stale_[iu] = all || q[3] == 0 || q[5] != static_cast<double>(stride) || q[6] != level ||
                 (refPosition(ref, i) - Vec3(q[0], q[1], q[2])).squaredNorm() > tol * tol ||
                 std::abs(r - q[3]) > T * r || std::abs(fe - q[4]) > T || (q[4] == 0) != (fe == 0);
    anyStale = anyStale || stale_[iu];
  }
  if (set_.rays > 0)
    refreshMedium(s, comm, anyStale,
                  std::any_of(dirtyList_.begin(), dirtyList_.end(), [n](int i) { return i < n; }));
  for (int i = 0; i < n; ++i) {
    const std::size_t iu = static_cast<std::size_t>(i);
    const double f = std::max(0.0, 1 - used_[iu]);
    if (stale_[iu]) traceFarField(s, i);
    // This step's fraction times the shares of the last trace.
    const double* sh = s.col<double>(fFar_) + kFarSlots * iu;
    farBase_[iu] = kStefanBoltzmann * epsOf(i) * area_[iu] * f;
    double walls = 0;
    for (std::size_t k = 0; k + 1 < stride; ++k)
      if (scene_.surfaces[k].sink) walls += sh[k];
    farWalls_[iu] = f * walls;
    fEnv_[iu] = f * sh[stride - 1];
  }
}

void RadiationNetwork::setScene(const Comm& comm, const ContactForces& contacts, double time) {
  // The walls a ray can meet, in deck order: those held at a temperature (grey sinks), and
  // without one, when the deck makes them refractory.
  const auto& walls = contacts.walls();
  const auto& eps = set_.emissivity;
  scene_.surfaces.clear();
  sinkT_.clear();
  sinkT4_.clear();
  for (const auto& w : walls) {
    if (!seesWall(*w)) continue;
    const bool sink = w->temperature().has_value();
    FarSurface f;
    f.wall = w.get();
    f.emissivity = sink ? eps[static_cast<std::size_t>(w->material())] : 0.0;
    f.sink = sink;
    scene_.surfaces.push_back(f);
    sinkT_.push_back(sink ? *w->temperature() : 0.0);
    sinkT4_.push_back(pow4(sinkT_.back()));
  }
  const Decomposition& dec = comm.decomposition();
  if (free_) {
    const double q = kLevelQuantum * (dec.hi() - dec.lo()).norm();
    free_->level = std::round(free_->level / q) * q;
    FarSurface f;
    f.n = free_->up;
    f.offset = free_->level;
    f.emissivity = free_->emissivity;
    scene_.surfaces.push_back(f);
    sinkT_.push_back(free_->temperature);
    sinkT4_.push_back(pow4(free_->temperature));
  }
  scene_.lo = dec.lo();
  scene_.hi = dec.hi();
  scene_.periodic = dec.periodicFlags();
  scene_.time = time;
  scene_.rays = set_.rays;
  scene_.medium = &medium_;
}

void RadiationNetwork::refreshMedium(const ParticleStore& s, Comm& comm, bool anyStale, bool changed) {
  const Decomposition& dec = comm.decomposition();
  const int n = s.nOwned();
  const double* ref = s.col<double>(fRef_);
  double rmax = 0;
  for (int i = 0; i < n; ++i) rmax = std::max(rmax, refRadius(ref, i));
  double local[3] = {anyStale ? 1.0 : 0.0, changed ? 1.0 : 0.0, rmax}, global[3];
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_MAX, comm.mpi());
  if (global[1] > 0 || dec.lo() != mediumLo_ || dec.hi() != mediumHi_) mediumStale_ = true;
  if (global[0] == 0 || !mediumStale_) return;
  mediumLo_ = dec.lo();
  mediumHi_ = dec.hi();
  medium_ = mediumShape(dec.lo(), dec.hi(), global[2]);
  binX_.resize(static_cast<std::size_t>(n));
  binR_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    binX_[static_cast<std::size_t>(i)] = refPosition(ref, i);
    binR_[static_cast<std::size_t>(i)] = refRadius(ref, i);
  }
  mediumSums_.assign(2 * medium_.cells(), 0);
  binParticles(medium_, binX_, binR_, mediumSums_);
  MPI_Allreduce(MPI_IN_PLACE, mediumSums_.data(), static_cast<int>(mediumSums_.size()), MPI_INT64_T, MPI_SUM,
                comm.mpi());
  setExtinction(medium_, mediumSums_);
  mediumStale_ = false;
}

void RadiationNetwork::traceFarField(ParticleStore& s, int i) {
  const std::size_t iu = static_cast<std::size_t>(i), stride = farStride_, ns = stride - 1;
  const double* ref = s.col<double>(fRef_);
  double* sh = s.col<double>(fFar_) + kFarSlots * iu;
  double* q = s.col<double>(fFarRef_) + kFarRefSlots * iu;
  const double f = farFraction(i, std::max(0.0, 1 - used_[iu]));
  const Vec3 x = refPosition(ref, i);
  q[0] = x[0], q[1] = x[1], q[2] = x[2], q[3] = refRadius(ref, i), q[4] = f;
  q[5] = static_cast<double>(stride), q[6] = free_ ? free_->level : 0.0, q[7] = 0;
  std::fill_n(sh, kFarSlots, 0.0);
  if (f == 0) return;  // nothing beyond the neighbours, or all under the liquid
  sharesBuf_.assign(stride, 0.0);
  int free = 0;
  if ((ns > 0 || !medium_.clear()) && set_.rays > 0) {
    // The neighbours that take part of the view (within the cutoff), where the references put them.
    // They and the particle itself leave holes in the medium, where their owners binned them.
    nearBuf_.clear();
    holesBuf_.clear();
    if (!medium_.clear()) holesBuf_.push_back(mediumHole(medium_, refPosition(ref, i), refRadius(ref, i)));
    for (int e = adjStart_[iu]; e < adjStart_[iu + 1]; ++e) {
      const std::size_t k = static_cast<std::size_t>(adj_[static_cast<std::size_t>(e)]);
      if (af_[k] == 0) continue;
      const int o = pairs_[k].first == i ? pairs_[k].second : pairs_[k].first;
      nearBuf_.push_back({refPosition(ref, o) + s.shift()[o], refRadius(ref, o)});
      if (!medium_.clear()) holesBuf_.push_back(mediumHole(medium_, refPosition(ref, o), refRadius(ref, o)));
    }
    const std::uint64_t seed = 0x6a09e667f3bcc909ULL ^ static_cast<std::uint64_t>(s.id()[i]);
    free = farShares(scene_, refPosition(ref, i) + s.shift()[i], refRadius(ref, i),
                     set_.emissivity[static_cast<std::size_t>(s.material()[i])], nearBuf_, seed, sharesBuf_, farWork_,
                     holesBuf_);
  }
  if (free == 0) sharesBuf_[ns] = 1;  // nothing to see, or no free direction: all leaves
  if (free > 0 && std::isfinite(farWork_.nearest)) q[7] = farWork_.nearest;
  std::copy_n(sharesBuf_.begin(), stride, sh);
}

ViewShares RadiationNetwork::viewShares(int i) const {
  const std::size_t iu = static_cast<std::size_t>(i);
  return {used_[iu], farWalls_[iu], fEnv_[iu]};
}

template <bool kWithConductance, bool kDry>
void RadiationNetwork::linkRates(const double* T4, double* q, double* g) const {
  // d/dT of G (T_i^4 - T_j^4) is 4 G T_i^3 on the diagonal and 4 G T_j^3 off it: 4 G
  // max(T_i, T_j)^3 on both keeps the off-diagonal sum below the diagonal (the Gershgorin
  // bound the conduction limit rests on).
  const double* T3 = t3_.data();
  for (const Link& l : links_) {
    double G = l.G;
    if constexpr (kDry) G *= std::min(dry_[l.a], dry_[l.b]);
    const double flow = G * (T4[l.b] - T4[l.a]);
    q[l.a] += flow;
    q[l.b] -= flow;
    if constexpr (kWithConductance) {
      const double h = 4 * G * std::max(T3[l.a], T3[l.b]);
      g[l.a] += h;
      g[l.b] += h;
    }
  }
}

void RadiationNetwork::heatRates(const ParticleStore& s, const double* T, double* q, double* lost, double* g,
                                 double* lostEnv) const {
  const int n = s.nOwned();
  const std::size_t nl = static_cast<std::size_t>(s.size());
  // T^4 (and T^3 for the conductances) once per particle, not twice per link.
  t4_.resize(nl);
  for (std::size_t i = 0; i < nl; ++i) t4_[i] = pow4(T[i]);
  if (g) {
    t3_.resize(nl);
    for (std::size_t i = 0; i < nl; ++i) t3_[i] = T[i] * T[i] * T[i];
    std::fill_n(g, nl, 0.0);
    if (dry_) linkRates<true, true>(t4_.data(), q, g);
    else linkRates<true, false>(t4_.data(), q, g);
  } else {
    if (dry_) linkRates<false, true>(t4_.data(), q, g);
    else linkRates<false, false>(t4_.data(), q, g);
  }
  auto dryOf = [&](int i) { return dry_ ? dry_[i] : 1.0; };
  auto cube = [](double t) { return t * t * t; };
  const std::size_t stride = farStride_, ns = stride - 1;
  for (int i = 0; i < n; ++i) {
    const std::size_t iu = static_cast<std::size_t>(i);
    const double di = dryOf(i), Ti4 = t4_[iu];
    const double* sh = s.col<double>(fFar_) + kFarSlots * iu;
    const double base = farBase_[iu] * di;
    double out = 0;
    for (std::size_t k = 0; k < ns; ++k) {
      if (sh[k] == 0) continue;
      const double Gk = base * sh[k];
      out += Gk * (Ti4 - sinkT4_[k]);
      if (g) g[i] += 4 * Gk * cube(std::max(T[i], sinkT_[k]));
    }
    const double Ge = base * sh[ns], toEnv = Ge * (Ti4 - env4_);
    out += toEnv;
    if (lostEnv) lostEnv[i] = toEnv;
    if (g) g[i] += 4 * Ge * cube(std::max(T[i], set_.surroundings));
    lost[i] = out;
    q[i] -= out;
  }
}

}  // namespace meltdem::thermal
