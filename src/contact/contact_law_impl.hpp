#pragma once
// Inline body of the contact laws declared in contact_law.hpp (included at its bottom; do not
// include directly). This is the hot loop: every model choice is an `if constexpr`, so one
// instantiation of evaluateT has no branches on options, only on the Coulomb cap.
//
// Parameters, per contact (d = overlap, a = sqrt(R* d), m* = g.meff, R* = g.Reff):
//   hertz  normal    Sn = 2 E* a,  F_el = 4/3 E* sqrt(R*) d^{3/2} = 2/3 Sn d,
//                    gn = -2 sqrt(5/6) beta sqrt(Sn m*) * dampingScale
//          tangent   kt = 8 G* a,  gt = -2 sqrt(5/6) beta sqrt(kt m*) * dampingScale
//                    (computed as gn sqrt(4 G* / E*), the same value)
//   hooke  normal    kn = 16/15 sqrt(R*) E* (15 m* V^2 / (16 sqrt(R*) E*))^{1/5}, V =
//                    characteristicVelocity (so the maximum overlap at V equals Hertz's),
//                    gn = sqrt(4 m* kn / (1 + (pi/ln e)^2)) = -2 beta sqrt(m* kn)
//          tangent   kt = kn, gt = gn (LIGGGHTS hooke)
// Normal force on a: (F_el - gn vn) n, not clamped when the damping makes it attractive
// (that is what keeps the restitution exact, see contact_law.cpp). Tangential: Mindlin
// spring on the history xi, capped at mu |Fn|; no_history: dashpot only, capped the same.
#include <Eigen/Geometry>  // Vec3::cross
#include <cmath>
#include <type_traits>

namespace meltdem::contact {

namespace detail {

inline constexpr double kTwoSqrtFiveSixths = 1.8257418583505538;  // 2 sqrt(5/6)

// Hooke stiffness; shared by evaluateT and normalElasticForce/Energy so they cannot drift.
inline double hookeStiffness(const PairParams& p, double Reff, double meff) {
  const double sqrtR = std::sqrt(Reff);
  const double V = p.characteristicVelocity;
  return (16.0 / 15.0) * sqrtR * p.Estar *
         std::pow(15.0 * meff * V * V / (16.0 * sqrtR * p.Estar), 0.2);
}

}  // namespace detail

// Tag naming one sub-model combination, handed to the callback of dispatchModel.
template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
struct ModelTag {
  static constexpr cmd::NormalModel normal = N;
  static constexpr cmd::TangentialModel tangential = T;
  static constexpr cmd::RollingModel rolling = R;
};

// Calls f(ModelTag<N,T,R>{}) for the deck's choice, so a whole neighbour loop can be
// instantiated once per combination:
//   dispatchModel(model, [&](auto tag) { using M = decltype(tag);
//     for (...) r = evaluateT<M::normal, M::tangential, M::rolling>(p, g, h, dt); });
template <class F>
decltype(auto) dispatchModel(const cmd::ContactModel& m, F&& f) {
  using NM = cmd::NormalModel;
  using TM = cmd::TangentialModel;
  using RM = cmd::RollingModel;
  auto roll = [&](auto n, auto t) -> decltype(auto) {
    constexpr NM N = decltype(n)::value;
    constexpr TM T = decltype(t)::value;
    if (m.rolling == RM::Cdt) return f(ModelTag<N, T, RM::Cdt>{});
    return f(ModelTag<N, T, RM::Off>{});
  };
  auto tang = [&](auto n) -> decltype(auto) {
    if (m.tangential == TM::History)
      return roll(n, std::integral_constant<TM, TM::History>{});
    return roll(n, std::integral_constant<TM, TM::NoHistory>{});
  };
  if (m.normal == NM::Hertz) return tang(std::integral_constant<NM, NM::Hertz>{});
  return tang(std::integral_constant<NM, NM::Hooke>{});
}

template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
[[gnu::always_inline]] inline ContactResult evaluateT(const PairParams& p, const ContactGeom& g, Vec3& history, double dt) {
  const Vec3& n = g.n;
  const double d = g.overlap;
  const double m = g.meff;

  // Velocity of a's contact point relative to b's; vn < 0 while the overlap grows.
  const Vec3 vc = (g.va + g.wa.cross(-g.armA * n)) - (g.vb + g.wb.cross(g.armB * n));
  const double vn = vc.dot(n);
  const Vec3 vt = vc - vn * n;

  ContactResult r;
  r.contactRadius = std::sqrt(g.Reff * d);

  double fel, gn, kt, gt, energy;
  if constexpr (N == cmd::NormalModel::Hertz) {
    const double a = r.contactRadius;
    const double Sn = 2.0 * p.Estar * a;
    const double damp = -detail::kTwoSqrtFiveSixths * p.beta * p.dampingScale;
    fel = (2.0 / 3.0) * Sn * d;
    energy = 0.4 * fel * d;  // 8/15 E* sqrt(R*) d^{5/2}
    gn = damp * std::sqrt(Sn * m);
    kt = 8.0 * p.Gstar * a;
    gt = gn * p.tangentialDampingRatio;  // = damp sqrt(kt m*), one square root fewer
  } else {
    const double kn = detail::hookeStiffness(p, g.Reff, m);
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
  if constexpr (T == cmd::TangentialModel::History) {
    Vec3 xi = history;
    // The tangent plane turns with the pair; carry the spring along at its old length so
    // rotation neither creates nor destroys stored elastic energy.
    const double xiN = xi.dot(n);
    const double old2 = xi.squaredNorm();
    xi -= xiN * n;
    const double new2 = xi.squaredNorm();
    // A spring left (almost) along n has no meaningful tangential direction: drop it.
    xi *= new2 > 1e-24 * old2 ? std::sqrt(old2 / new2) : 0.0;
    xi += vt * dt;
    ft = -kt * xi - gt * vt;
    const double ft2 = ft.squaredNorm();
    if (ft2 > fnCap * fnCap) {
      ft *= fnCap / std::sqrt(ft2);
      // Sliding: the spring keeps exactly the elastic share of the capped force, so it
      // does not wind up beyond the Coulomb limit (LIGGGHTS).
      xi = kt > 0 ? Vec3(-(ft + gt * vt) * (1.0 / kt)) : Vec3::Zero();
    }
    history = xi;
    energy += 0.5 * kt * xi.squaredNorm();
  } else {
    (void)history;
    (void)dt;
    (void)kt;
    ft = -gt * vt;
    const double ft2 = ft.squaredNorm();
    if (ft2 > fnCap * fnCap) ft *= fnCap / std::sqrt(ft2);
  }

  r.force = fn * n + ft;
  const Vec3 nxft = n.cross(ft);
  r.torqueA = -g.armA * nxft;  // (-armA n) x ft
  r.torqueB = -g.armB * nxft;  // (armB n) x (-ft)

  if constexpr (R == cmd::RollingModel::Cdt) {
    const Vec3 wr = g.wa - g.wb;
    const double wr2 = wr.squaredNorm();
    // Below 1e-12 rad/s the direction of wr is round-off; a constant torque there would
    // only make the pair jitter.
    if (wr2 > 1e-24) {
      const Vec3 tr = (-p.rollingFriction * g.Reff * std::abs(fn) / std::sqrt(wr2)) * wr;
      r.torqueA += tr;
      r.torqueB -= tr;
    }
  }

  r.elasticEnergy = energy;
  return r;
}

}  // namespace meltdem::contact
