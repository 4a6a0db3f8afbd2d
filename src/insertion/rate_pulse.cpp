#include "insertion/rate_pulse.hpp"

#include <algorithm>
#include <cmath>

#include "insertion/overlap_grid.hpp"

namespace meltdem {

double templateMass(const InsertTemplate& t) { return t.density * 4.0 / 3.0 * M_PI * t.radius * t.radius * t.radius; }

bool placesPiece(double amount, double remaining, bool final) {
  return final ? amount <= 2 * remaining + 1e-9 * amount : amount <= remaining + 1e-9 * amount;
}

void pulseBounds(const PulseRequest& req, const Vec3& domainLo, const Vec3& domainHi, Vec3& lo, Vec3& hi) {
  req.region.bounds(domainLo, domainHi, lo, hi);
  if (req.slab) {
    lo[req.slab->axis] = std::max(lo[req.slab->axis], req.slab->lo);
    hi[req.slab->axis] = std::min(hi[req.slab->axis], req.slab->hi);
  }
}

namespace {
// Box-Muller: no std:: distribution, whose output differs between standard libraries.
double standardNormal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform();  // (0, 1]
  const double u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
}  // namespace

PulseOutcome placePulse(const PulseRequest& req, Rng& rng, const std::vector<Sphere>& existing, const WallList& walls,
                        double time, const Vec3& domainLo, const Vec3& domainHi, const std::array<bool, 3>& periodic) {
  PulseOutcome out;
  out.pendingTemplate = req.pendingTemplate;
  double rmax = 0;
  for (const auto& t : req.templates) rmax = std::max(rmax, t.radius);
  for (const auto& s : existing) rmax = std::max(rmax, s.r);

  // Number weights: a mass-based distribution draws template i with weight f_i / m_i.
  std::vector<double> cumulative;
  double total = 0;
  for (std::size_t i = 0; i < req.templates.size(); ++i) {
    total += req.massBased ? req.fractions[i] / templateMass(req.templates[i]) : req.fractions[i];
    cumulative.push_back(total);
  }
  auto draw = [&] {
    const double u = rng.uniform() * total;
    int ti = 0;
    while (ti + 1 < static_cast<int>(cumulative.size()) && u >= cumulative[static_cast<std::size_t>(ti)]) ++ti;
    return ti;
  };

  OverlapGrid grid(domainLo, domainHi, 2 * rmax, periodic);
  if (req.checkOverlap)
    for (const auto& s : existing) grid.add(s);
  Vec3 blo, bhi;
  pulseBounds(req, domainLo, domainHi, blo, bhi);

  while (true) {
    if (out.pendingTemplate < 0) out.pendingTemplate = draw();
    const InsertTemplate& t = req.templates[static_cast<std::size_t>(out.pendingTemplate)];
    const double amount = req.massRate ? templateMass(t) : 1.0;
    if (!placesPiece(amount, req.owed - out.placed, req.final)) break;
    const double r = t.radius;
    const double inset = req.allIn ? r : 0.0;
    bool placed = false;
    for (std::int64_t attempt = 0; attempt < req.attempts && !placed; ++attempt) {
      Vec3 x;
      for (int a = 0; a < 3; ++a) x[a] = rng.uniform(blo[a] + inset, bhi[a] - inset);
      if (req.allIn ? !req.region.containsSphere(x, r) : !req.region.contains(x)) continue;
      bool inside = true;
      for (int a = 0; a < 3; ++a)
        if (!periodic[a] && (x[a] - r < domainLo[a] || x[a] + r > domainHi[a])) inside = false;
      if (!inside) continue;
      if (req.checkOverlap) {
        bool hitsWall = false;
        for (const auto& w : walls) hitsWall = hitsWall || w->overlap(x, r, time) > 0;
        if (hitsWall || grid.overlaps(x, r, rmax)) continue;
      }
      InsertedParticle p;
      p.x = x;
      p.templ = out.pendingTemplate;
      p.v = req.velocity;
      if (req.velocityMode == cmd::VelocityMode::Uniform)
        for (int a = 0; a < 3; ++a) p.v[a] += req.velocitySpread[a] * (2 * rng.uniform() - 1);
      else if (req.velocityMode == cmd::VelocityMode::Gaussian)
        for (int a = 0; a < 3; ++a) p.v[a] += req.velocitySpread[a] * standardNormal(rng);
      grid.add({x, r});
      out.particles.push_back(p);
      out.placed += amount;
      out.pendingTemplate = -1;
      placed = true;
    }
    if (!placed) {
      out.full = true;
      break;
    }
  }
  return out;
}

}  // namespace meltdem
