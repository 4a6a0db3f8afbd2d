#pragma once
// The radiation network of one step: grey diffuse spheres exchanging heat with each other
// (the near field), and with walls held at a temperature and the surroundings (at T_env)
// through what each particle sees beyond its neighbours (the far field).
//
//   pair  (a, b):  Q_a += G_ab (T_b^4 - T_a^4), Q_b -= the same,  G_ab = sigma g_ab AF_ab
//   wall  (i, w):  Q_i += sigma eps_i A_i f_i B_iw (T_w^4 - T_i^4)
//   env   i:       Q_i += sigma eps_i A_i f_i B_ie (T_env^4 - T_i^4)
//
// AF_ab = A_s F_s->l (ViewFactorTable) x min(s_a, s_b) for the pairs within the cutoff. The
// unblocked view factors of a dense packing sum to more than 1, so each particle's are
// scaled by s_i = 1 / max(1, sum_j F_ij); the pair uses the smaller scale of its two ends,
// so it stays antisymmetric. What the scaled pairs leave, f_i = 1 - sum_j s F_ij >= 0, is the
// far field: rays (radiation_far_field.hpp) give the exchange factors B_iw of every wall
// (primitive or mesh) and B_ie of the surroundings, with the walls' diffuse reflections,
// so a closed isothermal enclosure is a black cavity, and the particles beyond the
// neighbours stop them inside a packing (radiation_medium.hpp). g_ab = pairGreyFactor(eps_a,
// eps_b, u_a, u_b) (view_factor.hpp) counts the reflections between neighbours, u_i = min(1,
// sum_j F_ij) the share of i's view they fill; the unscaled sums travel to the ghosts in
// the view-sum field, so both ends of a pair compute the same g.
//
// Sums run link by link in list order into both ends (canonical partner order), then walls
// in deck order, then the surroundings: the same bits on any rank count.
//
// Caching: the pair geometry (which pairs radiate, AF_ab, each particle's area) is a
// function of reference positions and radii that each particle refreshes to its current
// ones when it has moved, or its radius changed, by more than kRefresh of its radius (a
// per-particle rule on its own trajectory, carried through migration and restart in a
// particle field). The pairs' view factors are recomputed only when a reference changed
// or the list was rebuilt, and then only those of the particles that changed, the
// coefficients of the pairs whose ends changed scale; each particle's sums are redone over
// its pairs in the list's order, so they have the same bits as a full pass. A particle's far
// field is traced again when its fractions changed, or at every evaluation while a wall it
// may see moves; it is a function of the references alone (and the walls' pose), so when it
// is traced changes no bit. A step of a settled bed is a loop over the cached links. The
// frozen distance is within 2 kRefresh r of the true one (x = (ra + rb) / d off by at most
// 1 %), and the exchange stays antisymmetric, so energy is conserved exactly whatever the lag.
#include <utility>
#include <vector>

#include "contact/contact_forces.hpp"
#include "neighbor/neighbor_list.hpp"
#include "parallel/comm.hpp"
#include "particles/particle_store.hpp"
#include "thermal/heat_coupling.hpp"
#include "thermal/radiation_far_field.hpp"
#include "thermal/view_factor.hpp"

namespace meltdem::thermal {

inline constexpr double kStefanBoltzmann = 5.670374419e-8;  // W/(m^2 K^4), CODATA 2018 (exact in SI)

struct RadiationSettings {
  std::vector<double> emissivity;  // per material (walls use their material's)
  double maxRelativeRadius = 4;    // pairs: centre distance <= this x (ra + rb) / 2
  double surroundings = 0;         // T_env, K
  int rays = 64;                   // far-field directions per particle (0: the far field is the surroundings)
  double farTolerance = 0.02;      // a far field is traced again past this relative change
  bool refractoryWalls = false;    // walls without a temperature reflect everything (else transparent)
};

// Shares of a particle's view: its near neighbours, walls (absorbed there), the
// surroundings; the rest returns to it (reflections).
struct ViewShares {
  double particles = 0, walls = 0, surroundings = 0;
};

class RadiationNetwork {
 public:
  // Refresh distance of the reference positions and radii, relative to the radius.
  static constexpr double kRefresh = 0.01;
  // scaleField: 1 double, the unscaled view sum (sent to ghosts here); refField: 4 doubles, x_ref and r_ref, with
  // kBorder | kMigrate | kCheckpoint (their zero start forces a refresh).
  // farField: kFarSlots doubles, each particle's shares from its last trace (surfaces, then
  // the surroundings); farRefField: kFarRefSlots doubles, what it was traced with (x, r, the
  // far fraction f, 0 under the liquid; the surface count + 1, the bath's level, the nearest
  // surface or boundary it saw); both kMigrate | kCheckpoint (their zero start forces a trace).
  static constexpr std::size_t kFarSlots = 16, kFarRefSlots = 8;
  // A particle's far field is traced again when, by more than the settings' farTolerance T,
  // it moved relative to D (the distance from its centre to the nearest surface or boundary
  // its rays met, at least its radius: a share changes by about 2 T of itself), its radius
  // changed relative to itself, or its far fraction changed.
  RadiationNetwork(RadiationSettings settings, FieldId scaleField, FieldId refField, FieldId farField,
                   FieldId farRefField);
  const RadiationSettings& settings() const { return set_; }
  // Whether rays end on wall w (a far-field surface): held at a temperature (a grey sink),
  // or without one when the settings make such walls refractory.
  bool seesWall(const Wall& w) const { return w.temperature().has_value() || set_.refractoryWalls; }
  // How far beyond contact the list must reach for the pairs (m), rmax the largest radius.
  double listReach(double rmax) const;
  // The largest max_relative_radius whose listReach(rmax) is at most `reach`.
  static double relativeRadiusWithin(double reach, double rmax);

  // The neighbour list was rebuilt: its pair indices changed.
  void listChanged() { pairsStale_ = true; }
  // This step's references, pairs within the cutoff (the list must reach listReach), walls
  // and coefficients, from the wall contacts and what changed (collective).
  void build(ParticleStore& s, Comm& comm, const NeighborList& list, const ContactForces& contacts, double time);
  // q[i] += radiative heat rate into particle i (W) for every local i (ghost entries
  // written, not read); lost[i] = W owned i sends to walls and the surroundings. With g,
  // also g[i] = the linearised conductance of every local i, the sum of 4 G max(T_i,
  // T_other)^3 (W/K; owned entries complete; g sized by the caller): for the explicit
  // stability limit of the heat update.
  // With lostEnv, also lostEnv[i] = the part of lost[i] that goes to the surroundings.
  void heatRates(const ParticleStore& s, const double* T, double* q, double* lost, double* g = nullptr,
                 double* lostEnv = nullptr) const;
  // dry[i], when set, is local particle i's share of surface above a liquid (the rest is
  // immersed in an opaque liquid and does not radiate): heatRates scales a pair's coefficient
  // by the smaller share of its two ends (so it stays antisymmetric), a particle's walls and
  // surroundings by its own. The array must stay valid until the next call.
  void setDryShares(const double* dry) { dry_ = dry; }
  // A liquid's free surface that radiates (a sink like a wall held at a temperature), or
  // none. Its level is taken to kLevelQuantum of the domain's diagonal: every particle is
  // traced again when that changes, so the far field stays a function of the state alone.
  static constexpr double kLevelQuantum = 1e-3;
  void setFreeSurface(std::optional<FreeSurface> f) { free_ = f; }
  // The fraction of owned i's view that goes to the surroundings, and all its shares.
  double surroundingsFraction(int i) const { return fEnv_[static_cast<std::size_t>(i)]; }
  ViewShares viewShares(int i) const;

 private:
  const double* dry_ = nullptr;
  struct Link {
    int a, b;
    double G;  // W/K^4
  };
  void rebuildPairs(const ParticleStore& s, const NeighborList& list);
  void setScene(const Comm& comm, const ContactForces& contacts, double time);
  void traceFarField(ParticleStore& s, int i);
  // The far particles as a medium (radiation_medium.hpp), rebuilt from the references when a
  // trace needs it and any reference changed since (collective): the grid a trace sees is a
  // function of the references alone, as on any rank count and after a restart.
  void refreshMedium(const ParticleStore& s, Comm& comm, bool anyStale, bool changed);
  std::size_t refreshReferences(ParticleStore& s, Comm& comm);
  double pairArea(const ParticleStore& s, std::size_t k) const;
  double sumPairFractions(int i, const double* perPair) const;
  // The far fraction f a trace sees: 0 for a particle wholly under the liquid.
  double farFraction(int i, double f) const { return dry_ && dry_[i] == 0 ? 0.0 : f; }
  template <bool kWithConductance, bool kDry>
  void linkRates(const double* T, double* q, double* g) const;

  RadiationSettings set_;
  FieldId fScale_, fRef_, fFar_, fFarRef_;
  ViewFactorTable table_;
  bool pairsStale_ = true;
  // The list's contact and far pairs merged in canonical order, each particle's pairs in
  // that order (CSR), and per pair its unscaled AF (0: beyond the cutoff) and scaled AF.
  std::vector<std::pair<int, int>> pairs_;
  std::vector<int> adjStart_, adj_;
  std::vector<double> af_, afScaled_;
  std::vector<double> refSeen_, scaleSeen_;  // what the cached values were built from
  std::vector<char> dirty_;                  // per local: what this build redoes for it
  std::vector<int> dirtyList_;               // the local particles whose references changed
  std::vector<double> pairF_, used_;         // per local: unscaled pair fractions, scaled fractions
  std::vector<double> viewSum_;              // per owned: unscaled fractions with the walls'
  std::vector<Link> links_;                  // per pair
  std::optional<FreeSurface> free_;          // this build's bath surface, if any
  FarScene scene_;                           // the surfaces rays meet, the domain
  std::vector<double> sinkT_, sinkT4_;       // per surface (0: refractory)
  std::size_t farStride_ = 0;                // surfaces + 1
  std::vector<double> farBase_;              // per owned: sigma eps A f (W/K^4); times a share, a G
  std::vector<double> farWalls_;             // per owned: f sum_w B_iw (the walls' share)
  std::vector<NearSphere> nearBuf_;
  std::vector<MediumHole> holesBuf_;
  std::vector<double> sharesBuf_;
  FarWork farWork_;
  MediumGrid medium_;
  bool mediumStale_ = true;
  Vec3 mediumLo_{0, 0, 0}, mediumHi_{0, 0, 0};
  std::vector<std::int64_t> mediumSums_;
  std::vector<Vec3> binX_;
  std::vector<double> binR_;
  std::vector<char> stale_;
  std::vector<double> fEnv_, area_;
  mutable std::vector<double> t4_, t3_;      // per local, once per evaluation
  double env4_ = 0;
};

}  // namespace meltdem::thermal
