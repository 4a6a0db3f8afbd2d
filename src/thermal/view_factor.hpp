#pragma once
// Diffuse view factors of spheres, for thermal radiation (radiation_network.hpp).
//
// pointToSphere: a planar surface element to a sphere of radius R whose centre is at
// distance L (H = L / R >= 1) and at angle phi from the element's normal. Fully above the
// element's horizon (cos phi >= 1/H) it is cos phi / H^2; fully below (cos phi <= -1/H) 0;
// in between the exact partial-visibility closed form of the radiation catalogues.
//
// sphereToSphere: the fraction of the radiation leaving sphere 1 (radius r1) that reaches
// sphere 2 (radius r2, centre distance d >= r1 + r2), nothing else in the way: the mean of
// pointToSphere over sphere 1's surface, a one-dimensional integral by symmetry (composite
// midpoint rule; the integrand has kinks where sphere 2 crosses the element's horizon, so
// the error falls as 1/n^2: about 1e-6 relative at n = 1000).
//
// ViewFactorTable: sphereToSphere tabulated once, deterministically, from the smaller
// sphere to the larger one over x = (r_s + r_l) / d in [0, 1] (0: infinitely far, 1:
// touching) and log10(r_l / r_s) in [0, 1] (radius ratios above 10 use 10), bilinear in
// between. exchangeArea(ra, rb, d) = A_s F_s->l, which reciprocity makes the same seen from
// either sphere, so a pair's exchange is antisymmetric to the bit.
//
// pairGreyFactor: the share of sphere a's emission towards sphere b that b finally absorbs
// (the eps_a eps_b of black-body exchange, with the reflections), when a share u_a (u_b)
// of what a (b) reflects goes on to spheres like its partner, at nearly its partner's
// temperature: eps_a eps_b / (1 - (1 - eps_a)(1 - eps_b) u_a u_b). Alone in open space (u
// = 0) it is eps_a eps_b; inside a packing that fills the view (u = 1) it is the grey
// factor of two facing walls, 1 / (1/eps_a + 1/eps_b - 1), which is what the
// Breitbach-Barthels correlation has. Symmetric in (a, b).
#include <vector>

namespace meltdem::thermal {

double pointToSphere(double H, double cosPhi);
inline double pairGreyFactor(double epsA, double epsB, double uA, double uB) {
  return epsA * epsB / (1 - (1 - epsA) * (1 - epsB) * uA * uB);
}
double sphereToSphere(double r1, double r2, double d, int n = 1000);

class ViewFactorTable {
 public:
  static constexpr double kMaxRatio = 10;
  explicit ViewFactorTable(int nx = 129, int nRatio = 33, int quadrature = 1000);
  // F from the smaller to the larger sphere (either order of the arguments).
  double smallToLarge(double ra, double rb, double d) const;
  // A_s F_s->l (m^2), symmetric in (ra, rb).
  double exchangeArea(double ra, double rb, double d) const;

 private:
  int nx_, nr_;
  std::vector<double> f_;  // [ratio][x]
};

}  // namespace meltdem::thermal
