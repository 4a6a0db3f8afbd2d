// Comm on hand-made particle sets, at 1, 2 and 4 ranks: a lattice that puts particles next
// to every face, edge and corner of every subdomain, periodic in every axis. The expected
// ghosts come from a brute-force search over the global set and all 27 periodic images.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <map>
#include <set>

#include "parallel/comm.hpp"

using namespace meltdem;

namespace {
constexpr int kSide = 10;
const Vec3 kLo(0, 0, 0), kHi(1.0, 0.8, 1.2);

Vec3 latticePoint(int k) {
  const int i = k % kSide, j = (k / kSide) % kSide, l = k / (kSide * kSide);
  const Vec3 len = kHi - kLo;
  return Vec3((i + 0.5) / kSide * len.x(), (j + 0.5) / kSide * len.y(), (l + 0.5) / kSide * len.z());
}

Comm makeComm(std::array<bool, 3> periodic) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const auto grid = Decomposition::chooseGrid(size, kHi - kLo);
  return Comm(MPI_COMM_WORLD, Decomposition(kLo, kHi, periodic, grid, rank));
}

void fillOwned(ParticleStore& s, const Comm& c) {
  for (int k = 0; k < kSide * kSide * kSide; ++k) {
    const Vec3 x = latticePoint(k);
    if (c.decomposition().ownerOf(x) != c.rank()) continue;
    const int i = s.appendOwned();
    s.id()[i] = k;
    s.x()[i] = x;
    s.radius()[i] = 0.01;
  }
}

long long globalSum(long long v) {
  long long g = 0;
  MPI_Allreduce(&v, &g, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return g;
}
}  // namespace

TEST(Comm, GhostsMatchBruteForceWithPeriodicImages) {
  Comm comm = makeComm({true, true, true});
  ParticleStore s;
  fillOwned(s, comm);
  const double cutoff = 0.23;  // no lattice point lies exactly on a slab edge
  comm.exchangeGhosts(s, cutoff);
  const Vec3 len = kHi - kLo;
  const Vec3 lo = comm.decomposition().subLo(), hi = comm.decomposition().subHi();

  // Every image of every particle within `cutoff` of this subdomain must be here, once.
  std::set<std::tuple<std::int64_t, long, long, long>> expected, found;
  for (int k = 0; k < kSide * kSide * kSide; ++k)
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int c = -1; c <= 1; ++c) {
          const Vec3 shift(a * len.x(), b * len.y(), c * len.z());
          const Vec3 p = latticePoint(k) + shift;
          bool inside = true, near = true;
          for (int d = 0; d < 3; ++d) {
            inside = inside && p[d] >= lo[d] && p[d] < hi[d];
            near = near && p[d] >= lo[d] - cutoff && p[d] < hi[d] + cutoff;
          }
          if (near && !inside) expected.insert({k, std::lround(shift.x() * 1e6), std::lround(shift.y() * 1e6), std::lround(shift.z() * 1e6)});
        }
  for (int g = s.nOwned(); g < s.size(); ++g) {
    const Vec3 sh = s.shift()[g];
    // The ghost keeps the owner's bits; its image position is x + shift.
    EXPECT_EQ(s.x()[g], latticePoint(static_cast<int>(s.id()[g])));
    EXPECT_TRUE(found.insert({s.id()[g], std::lround(sh.x() * 1e6), std::lround(sh.y() * 1e6), std::lround(sh.z() * 1e6)}).second)
        << "ghost " << s.id()[g] << " duplicated";
  }
  for (const auto& e : expected) EXPECT_TRUE(found.count(e)) << "missing ghost of " << std::get<0>(e);
  EXPECT_EQ(found.size(), expected.size()) << "ghosts beyond the cutoff box";
  EXPECT_EQ(globalSum(s.nOwned()), kSide * kSide * kSide);
}

TEST(Comm, UpdateGhostsAndReverseSum) {
  Comm comm = makeComm({true, true, true});
  ParticleStore s;
  fillOwned(s, comm);
  comm.exchangeGhosts(s, 0.2);
  for (int i = 0; i < s.nOwned(); ++i) s.v()[i] = Vec3(s.id()[i], 2.0 * s.id()[i], -1.0);
  comm.updateGhosts(s, {s.fieldV()});
  for (int g = s.nOwned(); g < s.size(); ++g) EXPECT_EQ(s.v()[g], Vec3(s.id()[g], 2.0 * s.id()[g], -1.0));

  // Each ghost contributes 1 to its owner: owners end with the number of their copies.
  const FieldId fForce = s.registry().find("force");
  for (int i = 0; i < s.size(); ++i) s.force()[i] = i < s.nOwned() ? Vec3::Zero() : Vec3(1, 0, 0);
  comm.reverseSum(s, {fForce});
  double localSum = 0;
  for (int i = 0; i < s.nOwned(); ++i) localSum += s.force()[i].x();
  double total = 0;
  MPI_Allreduce(&localSum, &total, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(static_cast<long long>(total), globalSum(s.nGhost()));
  EXPECT_GT(total, 0);
}

TEST(Comm, MigrationAroundThePeriodicBoxLosesNothing) {
  Comm comm = makeComm({true, true, true});
  ParticleStore s;
  fillOwned(s, comm);
  const Vec3 len = kHi - kLo;
  // Each particle travels one box length per axis in 40 steps (0.025 box per step).
  const int steps = 40;
  for (int step = 0; step < steps; ++step) {
    for (int i = 0; i < s.nOwned(); ++i) s.x()[i] += Vec3(len.x(), -len.y(), len.z()) / steps;
    comm.migrate(s, nullptr);
    for (int i = 0; i < s.nOwned(); ++i) EXPECT_EQ(comm.decomposition().ownerOf(s.x()[i]), comm.rank());
  }
  std::set<std::int64_t> ids;
  for (int i = 0; i < s.nOwned(); ++i) {
    ids.insert(s.id()[i]);
    const Vec3 start = latticePoint(static_cast<int>(s.id()[i]));
    // Back at the start after one period, up to the round-off of 40 additions and wraps.
    EXPECT_NEAR((s.x()[i] - start).norm(), 0.0, 1e-12) << "particle " << s.id()[i];
  }
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(s.nOwned())) << "duplicated ids on one rank";
  EXPECT_EQ(globalSum(s.nOwned()), kSide * kSide * kSide);
  long long idSum = 0;
  for (auto id : ids) idSum += id;
  const long long n = kSide * kSide * kSide;
  EXPECT_EQ(globalSum(idSum), n * (n - 1) / 2);
}

TEST(Comm, FixedBoundaryRemovesLeavers) {
  Comm comm = makeComm({false, false, false});
  ParticleStore s;
  fillOwned(s, comm);
  // Push the top layer out through the upper z face.
  for (int i = 0; i < s.nOwned(); ++i)
    if (s.id()[i] >= kSide * kSide * (kSide - 1)) s.x()[i].z() += 0.2;
  const MigrateResult r = comm.migrate(s, nullptr);
  EXPECT_EQ(globalSum(static_cast<long long>(r.lostIds.size())), kSide * kSide);
  EXPECT_EQ(globalSum(s.nOwned()), kSide * kSide * (kSide - 1));
}
