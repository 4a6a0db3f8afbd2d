#include "fluid/fluid_forces.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "fluid/fluid_module.hpp"
#include "fluid/fluid_reduce.hpp"

namespace meltdem::fluid {

double wetDepth(double radius, double heightOfCentre, double level) {
  return std::clamp(level - heightOfCentre + radius, 0.0, 2.0 * radius);
}

double wettedFraction(double radius, double heightOfCentre, double level) {
  return wetDepth(radius, heightOfCentre, level) / (2.0 * radius);
}

double submergedFraction(double radius, double heightOfCentre, double level) {
  const double h = wetDepth(radius, heightOfCentre, level);
  // V_cap / V = (pi h^2 (3r - h)/3) / (4/3 pi r^3)
  return h * h * (3.0 * radius - h) / (4.0 * radius * radius * radius);
}

double schillerNaumannFactor(double reynolds) {
  return reynolds < 1000 ? 1.0 + 0.15 * std::pow(reynolds, 0.687) : 0.44 * reynolds / 24.0;
}

double diFeliceExponent(double reynolds) {
  if (!(reynolds > 0)) return 3.7;  // the limit: exp(-(1.5 - log10 Re)^2 / 2) -> 0
  const double a = 1.5 - std::log10(reynolds);
  return 3.7 - 0.65 * std::exp(-0.5 * a * a);
}

double diFeliceBeta(double mu, double rho, double d, double slip, double eps) {
  const double re = rho * eps * slip * d / mu;
  const double c = 0.63 * std::sqrt(re) + 4.8;  // sqrt(C_D Re)
  return M_PI / 8.0 * mu * d * c * c * std::pow(eps, 1.0 - diFeliceExponent(re));
}

FluidForces::FluidForces(const cmd::EnableCfdCoupling& cfg, ParticleStore& store, const Vec3& gravity,
                         const FluidModule& liquid)
    : cfg_(cfg), gravity_(gravity), liquid_(liquid) {
  constexpr std::uint32_t kState = kMigrate | kCheckpoint;
  fBeta_ = store.addField({"drag_coefficient", FieldType::Double, 1, kState});
  fGamma_ = store.addField({"spin_drag_coefficient", FieldType::Double, 1, kState});
}

void FluidForces::prepareRun(StepContext&) {
  if (cfg_.liquidLevel && !(gravity_.squaredNorm() > 0))
    throw InputError(cfg_.loc, "enable_cfd_coupling liquid_level needs gravity: the level is a height along -g",
                     "add 'enable_gravity direction (0,0,-1) magnitude 9.81', or drop liquid_level");
}

void FluidForces::particleAdded(ParticleStore& s, int i) {
  s.col<double>(fBeta_)[i] = 0;
  s.col<double>(fGamma_)[i] = 0;
}

void FluidForces::fluidFractions(const ParticleStore& s, Comm& comm) {
  const FluidCells* cells = liquid_.cells();
  if (!cells) throw RuntimeFailure("drag_model di_felice: the liquid cells are not built before the forces");
  const FluidGrid& g = cells->grid;
  const int n = s.nOwned();
  cellOf_.resize(static_cast<std::size_t>(n));
  std::vector<Fixed> solid(static_cast<std::size_t>(g.count()), 0);
  for (int i = 0; i < n; ++i) {
    const int c = g.cellOf(s.x()[i]);
    cellOf_[static_cast<std::size_t>(i)] = c;
    const double r = s.radius()[i];
    solid[static_cast<std::size_t>(c)] += toFixed(4.0 / 3.0 * M_PI * r * r * r, kVolumeExponent);
  }
  allSum(comm.mpi(), solid);
  // The cell's volume inside the domain (the last cell on an axis may stick out past hi).
  const Vec3 hi = comm.decomposition().hi();
  eps_.resize(solid.size());
  for (int k = 0; k < g.count(); ++k) {
    const int ix = k % g.n[0], iy = (k / g.n[0]) % g.n[1], iz = k / (g.n[0] * g.n[1]);
    const int idx[3] = {ix, iy, iz};
    double vol = 1;
    for (int a = 0; a < 3; ++a) {
      const double lo = g.lo[a] + idx[a] * g.dx;
      vol *= std::max(0.0, std::min(lo + g.dx, hi[a]) - lo);
    }
    const double phiS = vol > 0 ? toDouble(solid[static_cast<std::size_t>(k)], kVolumeExponent) / vol : 0.0;
    eps_[static_cast<std::size_t>(k)] = std::clamp(1.0 - phiS, 0.2, 1.0);
  }
}

void FluidForces::bodyForces(StepContext& ctx) {
  ParticleStore& s = ctx.store;
  const int n = s.nOwned();
  const bool bed = cfg_.dragModel == cmd::DragModel::DiFelice && cfg_.fluidViscosity > 0;
  if (bed) fluidFractions(s, ctx.comm);
  const std::optional<double> level = liquid_.level();
  // A level over an empty pool: no liquid below it to push or drag (the gas exerts no force).
  const bool dry = level && !liquid_.pooled();
  const Vec3* x = s.x();
  const Vec3* v = s.v();
  const double* r = s.radius();
  Vec3* f = s.force();
  double* beta = s.col<double>(fBeta_);
  double* gamma = s.col<double>(fGamma_);
  const double rho = cfg_.fluidDensity, mu = cfg_.fluidViscosity;
  const Vec3 u = cfg_.fluidVelocity;
  const double gNorm = gravity_.norm();
  const Vec3 up = gNorm > 0 ? Vec3(-gravity_ / gNorm) : Vec3(0, 0, 0);
  for (int i = 0; i < n; ++i) {
    const double phi = dry ? 0.0 : level ? submergedFraction(r[i], x[i].dot(up), *level) : 1.0;
    beta[i] = 0;
    gamma[i] = 0;
    if (!(phi > 0)) continue;
    const double volume = 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
    f[i] -= (rho * phi * volume) * gravity_;
    if (!(mu > 0)) continue;
    const double d = 2 * r[i];
    const double slip = (u - v[i]).norm();
    if (bed) {
      beta[i] = phi * diFeliceBeta(mu, rho, d, slip, eps_[static_cast<std::size_t>(cellOf_[static_cast<std::size_t>(i)])]);
    } else {
      const double re = rho * slip * d / mu;
      beta[i] = phi * 3 * M_PI * mu * d * schillerNaumannFactor(re);
    }
    gamma[i] = phi * 8 * M_PI * mu * r[i] * r[i] * r[i];
    f[i] += beta[i] * u;
  }
}

}  // namespace meltdem::fluid
