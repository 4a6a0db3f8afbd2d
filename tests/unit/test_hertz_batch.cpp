// The one contact law (contact::law, contact_law_impl.hpp) at zero tolerance, through both
// of its entries: the SIMD batch (contact/hertz_batch.hpp) on every instruction set this CPU
// runs, and the scalar evaluateT with the shared geometry (pairGeometry, wallGeometry).
// Both are compared bit for bit with `reference`, the same law written independently on
// Eigen vectors with branches: it fixes the law's bits, so a change of operation order in
// the shared body fails here (test_contact_law and test_contact_impact check the law
// against closed forms). Lanes slide, stick, drop a spring left along the normal, have
// fixed partners, do not turn, or have coincident centres; all tangential x rolling models,
// Hertz and (scalar) Hooke, pairs and walls (batched too: walls that move and turn).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "contact/hertz_batch.hpp"
#include "core/rng.hpp"

namespace meltdem::contact {
namespace {

using cmd::NormalModel;
using cmd::RollingModel;
using cmd::TangentialModel;

// ---- the oracle: the law and the pair loop's geometry on Eigen vectors ------------------
double referenceHookeStiffness(const PairParams& p, double Reff, double meff) {
  const double sqrtR = std::sqrt(Reff);
  const double V = p.characteristicVelocity;
  return (16.0 / 15.0) * sqrtR * p.Estar *
         std::pow(15.0 * meff * V * V / (16.0 * sqrtR * p.Estar), 0.2);
}

// The Hertz damping needs no calibration (contact_law.cpp); multiplying by 1 is exact, which
// this factor shows by being here and not in the law.
constexpr double kDampingScale = 1.0;

template <NormalModel N, TangentialModel T, RollingModel R>
ContactResult reference(const PairParams& p, const ContactGeom& g, Vec3& history, double dt) {
  const Vec3& n = g.n;
  const double d = g.overlap;
  const double m = g.meff;
  const Vec3 vc = (g.va + g.wa.cross(-g.armA * n)) - (g.vb + g.wb.cross(g.armB * n));
  const double vn = vc.dot(n);
  const Vec3 vt = vc - vn * n;
  ContactResult r;
  r.contactRadius = std::sqrt(g.Reff * d);
  double fel, gn, kt, gt, energy;
  if constexpr (N == NormalModel::Hertz) {
    const double a = r.contactRadius;
    const double Sn = 2.0 * p.Estar * a;
    const double damp = -kTwoSqrtFiveSixths * p.beta * kDampingScale;
    fel = (2.0 / 3.0) * Sn * d;
    energy = 0.4 * fel * d;
    gn = damp * std::sqrt(Sn * m);
    kt = 8.0 * p.Gstar * a;
    gt = gn * p.tangentialDampingRatio;
  } else {
    const double kn = referenceHookeStiffness(p, g.Reff, m);
    fel = kn * d;
    energy = 0.5 * kn * d * d;
    gn = -2.0 * p.beta * std::sqrt(m * kn);
    kt = kn;
    gt = gn;
  }
  const double fn = fel - gn * vn;
  r.normalForce = fn;
  const double fnCap = p.friction * std::abs(fn);
  Vec3 ft;
  if constexpr (T == TangentialModel::History) {
    Vec3 xi = history;
    const double xiN = xi.dot(n);
    const double old2 = xi.squaredNorm();
    xi -= xiN * n;
    const double new2 = xi.squaredNorm();
    xi *= new2 > 1e-24 * old2 ? std::sqrt(old2 / new2) : 0.0;
    xi += vt * dt;
    ft = -kt * xi - gt * vt;
    const double ft2 = ft.squaredNorm();
    if (ft2 > fnCap * fnCap) {
      ft *= fnCap / std::sqrt(ft2);
      xi = kt > 0 ? Vec3(-(ft + gt * vt) * (1.0 / kt)) : Vec3::Zero();
    }
    history = xi;
    energy += 0.5 * kt * xi.squaredNorm();
  } else {
    (void)history;
    (void)dt;
    ft = -gt * vt;
    const double ft2 = ft.squaredNorm();
    if (ft2 > fnCap * fnCap) ft *= fnCap / std::sqrt(ft2);
  }
  r.force = fn * n + ft;
  const Vec3 nxft = n.cross(ft);
  r.torqueA = -g.armA * nxft;
  r.torqueB = -g.armB * nxft;
  if constexpr (R == RollingModel::Cdt) {
    const Vec3 wr = g.wa - g.wb;
    const double wr2 = wr.squaredNorm();
    if (wr2 > 1e-24) {
      const Vec3 tr = (-p.rollingFriction * g.Reff * std::abs(fn) / std::sqrt(wr2)) * wr;
      r.torqueA += tr;
      r.torqueB -= tr;
    }
  }
  r.elasticEnergy = energy;
  return r;
}

struct Lane {
  Vec3 d, va, vb, wa, wb, hist;
  double ra, rb, ma, mb;
  bool fixedA, fixedB;
  int params;  // which of the two material pairs
};

ContactGeom referencePairGeometry(const Lane& l) {
  ContactGeom g;
  const double dist = std::sqrt(l.d.squaredNorm());
  const double rsum = l.ra + l.rb;
  g.overlap = rsum - dist;
  g.n = dist > 0 ? Vec3(l.d * (1.0 / dist)) : Vec3(0, 0, 1);
  g.Reff = l.ra * l.rb / rsum;
  if (l.fixedA && !l.fixedB) g.meff = l.mb;
  else if (l.fixedB && !l.fixedA) g.meff = l.ma;
  else g.meff = l.ma * l.mb / (l.ma + l.mb);
  g.armA = l.ra - 0.5 * g.overlap;
  g.armB = l.rb - 0.5 * g.overlap;
  g.va = l.va;
  g.vb = l.vb;
  g.wa = l.wa;
  g.wb = l.wb;
  return g;
}

// Particle a of the lane on a wall with normal d / |d| and overlap ra + rb - |d|.
ContactGeom referenceWallGeometry(const Lane& l) {
  ContactGeom g;
  g.overlap = l.ra + l.rb - l.d.norm();
  g.n = l.d.normalized();
  g.Reff = l.ra;
  g.meff = l.ma;
  g.armA = l.ra - g.overlap;
  g.armB = 0;
  g.va = l.va;
  g.wa = l.wa;
  return g;
}

// ---- lanes ------------------------------------------------------------------------------
Vec3 randomUnit(Rng& rng) {
  for (;;) {
    const Vec3 u(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (u.squaredNorm() > 1e-2 && u.squaredNorm() < 1) return u.normalized();
  }
}

// Lane k: mostly ordinary contacts, every few lanes a special case. `wall`: no coincident
// centres (a wall contact always has a normal).
Lane makeLane(Rng& rng, int k, bool wall = false) {
  Lane l;
  l.ra = rng.uniform(0.5e-3, 1.5e-3);
  l.rb = rng.uniform(0.5e-3, 1.5e-3);
  const Vec3 n = randomUnit(rng);
  const double dist = (l.ra + l.rb) * (1 - rng.uniform(1e-5, 0.05));
  l.d = dist * n;
  l.ma = 2500 * 4.18879 * l.ra * l.ra * l.ra;
  l.mb = 2500 * 4.18879 * l.rb * l.rb * l.rb;
  l.fixedA = l.fixedB = false;
  l.va = 0.5 * randomUnit(rng);
  l.vb = 0.5 * randomUnit(rng);
  l.wa = 300 * randomUnit(rng);
  l.wb = 300 * randomUnit(rng);
  // Springs from stuck (small) to far beyond the Coulomb limit (sliding).
  l.hist = rng.uniform(0, 1) < 0.5 ? Vec3(1e-7 * randomUnit(rng)) : Vec3(1e-4 * randomUnit(rng));
  l.params = k % 2;
  switch (k % 7) {
    case 1: l.hist = Vec3::Zero(); break;            // fresh contact
    case 2: l.hist = 3e-6 * n; break;                // spring along n: dropped
    case 3: l.fixedA = true; break;                  // a is fixed
    case 4: l.wb = l.wa; break;                      // no relative rotation
    case 5: l.va = l.vb = Vec3::Zero(); l.wa = l.wb = Vec3::Zero(); break;  // at rest
    case 6: if (k % 3 == 0 && !wall) l.d = Vec3::Zero(); break;  // coincident centres
    default: break;
  }
  if (k % 13 == 4) l.fixedB = true;                  // b is fixed
  if (k % 17 == 10) l.fixedA = l.fixedB = true;      // both fixed
  return l;
}

void fill(HertzBatch& b, int k, const Lane& l, const PairParams& p) {
  b.dx[k] = l.d.x(); b.dy[k] = l.d.y(); b.dz[k] = l.d.z();
  b.ra[k] = l.ra; b.rb[k] = l.rb; b.ma[k] = l.ma; b.mb[k] = l.mb;
  b.fixedA[k] = l.fixedA ? 1 : 0; b.fixedB[k] = l.fixedB ? 1 : 0;
  b.setMotion(k, l.va, l.vb, l.wa, l.wb);
  b.setParams(k, lawParams<NormalModel::Hertz>(p));
  b.setSpring(k, l.hist);
}

void expectBits(double got, double want, const char* what, int lane) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want))
      << what << " of lane " << lane << ": " << got << ", reference " << want;
}
void expectBits(const Vec3& got, const Vec3& want, const char* what, int lane) {
  for (int c = 0; c < 3; ++c) expectBits(got[c], want[c], what, lane);
}

template <NormalModel N>
std::vector<PairParams> pairParams() {
  return {mixPair({5e6, 0.25}, {5e6, 0.25}, 0.9, 0.5, 0.1, N, 1.5),
          mixPair({70e9, 0.22}, {200e9, 0.3}, 0.5, 0.3, 0.02, N, 0.7)};
}

constexpr double kDt = 1e-5;

// ---- the batch --------------------------------------------------------------------------
template <TangentialModel T, RollingModel R>
void compareBatch(SimdIsa isa, int n) {
  const auto pairs = pairParams<NormalModel::Hertz>();
  Rng rng(20261212 + static_cast<std::uint64_t>(n));
  std::vector<Lane> lanes;
  auto batch = std::make_unique<HertzBatch>();
  for (int k = 0; k < n; ++k) {
    lanes.push_back(makeLane(rng, k));
    fill(*batch, k, lanes.back(), pairs[static_cast<std::size_t>(lanes.back().params)]);
  }
  hertzBatch<T, R>(*batch, n, kDt, isa);
  int sliding = 0;
  for (int k = 0; k < n; ++k) {
    const Lane& l = lanes[static_cast<std::size_t>(k)];
    const PairParams& p = pairs[static_cast<std::size_t>(l.params)];
    const ContactGeom g = referencePairGeometry(l);
    Vec3 h = l.hist;
    const ContactResult r = reference<NormalModel::Hertz, T, R>(p, g, h, kDt);
    const HertzBatch& b = *batch;
    expectBits(Vec3(b.fx[k], b.fy[k], b.fz[k]), r.force, "force", k);
    expectBits(Vec3(b.tax[k], b.tay[k], b.taz[k]), r.torqueA, "torque a", k);
    expectBits(Vec3(b.tbx[k], b.tby[k], b.tbz[k]), r.torqueB, "torque b", k);
    expectBits(b.contactRadius[k], r.contactRadius, "contact radius", k);
    expectBits(b.energy[k], r.elasticEnergy, "elastic energy", k);
    expectBits(b.overlap[k], g.overlap, "overlap", k);
    expectBits(b.ratio[k], g.overlap / std::min(l.ra, l.rb), "overlap ratio", k);
    if constexpr (T == TangentialModel::History) expectBits(Vec3(b.hx[k], b.hy[k], b.hz[k]), h, "spring", k);
    const Vec3 ft = r.force - r.force.dot(g.n) * g.n;
    if (ft.norm() >= p.friction * std::abs(r.normalForce) * (1 - 1e-12)) ++sliding;
  }
  // A full batch covers both branches of the Coulomb cap: some lanes slide, some stick.
  if (n == HertzBatch::kLanes) {
    EXPECT_GT(sliding, 0);
    EXPECT_LT(sliding, n);
  }
}

// compare(isa, n) on every ISA this CPU runs, for full, vector + remainder and short batches.
void checkOnEveryIsaAndLength(void (*compare)(SimdIsa, int)) {
  for (const SimdIsa isa : {SimdIsa::Baseline, SimdIsa::Avx2, SimdIsa::Avx512}) {
    if (!isaAvailable(isa)) continue;
    SCOPED_TRACE(isaName(isa));
    for (const int n : {HertzBatch::kLanes, 37, 5}) {
      SCOPED_TRACE(n);
      compare(isa, n);
    }
  }
}

template <TangentialModel T, RollingModel R>
void expectBatchMatchesReferenceOnAllIsas() {
  checkOnEveryIsaAndLength(&compareBatch<T, R>);
}

TEST(HertzBatch, HistoryNoRollingMatchesReferenceBitForBit) {
  expectBatchMatchesReferenceOnAllIsas<TangentialModel::History, RollingModel::Off>();
}
TEST(HertzBatch, HistoryRollingMatchesReferenceBitForBit) {
  expectBatchMatchesReferenceOnAllIsas<TangentialModel::History, RollingModel::Cdt>();
}
TEST(HertzBatch, DashpotNoRollingMatchesReferenceBitForBit) {
  expectBatchMatchesReferenceOnAllIsas<TangentialModel::NoHistory, RollingModel::Off>();
}
TEST(HertzBatch, DashpotRollingMatchesReferenceBitForBit) {
  expectBatchMatchesReferenceOnAllIsas<TangentialModel::NoHistory, RollingModel::Cdt>();
}

// Wall lanes: particle a of each lane on a wall that moves with the lane's vb and turns
// with its wb (as a mesh's surface velocity and angular velocity at the contact).
template <TangentialModel T, RollingModel R>
void compareWallBatch(SimdIsa isa, int n) {
  const auto pairs = pairParams<NormalModel::Hertz>();
  Rng rng(20261218 + static_cast<std::uint64_t>(n));
  std::vector<Lane> lanes;
  auto batch = std::make_unique<HertzBatch>();
  HertzBatch& b = *batch;
  for (int k = 0; k < n; ++k) {
    lanes.push_back(makeLane(rng, k, true));
    const Lane& l = lanes.back();
    fill(b, k, l, pairs[static_cast<std::size_t>(l.params)]);
    const ContactGeom g = referenceWallGeometry(l);
    b.overlap[k] = g.overlap;
    b.dx[k] = g.n.x(); b.dy[k] = g.n.y(); b.dz[k] = g.n.z();
    b.rb[k] = b.mb[k] = std::nan("");  // not read
  }
  hertzWallBatch<T, R>(b, n, kDt, isa);
  for (int k = 0; k < n; ++k) {
    const Lane& l = lanes[static_cast<std::size_t>(k)];
    const PairParams& p = pairs[static_cast<std::size_t>(l.params)];
    ContactGeom g = referenceWallGeometry(l);
    g.vb = l.vb;
    g.wb = l.wb;
    Vec3 h = l.hist;
    const ContactResult r = reference<NormalModel::Hertz, T, R>(p, g, h, kDt);
    expectBits(Vec3(b.fx[k], b.fy[k], b.fz[k]), r.force, "wall force", k);
    expectBits(Vec3(b.tax[k], b.tay[k], b.taz[k]), r.torqueA, "wall torque a", k);
    expectBits(Vec3(b.tbx[k], b.tby[k], b.tbz[k]), r.torqueB, "wall torque b", k);
    expectBits(b.contactRadius[k], r.contactRadius, "wall contact radius", k);
    expectBits(b.energy[k], r.elasticEnergy, "wall elastic energy", k);
    expectBits(b.overlap[k], g.overlap, "wall overlap", k);
    expectBits(b.ratio[k], g.overlap / l.ra, "wall overlap ratio", k);
    if constexpr (T == TangentialModel::History) expectBits(Vec3(b.hx[k], b.hy[k], b.hz[k]), h, "wall spring", k);
  }
}

template <TangentialModel T, RollingModel R>
void expectWallBatchMatchesReferenceOnAllIsas() {
  checkOnEveryIsaAndLength(&compareWallBatch<T, R>);
}

TEST(HertzBatch, WallLanesMatchReferenceBitForBit) {
  expectWallBatchMatchesReferenceOnAllIsas<TangentialModel::History, RollingModel::Off>();
  expectWallBatchMatchesReferenceOnAllIsas<TangentialModel::History, RollingModel::Cdt>();
  expectWallBatchMatchesReferenceOnAllIsas<TangentialModel::NoHistory, RollingModel::Off>();
  expectWallBatchMatchesReferenceOnAllIsas<TangentialModel::NoHistory, RollingModel::Cdt>();
}

TEST(HertzBatch, BaselineAlwaysAvailableAndBestIsAvailable) {
  EXPECT_TRUE(isaAvailable(SimdIsa::Baseline));
  EXPECT_TRUE(isaAvailable(bestIsa()));
}

// ---- the scalar law with the shared geometry --------------------------------------------
void expectSame(const ContactResult& got, const ContactResult& want, int k) {
  expectBits(got.force, want.force, "force", k);
  expectBits(got.torqueA, want.torqueA, "torque a", k);
  expectBits(got.torqueB, want.torqueB, "torque b", k);
  expectBits(got.normalForce, want.normalForce, "normal force", k);
  expectBits(got.contactRadius, want.contactRadius, "contact radius", k);
  expectBits(got.elasticEnergy, want.elasticEnergy, "elastic energy", k);
}

template <NormalModel N, TangentialModel T, RollingModel R>
void compareScalar() {
  const auto pairs = pairParams<N>();
  Rng rng(20261217);
  for (int k = 0; k < 500; ++k) {
    // Pairs: pairGeometry from the centre offset, as the Hooke pair loop calls it.
    const Lane l = makeLane(rng, k);
    const PairParams& p = pairs[static_cast<std::size_t>(l.params)];
    const ContactGeom want = referencePairGeometry(l);
    const Geometry geo = pairGeometry(d3(l.d), l.ra, l.rb, l.ma, l.mb, l.fixedA, l.fixedB);
    const ContactGeom got = contactGeom(geo, l.va, l.vb, l.wa, l.wb);
    expectBits(got.overlap, want.overlap, "overlap", k);
    expectBits(got.n, want.n, "normal", k);
    expectBits(got.Reff, want.Reff, "R*", k);
    expectBits(got.meff, want.meff, "m*", k);
    expectBits(got.armA, want.armA, "arm a", k);
    expectBits(got.armB, want.armB, "arm b", k);
    Vec3 h1 = l.hist, h2 = l.hist;
    expectSame(evaluateT<N, T, R>(p, got, h1, kDt), reference<N, T, R>(p, want, h2, kDt), k);
    expectBits(h1, h2, "spring", k);

    // Walls: wallGeometry, as the wall loop calls it.
    const Lane lw = makeLane(rng, k, true);
    const ContactGeom wantW = referenceWallGeometry(lw);
    const ContactGeom gotW = contactGeom(wallGeometry(wantW.overlap, d3(wantW.n), lw.ra, lw.ma), lw.va,
                                         Vec3::Zero(), lw.wa, Vec3::Zero());
    Vec3 w1 = lw.hist, w2 = lw.hist;
    expectSame(evaluateT<N, T, R>(p, gotW, w1, kDt), reference<N, T, R>(p, wantW, w2, kDt), k);
    expectBits(w1, w2, "wall spring", k);
  }
}

template <NormalModel N>
void expectScalarLawMatchesReferenceForAllModels() {
  compareScalar<N, TangentialModel::History, RollingModel::Off>();
  compareScalar<N, TangentialModel::History, RollingModel::Cdt>();
  compareScalar<N, TangentialModel::NoHistory, RollingModel::Off>();
  compareScalar<N, TangentialModel::NoHistory, RollingModel::Cdt>();
}

TEST(ScalarLaw, HertzPairsAndWallsMatchReferenceBitForBit) { expectScalarLawMatchesReferenceForAllModels<NormalModel::Hertz>(); }
TEST(ScalarLaw, HookePairsAndWallsMatchReferenceBitForBit) { expectScalarLawMatchesReferenceForAllModels<NormalModel::Hooke>(); }

}  // namespace
}  // namespace meltdem::contact
