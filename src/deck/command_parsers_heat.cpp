// enable_heat_transfer, enable_particle_melting: validated here, executed by HeatTransfer.
// attenuate_solidification must be > 0: the specification's "larger than 1" contradicts its own
// default of 1, so any positive factor is accepted (README, Particle melting).
#include "core/features.hpp"
#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/expr.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {
constexpr std::int64_t kMaxShells = 1000;  // a radial grid finer than this is never useful
}

void parseEnableHeatTransfer(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"initial_particle_temperature", 1, "a temperature > 0 (K)"},
          {"id", 1, "a name"},
          {"internal_temperature_model", 1, "uniform|shell"},
          {"number_of_shells", 1, "an integer in [1, 1000]"},
          {"shell_solver", 1, "implicit|explicit"},
          {"conduction_model", 1, "batchelor|liggghts"},
          {"area_correction", 1, "yes|no"},
          {"maximum_particle_temperature", 1, "a temperature > 0 (K)"},
          {"enable_radiation", 1, "yes|no"},
          {"emissivity", 1, "a number in [0, 1]"},
          {"max_relative_radius", 1, "a number >= 2 (centre distance / mean radius)"},
          {"surroundings_temperature", 1, "a temperature >= 0 (K)"},
          {"radiation_interval", 1, "an integer in [1, 1000000] (steps)"},
          {"radiation_rays", 1, "an integer in [0, 1000000] (directions per particle)"},
          {"radiation_far_tolerance", 1, "a number in [0, 1] (relative motion before a new trace)"},
          {"refractory_walls", 1, "yes|no"}});
  cmd::EnableHeatTransfer h;
  h.loc = a.cmdLoc();
  if constexpr (!kThermal)
    c.error(h.loc, "this meltdem was built without the thermal module (MELTDEM_THERMAL=OFF)",
            "rebuild with cmake -DMELTDEM_THERMAL=ON (the default), or remove enable_heat_transfer");
  // The module reads every material's thermal properties when it is built.
  needBefore(c, a, c.materials, "materials", "materials {NAME,...}");
  a.require("initial_particle_temperature");
  const auto t0 = a.number("initial_particle_temperature", temperatureRange());
  if (t0) h.initialParticleTemperature = *t0;
  const Token* idTok = a.value("id");
  if (idTok) {
    if (!isIdentifier(idTok->text))
      c.error(a.at(*idTok), "heat-transfer id " + shown(idTok->text) + " is not a valid id",
              "ids are letters, digits and _ (they appear in id_ID.member)");
    else
      h.id = idTok->text;
  }
  if (!idTok || h.id == idTok->text) {
    // Register even a default id, so a second unnamed enable_heat_transfer is a duplicate.
    if (auto it = c.heatIds.byName.find(h.id); it != c.heatIds.byName.end()) {
      c.error(idTok ? a.at(*idTok) : h.loc, "heat-transfer id " + shown(h.id) + " is already defined",
              "first defined at " + it->second.second.str() + "; give this one 'id OTHER'");
    } else {
      c.heatIds.byName.emplace(h.id, std::make_pair(static_cast<int>(c.heatIds.names.size()), h.loc));
      c.heatIds.names.push_back(h.id);
    }
  }
  const auto model = a.choice("internal_temperature_model", {"uniform", "shell"});
  if (model)
    h.internalModel = *model == 0 ? cmd::InternalTemperatureModel::Uniform : cmd::InternalTemperatureModel::Shell;
  if (a.has("internal_temperature_model") && !model) {
    // The model is unknown, so whether the shell keywords apply is too: say nothing more.
  } else if (!model && a.has("number_of_shells")) {
    // Aspherix's spelling: number_of_shells N alone selects the model, N = 1 the uniform one.
    if (auto n = a.integer("number_of_shells", 1, kMaxShells); n && *n > 1) {
      h.internalModel = cmd::InternalTemperatureModel::Shell;
      h.numberOfShells = static_cast<int>(*n);
      if (auto sv = a.choice("shell_solver", {"implicit", "explicit"}))
        h.shellSolver = *sv == 0 ? cmd::ShellSolver::Implicit : cmd::ShellSolver::Explicit;
    } else if (n) {
      a.notApplicable("shell_solver", "number_of_shells 1 (the uniform model)", "use number_of_shells 2 or more for shells");
    }
  } else if (h.internalModel == cmd::InternalTemperatureModel::Uniform) {
    for (const char* k : {"number_of_shells", "shell_solver"})
      a.notApplicable(k, "internal_temperature_model uniform",
                      "add 'internal_temperature_model shell' to use shells");
  } else {
    if (auto n = a.integer("number_of_shells", 1, kMaxShells)) h.numberOfShells = static_cast<int>(*n);
    if (auto s = a.choice("shell_solver", {"implicit", "explicit"}))
      h.shellSolver = *s == 0 ? cmd::ShellSolver::Implicit : cmd::ShellSolver::Explicit;
  }
  if (auto m = a.choice("conduction_model", {"batchelor", "liggghts"}))
    h.conductionModel = *m == 0 ? cmd::ConductionModel::Batchelor : cmd::ConductionModel::Liggghts;
  if (auto y = a.yesNo("area_correction")) h.areaCorrection = *y;
  h.maximumParticleTemperature = a.number("maximum_particle_temperature", temperatureRange());
  if (t0 && h.maximumParticleTemperature && !(*h.maximumParticleTemperature > *t0)) {
    c.error(a.at(*a.value("maximum_particle_temperature")),
            "'maximum_particle_temperature' " + formatNumber(*h.maximumParticleTemperature) +
                " must exceed 'initial_particle_temperature' " + formatNumber(*t0));
    h.maximumParticleTemperature.reset();
  }
  if (auto y = a.yesNo("enable_radiation")) h.radiation = *y;
  if (!h.radiation) {
    for (const char* k : {"emissivity", "max_relative_radius", "surroundings_temperature", "radiation_interval",
                          "radiation_rays", "radiation_far_tolerance", "refractory_walls"})
      a.notApplicable(k, "enable_radiation no", "add 'enable_radiation yes' to radiate");
  } else {
    h.emissivity = a.number("emissivity", Range{0, 1, false, false, "in [0, 1]", {}});
    // Touching spheres are 2 mean radii apart: a smaller value would exclude every pair.
    if (auto r = a.number("max_relative_radius", Range{2, 1e3, false, false, "in [2, 1000]", {}})) h.maxRelativeRadius = *r;
    h.surroundingsTemperature = a.number("surroundings_temperature", temperatureOrZero());
    if (auto k = a.integer("radiation_interval", 1, 1'000'000)) {
      h.radiationInterval = static_cast<int>(*k);
      h.radiationIntervalLoc = a.at(*a.value("radiation_interval"));
    }
    if (auto k = a.integer("radiation_rays", 0, 1'000'000)) h.radiationRays = static_cast<int>(*k);
    if (auto t = a.number("radiation_far_tolerance", Range{0, 1, false, false, "in [0, 1]", {}})) h.radiationFarTolerance = *t;
    if (auto y = a.yesNo("refractory_walls")) h.refractoryWalls = *y;
  }
  if (!c.heat) c.heat = h.loc;
  c.out.emplace_back(std::move(h));
}

void parseEnableParticleMelting(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"minimum_volume", 1, "a volume > 0"},
          {"minimum_radius", 1, "a radius > 0"},
          {"disable_conduction", 1, "yes|no"},
          {"enable_liquid_solidification", 1, "yes|no"},
          {"attenuate_solidification", 1, "a number > 0"}});
  cmd::EnableParticleMelting m;
  m.loc = a.cmdLoc();
  if (c.melting)
    c.error(m.loc, "enable_particle_melting given twice", "first given at " + c.melting->str());
  if (!c.heat)
    c.error(m.loc, "enable_particle_melting needs enable_heat_transfer before it",
            "add 'enable_heat_transfer initial_particle_temperature T0' above this line");
  const bool vol = a.has("minimum_volume"), rad = a.has("minimum_radius");
  if (vol && rad)
    c.error(m.loc, "enable_particle_melting takes 'minimum_volume' or 'minimum_radius', not both",
            "they are mutually exclusive: keep one");
  else if (!vol && !rad)
    c.error(m.loc, "enable_particle_melting needs 'minimum_volume V' or 'minimum_radius R'",
            "one of them is mandatory, e.g. minimum_volume 1e-11");
  m.minimumVolume = a.number("minimum_volume", volumeRange());
  m.minimumRadius = a.number("minimum_radius", positiveLength());
  if (auto y = a.yesNo("disable_conduction")) m.disableConduction = *y;
  if (auto y = a.yesNo("enable_liquid_solidification")) {
    m.enableLiquidSolidification = *y;
    // The fluid supplies the liquid; enable_cfd_coupling may come later, so this is
    // checked at the end of the deck (finishDeck). A muted line reports nothing more.
    if (*y && !c.liquidSolidification && !c.diags.muted())
      c.liquidSolidification = a.at(*a.keyToken("enable_liquid_solidification"));
  }
  if (auto v = a.number("attenuate_solidification", positive())) m.attenuateSolidification = *v;
  if (!c.melting) c.melting = m.loc;
  c.out.emplace_back(std::move(m));
}

}  // namespace meltdem::io
