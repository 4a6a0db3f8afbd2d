// Scene set-up: the handlers of the deck's commands. Settings go into the scene; commands
// that enable a capability create its module (and only then does the scene have it).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/content_hash.hpp"
#include "core/errors.hpp"
#include "core/features.hpp"
#include "core/format.hpp"
#include "deck/deck_diagnostics.hpp"
#include "deck/deck_files.hpp"
#include "deck/particle_csv.hpp"
#if MELTDEM_THERMAL
#include "fluid/fluid_forces.hpp"
#include "thermal/radiation_module.hpp"
#endif
#include "insertion/insertion.hpp"
#include "insertion/rate_pulse.hpp"
#include "walls/mesh_wall.hpp"
#include "walls/primitive_wall.hpp"
#include "walls/stl_file.hpp"
#include "sim/add_particle.hpp"
#include "sim/mesh_file.hpp"
#include "sim/simulation.hpp"

namespace meltdem {

namespace {
// An error from the STL reader or the bins, re-raised at the deck line of the mesh: each
// diagnostic keeps its own message, its place in the STL file (when it has one) and its
// hint, once, instead of a whole formatted error nested inside another.
InputError meshError(const cmd::MeshWall& c, const InputError& e) {
  std::vector<Diagnostic> out;
  for (const Diagnostic& d : e.diagnostics()) {
    const bool inFile = d.loc.valid() || !d.loc.file.empty();
    out.push_back({c.loc, "mesh " + c.name + ": " + (inFile ? d.loc.str() + ": " : std::string()) + d.message,
                   d.hint.empty() ? "check the STL file" : d.hint});
  }
  return InputError(std::move(out));
}

// The bins store each triangle in every cell it crosses: a plane crosses at most sqrt(3)
// cells per cell area of its own, its edges about one per cell length. Sized before they
// are built, so a triangle far larger than the particles (a mesh in mm read as m) is an
// error at the mesh line, in `check` too, instead of gigabytes and a bad_alloc.
constexpr double kMaxMeshBinCells = 5e7;
constexpr double kBytesPerBinCell = 32;

void checkBinCells(const cmd::MeshWall& c, const TriangleMesh& mesh, double cell) {
  double cells = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[static_cast<std::size_t>(t[0])], &b = mesh.vertices[static_cast<std::size_t>(t[1])],
               &d = mesh.vertices[static_cast<std::size_t>(t[2])];
    const double area = 0.5 * (b - a).cross(d - a).norm();
    const double perimeter = (b - a).norm() + (d - b).norm() + (a - d).norm();
    cells += std::sqrt(3.0) * area / (cell * cell) + 3 * perimeter / cell + 1;
  }
  if (cells <= kMaxMeshBinCells) return;
  std::ostringstream s;
  s << "mesh " << c.name << ": its contact bins of cell size " << cell << " m (about a particle diameter) would need about "
    << std::setprecision(3) << cells << " cells, " << cells * kBytesPerBinCell / 1e9 << " GB, more than the " << kMaxMeshBinCells
    << " allowed";
  throw InputError(c.loc, s.str(),
                   "the mesh is far larger than the particles: check the STL's units and 'scale' (a mesh drawn in mm needs "
                   "scale 0.001), or cut the mesh to the part the particles can reach");
}

// Every rank parses the whole file (the mesh is small beside the particles); the reader's
// warnings are printed once, by the log's rank. Errors point at the deck line.
std::shared_ptr<const Wall> buildMeshWall(const cmd::MeshWall& c, const std::vector<cmd::ParticleTemplate>& templates,
                                          const Log& log, std::vector<io::SourceFile>& filesRead) {
  StlTransform tf;
  tf.scale = c.scale;
  tf.rotationAxis = c.rotationAxis;
  tf.rotationDegrees = c.rotationDegrees;
  tf.translate = c.translate;
  StlReadResult r;
  try {
    r = readMeshFile(c.file, tf);
  } catch (const InputError& e) {
    throw meshError(c, e);
  }
  io::noteSourceFile(filesRead, c.file, r.contentHash);
  for (const StlWarning& w : r.warnings) log.warn(w.message);
  if (r.mesh.triangles.empty()) throw InputError(c.loc, "mesh " + c.name + ": " + c.file + " holds no triangles");
  const TriangleSizes sz = summarizeTriangleSizes(r.mesh);
  double rmax = 0;
  for (const auto& t : templates) rmax = std::max(rmax, t.radius);
  if (rmax > 0 && (sz.medianEdge > 50 * 2 * rmax || sz.medianEdge < 0.05 * 2 * rmax)) {
    std::ostringstream s;
    s << "mesh " << c.name << ": median triangle edge " << sz.medianEdge << " m is far from the largest particle diameter "
      << 2 * rmax << " m (fine meshes make contact search slow; coarse ones are fine for flat walls)";
    log.warn(s.str());
  }
  // Cells of about a particle diameter, but never finer than the mesh needs.
  Vec3 lo = r.mesh.vertices[0], hi = lo;
  for (const Vec3& v : r.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double cell = std::max(rmax > 0 ? 2 * rmax : sz.medianEdge, 1e-5 * (hi - lo).norm());
  checkBinCells(c, r.mesh, cell);
  try {
    return std::make_shared<MeshWall>(c.name, c.materialIndex, c.temperature, std::move(r.mesh), cell);
  } catch (const InputError& e) {
    throw meshError(c, e);
  }
}

// mesh_module motion: the named mesh, rebuilt with its motion (walls are immutable once
// the contact loops hold them).
void setMeshMotion(WallList& walls, const cmd::MeshMotion& c) {
  for (auto& w : walls) {
    if (w->name() != c.mesh) continue;
    const auto* mesh = dynamic_cast<const MeshWall*>(w.get());
    if (!mesh)
      throw InputError(c.loc, "mesh_module motion: " + c.mesh + " is a primitive_wall, not a mesh",
                       "motion applies to walls defined with 'mesh id NAME file F.stl ...'");
    if (mesh->motion().moves())
      throw InputError(c.loc, "mesh_module motion: mesh " + c.mesh + " already has a motion",
                       "give one mesh_module motion per mesh (velocity and angular_velocity may be combined)");
    MeshMotion m;
    m.velocity = c.velocity;
    m.axis = c.axis;
    m.point = c.point;
    m.omega = c.angularVelocity;
    m.startTime = c.startTime;
    w = std::make_shared<MeshWall>(mesh->name(), mesh->material(), mesh->temperature(), mesh->mesh(),
                                   mesh->cellSize(), m);
    return;
  }
  throw InputError(c.loc, "mesh_module motion: no mesh " + c.mesh, "define it first with 'mesh id NAME file F.stl ...'");
}
}  // namespace


namespace {
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

std::string vecStr(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << "," << v.y() << "," << v.z() << ")";
  return s.str();
}
}  // namespace

bool Simulation::isSetupCommand(const cmd::Command& c) {
  return !(std::holds_alternative<cmd::Insertion>(c) || std::holds_alternative<cmd::CreateParticle>(c) ||
           std::holds_alternative<cmd::ReadParticles>(c) || std::holds_alternative<cmd::SetParticleProperty>(c) ||
           std::holds_alternative<cmd::Simulate>(c) || std::holds_alternative<cmd::WriteRestart>(c) ||
           std::holds_alternative<cmd::ReadRestart>(c));
}

void Simulation::apply(const cmd::Command& command) {
  SceneSettings& S = sc_.settings;
  std::visit(
      Overloaded{
          [&](const cmd::SimulationDomain& c) { S.domain = c; },
          [&](const cmd::BoundaryConditions& c) { S.periodic = c.periodic; },
          [&](const cmd::Materials& c) {
            S.materialNames = c.names;
            S.materialProps.assign(c.names.size(), cmd::MaterialProperties{});
          },
          [&](const cmd::MaterialProperties& c) {
            S.materialProps.at(static_cast<std::size_t>(c.index)) = c;
          },
          [&](const cmd::MaterialInteractionProperties& c) { S.interactions.push_back(c); },
          [&](const cmd::ContactModel& c) { (c.wall ? S.wallModel : S.particleModel) = c; },
          [&](const cmd::SimulationTimestep& c) { S.timestep = c; },
          [&](const cmd::CheckTimestep& c) { S.checkTs = c; },
          [&](const cmd::NeighborSkin& c) {
            S.skin = c.skin;
            S.skinLoc = c.loc;
          },
          [&](const cmd::Region& c) { S.regions.push_back(Region{c}); },
          [&](const cmd::PrimitiveWall& c) {
            S.walls.push_back(makePrimitiveWall(c));
            sc_.wallsChanged = true;  // contact forces are rebuilt at the next simulate
            sc_.forcesValid = false;
          },
          [&](const cmd::MeshWall& c) {
            S.walls.push_back(buildMeshWall(c, S.templates, sc_.log, deck_.files));
            sc_.wallsChanged = true;
            sc_.forcesValid = false;
          },
          [&](const cmd::MeshMotion& c) {
            setMeshMotion(S.walls, c);
            sc_.wallsChanged = true;
            sc_.forcesValid = false;
          },
          [&](const cmd::ParticleTemplate& c) { S.templates.push_back(c); },
          [&](const cmd::ParticleDistribution& c) { S.distributions.push_back(c); },
          [&](const cmd::Insertion& c) { insert(c); },
          [&](const cmd::RateInsertion& c) { insertByRate(c); },
          [&](const cmd::DisableCommand& c) { disableCommand(c); },
          [&](const cmd::CreateParticle& c) { createParticle(c); },
          [&](const cmd::ReadParticles& c) { readParticles(c); },
          [&](const cmd::EnableGravity& c) { setGravity(c.direction.normalized() * c.magnitude); },
          [&](const cmd::WriteToTerminalTimestep& c) { S.logInterval = c.interval; },
          [&](const cmd::StatusStyle& c) {
            S.statusColumns = c.columns;
            S.statusLoc = c.loc;
          },
          [&](const cmd::Simulate& c) { simulate(c); },
          [&](const cmd::EnableHeatTransfer& c) { enableHeat(c); },
          [&](const cmd::EnableParticleMelting& c) { enableMelting(c); },
          [&](const cmd::Processors& c) { S.processors = c; },
          [&](const cmd::Balance& c) { S.balance = c; },
          [&](const cmd::SetParticleProperty& c) { setProperty(c); },
          [&](const cmd::EnableCfdCoupling& c) { enableFluid(c); },
          [&](const cmd::WriteRestart& c) {
            ensureDomain(c.loc);
            if (!S.timestep) throw InputError(c.loc, "write_restart before simulation_timestep", "set the time step first");
            if (opts_.checkOnly) return;
            checkpoints_.commandIndex += 1;  // a resume continues after this command
            checkpoints_.writeNamedRestart(checkpoints_.outPath(c.file));
            checkpoints_.commandIndex -= 1;
          },
          [&](const cmd::Restart& c) {
            S.restart = c;
            checkpoints_.restartSchedule.start(sc_.time + c.everyTime, c.everyTime);
          },
          [&](const cmd::ReadRestart& c) {
            ensureDomain(c.loc);
            checkpoints_.loadRestart(c.file, c.loc);
          },
          [&](const cmd::OutputSettings& c) {
            S.output = c;
            checkpoints_.dumpSchedule.start(sc_.time, 0);
          },
      },
      command);
}

void Simulation::ensureDomain(const SourceLoc& loc) {
  const SceneSettings& S = sc_.settings;
  if (sc_.comm) return;
  if (!S.domain) throw InputError(loc, "no simulation_domain before this command", "add simulation_domain low (..) high (..) first");
  const Vec3 ext = S.domain->high - S.domain->low;
  auto grid = Decomposition::chooseGrid(sc_.nranks, ext);
  const bool fits = S.processors && S.processors->grid[0] * S.processors->grid[1] * S.processors->grid[2] == sc_.nranks;
  if (S.processors && !fits && !opts_.resumeFrom.empty()) {
    // Results do not depend on the decomposition, so a resume on another rank count takes
    // the grid meltdem would choose, and says so.
    const auto& p = S.processors->grid;
    sc_.log.warn(S.processors->loc.str() + ": processors " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
                 std::to_string(p[2]) + " of the checkpoint's deck needs " + std::to_string(p[0] * p[1] * p[2]) +
                 " ranks; this resume has " + std::to_string(sc_.nranks) + ", so the domain is decomposed as " +
                 std::to_string(grid[0]) + "x" + std::to_string(grid[1]) + "x" + std::to_string(grid[2]) +
                 " instead (the results are the same on any grid)");
  } else if (S.processors) {
    grid = S.processors->grid;
    if (grid[0] * grid[1] * grid[2] != sc_.nranks)
      throw InputError(S.processors->loc,
                       "processors " + std::to_string(grid[0]) + " " + std::to_string(grid[1]) + " " + std::to_string(grid[2]) +
                           " needs " + std::to_string(grid[0] * grid[1] * grid[2]) + " MPI ranks, but this run has " + std::to_string(sc_.nranks),
                       "run with mpirun -np " + std::to_string(grid[0] * grid[1] * grid[2]) + ", or remove the processors command to let meltdem choose");
  }
  sc_.comm = std::make_unique<Comm>(sc_.mpi, Decomposition(S.domain->low, S.domain->high, S.periodic, grid, sc_.rank));
  std::ostringstream s;
  s << "domain " << vecStr(S.domain->low) << " - " << vecStr(S.domain->high) << ", " << sc_.nranks
    << " rank(s) as a " << grid[0] << "x" << grid[1] << "x" << grid[2] << " grid";
  sc_.log.info(s.str());
}

void Simulation::addParticle(const Vec3& x, const Vec3& v, const Vec3& w, double r, int material,
                             bool fixed, std::int64_t id) {
  // Every rank sees every new particle; the owner keeps it.
  if (sc_.comm->decomposition().ownerOf(x) == sc_.rank) {
    loop_.invalidateList();
    sc_.forcesValid = false;
  }
  addParticleIfOwned(sc_, x, v, w, r, material, fixed, id);
}

void Simulation::setGravity(const Vec3& g) {
  sc_.settings.gravity = g;
  if (sc_.gravity) sc_.gravity->set(g);
  else sc_.gravity = sc_.add(std::make_unique<GravityModule>(g));
}

void Simulation::enableHeat(const cmd::EnableHeatTransfer& c) {
#if MELTDEM_THERMAL
  const SceneSettings& S = sc_.settings;
  if (sc_.heat) throw InputError(c.loc, "enable_heat_transfer given twice", "keep one enable_heat_transfer command");
  for (std::size_t m = 0; m < S.materialProps.size(); ++m)
    if (S.materialProps[m].index < 0)
      throw InputError(c.loc, "enable_heat_transfer before material_properties of material '" + S.materialNames[m] + "'",
                       "give every material its material_properties (with thermalConductivity and thermalCapacity) first");
  loop_.invalidateList();
  sc_.forcesValid = false;
  sc_.heat = sc_.add(std::make_unique<thermal::HeatModule>(c, S.materialProps, sc_.store, *sc_.contact));
  if (c.radiation) sc_.add(std::make_unique<thermal::RadiationModule>(c, S.materialProps, sc_.store, *sc_.heat, *sc_.contact));
#else
  throw InputError(c.loc, "this meltdem was built without the thermal module (MELTDEM_THERMAL=OFF)",
                   "rebuild with cmake -DMELTDEM_THERMAL=ON (the default), or remove enable_heat_transfer");
#endif
}

void Simulation::enableMelting(const cmd::EnableParticleMelting& c) {
  if (!sc_.heat) throw InputError(c.loc, "enable_particle_melting needs enable_heat_transfer before it");
#if MELTDEM_THERMAL
  loop_.invalidateList();
  sc_.forcesValid = false;
  sc_.melting = sc_.add(std::make_unique<melting::MeltingModule>(c, sc_.settings.materialProps, sc_.store, *sc_.heat));
  sc_.heat->setPhaseChange(sc_.melting);
  if (sc_.fluid) {
    sc_.fluid->setPhaseChange(sc_.melting);
    sc_.melting->setSurroundings(sc_.fluid);
  }
  if (c.disableConduction) sc_.heat->disableParticleConduction();
#endif
}

void Simulation::enableFluid(const cmd::EnableCfdCoupling& c) {
  if (!sc_.heat) throw InputError(c.loc, "enable_cfd_coupling needs enable_heat_transfer before it");
#if MELTDEM_THERMAL
  sc_.fluid = sc_.add(std::make_unique<fluid::FluidModule>(c, *sc_.heat, sc_.settings.periodic,
                                                                     sc_.settings.gravity));
  sc_.heat->setConvection(c);
  sc_.heat->setSurroundings(sc_.fluid);
  if (sc_.melting) {
    sc_.fluid->setPhaseChange(sc_.melting);
    sc_.melting->setSurroundings(sc_.fluid);
  }
  if (c.forces) sc_.add(std::make_unique<fluid::FluidForces>(c, sc_.store, sc_.settings.gravity, *sc_.fluid));
#endif
}

void Simulation::setProperty(const cmd::SetParticleProperty& c) {
  if (!sc_.heat) throw InputError(c.loc, "set particle_property needs enable_heat_transfer before it");
#if MELTDEM_THERMAL
  const Region* region = nullptr;
  if (c.region)
    for (const auto& r : sc_.settings.regions)
      if (r.def.name == *c.region) region = &r;
  for (int i = 0; i < sc_.store.nOwned(); ++i) {
    if (region && !region->contains(sc_.store.x()[i])) continue;
    if (c.property == cmd::ParticleProperty::Temperature) sc_.heat->setTemperature(sc_.store, i, c.value);
    else sc_.heat->setHeatSource(sc_.store, i, c.value);
  }
#endif
}

void Simulation::insert(const cmd::Insertion& c) {
  const SceneSettings& S = sc_.settings;
  ensureDomain(c.loc);
  InsertRequest req;
  for (const auto& r : S.regions)
    if (r.def.name == c.region) req.region = r;
  const cmd::ParticleDistribution* dist = nullptr;
  for (const auto& d : S.distributions)
    if (d.name == c.distribution) dist = &d;
  if (!dist) throw InputError(c.loc, "unknown particle_distribution '" + c.distribution + "'");
  for (int ti : dist->templateIndices) {
    const auto& t = S.templates.at(static_cast<std::size_t>(ti));
    req.templates.push_back({t.radius, S.materialProps[static_cast<std::size_t>(t.materialIndex)].density,
                             t.materialIndex, ti});
  }
  req.fractions = dist->fractions;
  req.massBased = dist->massBased;
  req.count = c.targetCount;
  req.seed = c.seed;
  req.velocityMode = c.velocityMode;
  req.velocity = c.velocity;
  req.velocitySpread = c.velocitySpread;

  // The existing particles, identical on every rank, so the draw is rank-count independent.
  const int n = sc_.store.nOwned();
  std::vector<double> local(static_cast<std::size_t>(n) * 4);
  for (int i = 0; i < n; ++i) {
    local[static_cast<std::size_t>(i) * 4 + 0] = sc_.store.x()[i].x();
    local[static_cast<std::size_t>(i) * 4 + 1] = sc_.store.x()[i].y();
    local[static_cast<std::size_t>(i) * 4 + 2] = sc_.store.x()[i].z();
    local[static_cast<std::size_t>(i) * 4 + 3] = sc_.store.radius()[i];
  }
  int cnt = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(sc_.nranks)), displs(static_cast<std::size_t>(sc_.nranks));
  MPI_Allgather(&cnt, 1, MPI_INT, counts.data(), 1, MPI_INT, sc_.mpi);
  int total = 0;
  for (int r = 0; r < sc_.nranks; ++r) displs[static_cast<std::size_t>(r)] = total, total += counts[static_cast<std::size_t>(r)];
  std::vector<double> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(local.data(), cnt, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, sc_.mpi);
  std::vector<Sphere> existing;
  for (std::size_t k = 0; k + 3 < all.size(); k += 4) existing.push_back({Vec3(all[k], all[k + 1], all[k + 2]), all[k + 3]});

  // A count the region cannot hold is refused at once (the packing would try for ever).
  {
    double weight = 0, volume = 0;  // per unit of the fractions: number and volume
    for (std::size_t k = 0; k < req.templates.size(); ++k) {
      const double v = 4.0 / 3.0 * M_PI * std::pow(req.templates[k].radius, 3);
      const double number = req.massBased ? req.fractions[k] / (req.templates[k].density * v) : req.fractions[k];
      weight += number;
      volume += number * v;
    }
    const double fill = static_cast<double>(c.targetCount) * volume / weight / req.region.volume(S.domain->low, S.domain->high);
    // Random sequential addition jams near 38 % for one size; mixtures pack somewhat denser.
    const double reachable = req.templates.size() == 1 ? 0.40 : 0.55;
    if (std::isfinite(fill) && fill > reachable) {  // not finite: sizes the time-step checks refuse
      std::ostringstream m;
      m << "target_particle_count " << c.targetCount << " fills " << std::round(100 * fill) << " % of region '" << c.region
        << "', more than random insertion can reach";
      throw InputError(c.loc, m.str(),
                       "random packing jams near 30-35 % solid fraction (rarely above 50 % for mixed sizes): lower "
                       "target_particle_count, enlarge the region, or insert in several steps with simulate in between");
    }
  }
  const InsertOutcome out = packInsert(req, existing, S.walls, sc_.time, S.domain->low, S.domain->high, S.periodic);
  if (!out.complete) {
    std::ostringstream m;
    m << "insertion could place only " << out.particles.size() << " of " << c.targetCount
      << " particles in region '" << c.region << "' without overlaps";
    throw InputError(c.loc, m.str(),
                     "enlarge the region, lower target_particle_count, or insert in several steps "
                     "with simulate in between (random packing jams near 30-35 % solid fraction)");
  }
  for (const auto& p : out.particles) {
    const auto& t = req.templates[static_cast<std::size_t>(p.templ)];
    addParticle(p.x, p.v, Vec3::Zero(), t.radius, t.material, false, nextId());
  }
  std::ostringstream s;
  s << "inserted " << out.particles.size() << " particles in region '" << c.region << "'";
  sc_.log.info(s.str());
}

void Simulation::insertByRate(const cmd::RateInsertion& c) {
  const SceneSettings& S = sc_.settings;
  ensureDomain(c.loc);
  Region region;
  for (const auto& r : S.regions)
    if (r.def.name == c.region) region = r;
  const cmd::ParticleDistribution* dist = nullptr;
  for (const auto& d : S.distributions)
    if (d.name == c.distribution) dist = &d;
  if (!dist) throw InputError(c.loc, "unknown particle_distribution '" + c.distribution + "'");
  std::vector<InsertTemplate> templates;
  for (int ti : dist->templateIndices) {
    const auto& t = S.templates.at(static_cast<std::size_t>(ti));
    templates.push_back({t.radius, S.materialProps[static_cast<std::size_t>(t.materialIndex)].density, t.materialIndex, ti});
  }
  std::function<void(ParticleStore&, int)> initialise;
  if (c.temperature) {
    if (!sc_.heat)
      throw InputError(c.loc, "set_particle_property_scalar temperature needs enable_heat_transfer before this insertion",
                       "move enable_heat_transfer above the insertion, or drop the temperature");
#if MELTDEM_THERMAL
    const double T = *c.temperature;
    thermal::HeatModule* heat = sc_.heat;
    initialise = [heat, T](ParticleStore& s, int i) { heat->setTemperature(s, i, T); };  // books the heat it brings
#endif
  }
  cmd::RateInsertion cfg = c;
  if (cfg.startTime < 0) cfg.startTime = sc_.time;  // not given: from now on
  if (cfg.total) {
    // A total over the interval: its rate, and a schedule that stops owing at the total.
    if (!(*cfg.endTime > cfg.startTime))
      throw InputError(c.loc, "end_time " + fmtG(*cfg.endTime) + " s is not after the start of the insertion (" +
                                  fmtG(cfg.startTime) + " s, the time of the command), so its total has no interval",
                       "give an end_time later than " + fmtG(cfg.startTime) + " s, or a start_time before end_time");
    cfg.rate = *cfg.total / (*cfg.endTime - cfg.startTime);
  }
  if (c.everyTime > 0) pulseIntervals_.emplace_back(c.loc, c.everyTime);
  if (!c.checkOverlap) {
    double lightest = 1e300;
    for (const InsertTemplate& t : templates) lightest = std::min(lightest, templateMass(t));
    uncheckedPulses_.push_back({c.loc, c.everyTime, c.massRate ? c.rate / lightest : c.rate});
  }
  auto m = std::make_unique<RateInsertionModule>(cfg, region, std::move(templates), *dist, S.walls, S.domain->low,
                                                 S.domain->high, S.periodic, std::move(initialise));
  sc_.insertions.push_back(sc_.add(std::move(m)));
}

void Simulation::disableCommand(const cmd::DisableCommand& c) {
  for (RateInsertionModule* m : sc_.insertions)
    if (m->id() == c.id) {
      m->disable();
      sc_.log.info("insertion " + c.id + " disabled at time " + fmtG(sc_.time) + " (" + std::to_string(m->inserted()) +
                   " particles inserted, " + fmtG(m->wallSeconds()) + " s wall in its pulses)");
      return;
    }
  throw InputError(c.loc, "disable_command: no insertion with id '" + c.id + "'", "give the id of an insertion mode rate_in_region or stream");
}

void Simulation::createParticle(const cmd::CreateParticle& c) {
  const SceneSettings& S = sc_.settings;
  ensureDomain(c.loc);
  for (int a = 0; a < 3; ++a)
    if (c.position[a] < S.domain->low[a] || c.position[a] >= S.domain->high[a])
      throw InputError(c.loc, "create_particle position " + vecStr(c.position) + " is outside the simulation_domain",
                       "move the particle inside " + vecStr(S.domain->low) + " - " + vecStr(S.domain->high));
  const auto& t = S.templates.at(static_cast<std::size_t>(c.templateIndex));
  addParticle(c.position, c.velocity, c.angularVelocity, t.radius, t.materialIndex, c.fixed, nextId());
}

void Simulation::readParticles(const cmd::ReadParticles& given) {
  const SceneSettings& S = sc_.settings;
  ensureDomain(given.loc);
  // A resumed deck reads its particle files only for commands after the checkpoint.
  cmd::ReadParticles read;
  if (given.deferred) {
    read = given;
    std::string text, why;
    if (!io::readWholeFile(given.file, text, why))
      throw InputError(given.loc, "cannot read particle file '" + given.file + "': " + why,
                       "paths are relative to the folder of the deck file");
    io::DiagSink diags;
    io::noteSourceFile(deck_.files, given.file, contentHash(text));
    read.rows = io::parseParticleCsv(text, given.file, diags);
    if (!diags.empty()) throw InputError(diags.take());
  }
  const cmd::ReadParticles& c = given.deferred ? read : given;
  const auto& t = S.templates.at(static_cast<std::size_t>(c.templateIndex));
  // Ids given in the file must not collide with particles that already exist.
  std::int64_t fileMax = 0;
  for (const auto& row : c.rows)
    if (row.id) {
      if (*row.id <= sc_.maxIdSeen)
        throw InputError(c.loc, "particle id " + std::to_string(*row.id) + " in " + c.file + " is already in use",
                         "ids in the file must be larger than " + std::to_string(sc_.maxIdSeen) + " or left out");
      fileMax = std::max(fileMax, *row.id);
    }
  for (const auto& row : c.rows) {
    for (int a = 0; a < 3; ++a)
      if (row.x[a] < S.domain->low[a] || row.x[a] >= S.domain->high[a])
        throw InputError(c.loc, "a particle of " + c.file + " at " + vecStr(row.x) + " is outside the simulation_domain");
    const std::int64_t id = row.id ? *row.id : std::max(fileMax, sc_.maxIdSeen) + 1;
    addParticle(row.x, row.v, Vec3::Zero(), row.radius.value_or(t.radius), t.materialIndex, false, id);
  }
}

}  // namespace meltdem
