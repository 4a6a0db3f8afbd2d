// set particle_property, enable_cfd_coupling, and the whole-deck rules of the thermal
// commands (finishDeck).
//
// enable_cfd_coupling [model builtin] fluid_temperature TF (heat_transfer_coefficient H |
//   ranz_marshall fluid_conductivity KF fluid_viscosity MU fluid_density RHOF
//   fluid_heat_capacity CF fluid_velocity (..)) [cell_size DX] [initial_liquid_mass M]
//   [cell_heat_capacity C | fluid_heat_capacity C]
//   [fluid_density RHOF [fluid_viscosity MU] [drag_model schiller_naumann|di_felice]
//    [fluid_velocity (..)] [liquid_level H [liquid_cross_section A]]]
// fluid_density, fluid_viscosity and fluid_velocity are also the inputs of ranz_marshall;
// without it they are optional and give the forces alone. fluid_density turns the forces on
// (buoyancy; drag when fluid_viscosity is given too), so a deck without it keeps a liquid
// that only exchanges heat. liquid_level H is the height x . (-g/|g|) of the free surface;
// liquid_cross_section A (m^2, the container's section) makes it rise by the melt's volume / A.
// drag_model needs fluid_viscosity (no viscosity, no drag).
// `fluid_heat_capacity` has two meanings, settled by ranz_marshall (keywords come in any
// order, so position cannot decide): with ranz_marshall it is the fluid's specific heat
// CF (J/(kg K)) of the Prandtl number; without, it is the per-cell total heat
// capacity (J/K, the fluid temperature then evolves), the same as `cell_heat_capacity`.
// With ranz_marshall the per-cell capacity is spelled `cell_heat_capacity`; without it,
// giving both spellings is an error (they would set one value twice).
// The gas above the level: gas_temperature TG (gas_heat_transfer_coefficient HG |
// gas_ranz_marshall gas_conductivity KG gas_viscosity MUG gas_density RHOG gas_heat_capacity CG
// [gas_velocity (..)]); it needs liquid_level (without a level the fluid is everywhere).
#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {

const char* const kHeatExample = "enable_heat_transfer initial_particle_temperature T0";

// `what` needs an earlier enable_heat_transfer; reported once per command word.
bool needHeat(ParseContext& c, const SourceLoc& at, const std::string& what) {
  if (c.heat) return true;
  if (c.once("need-heat:" + what))
    c.error(at, what + " needs an enable_heat_transfer command before it",
            "add '" + std::string(kHeatExample) + "' above this line");
  return false;
}

const char* const kGasProps[] = {"gas_conductivity", "gas_viscosity", "gas_density", "gas_heat_capacity"};
const char* const kGasKeys[] = {"gas_heat_transfer_coefficient", "gas_ranz_marshall", "gas_conductivity", "gas_viscosity",
                                "gas_density", "gas_heat_capacity", "gas_velocity"};

// The gas keywords of enable_cfd_coupling (header comment).
void readGas(ParseContext& c, Args& a, cmd::EnableCfdCoupling& f) {
  const Token* tg = a.keyToken("gas_temperature");
  if (!tg) {
    if (!a.mistyped("gas_temperature"))
      for (const char* k : kGasKeys)
        a.notApplicable(k, "enable_cfd_coupling without 'gas_temperature'",
                        "the gas needs its temperature: add 'gas_temperature TG' (K)");
    return;
  }
  cmd::GasConvection g;
  g.loc = a.at(*tg);
  if (!a.has("liquid_level") && !a.mistyped("liquid_level"))
    c.error(g.loc, "gas_temperature sets the gas above the liquid's level, but no liquid_level is given",
            "add 'liquid_level H' (with fluid_density), or drop the gas keywords: without a level the fluid is everywhere");
  if (auto v = a.number("gas_temperature", temperatureRange())) g.temperature = *v;
  const Token* htc = a.keyToken("gas_heat_transfer_coefficient");
  const Token* ranz = a.keyToken("gas_ranz_marshall");
  if (htc && ranz) {
    c.error(a.at(htc->off > ranz->off ? *htc : *ranz),
            "enable_cfd_coupling takes 'gas_heat_transfer_coefficient' or 'gas_ranz_marshall', not both",
            "they are mutually exclusive: keep one");
    return;  // which of them the other gas keywords belong to is unknown
  } else if (!htc && !ranz && !a.mistyped("gas_heat_transfer_coefficient") && !a.mistyped("gas_ranz_marshall")) {
    c.error(g.loc, "gas_temperature needs 'gas_heat_transfer_coefficient HG' or 'gas_ranz_marshall ...'",
            "e.g. gas_heat_transfer_coefficient 30, or gas_ranz_marshall gas_conductivity 0.08 gas_viscosity 5e-5 "
            "gas_density 0.3 gas_heat_capacity 1200");
  }
  if (auto h = a.number("gas_heat_transfer_coefficient", htcRange())) g.heatTransferCoefficient = *h;
  if (ranz) {
    g.htcModel = cmd::HeatTransferCoefficientModel::RanzMarshall;
    for (const char* k : kGasProps) a.requireFor(k, *ranz);
    if (auto v = a.number("gas_conductivity", conductivityRange())) g.conductivity = *v;
    if (auto v = a.number("gas_viscosity", viscosityRange())) g.viscosity = *v;
    if (auto v = a.number("gas_density", densityRange())) g.density = *v;
    if (auto v = a.number("gas_heat_capacity", specificHeatRange())) g.heatCapacity = *v;
    if (auto v = a.vec3("gas_velocity", speedRange())) g.velocity = *v;
  } else if (!a.mistyped("gas_ranz_marshall")) {
    for (const char* k : kGasProps)
      a.notApplicable(k, "enable_cfd_coupling without 'gas_ranz_marshall'",
                      "the gas properties are the inputs of 'gas_ranz_marshall'; with 'gas_heat_transfer_coefficient' "
                      "the gas's h is constant");
    a.notApplicable("gas_velocity", "enable_cfd_coupling without 'gas_ranz_marshall'",
                    "the gas's velocity enters its Reynolds number only: add gas_ranz_marshall or drop gas_velocity");
  }
  f.gas = g;
}

}  // namespace

void parseSet(ParseContext& c, const CommandLine& cl) {
  const auto& toks = cl.tokens;
  cmd::SetParticleProperty s;
  s.loc = cl.line.loc(toks[0].off);
  const std::vector<std::string> keys{"temperature", "heat_source", "region"};
  auto isKey = [&](const Token& t) {
    for (const auto& k : keys)
      if (t.kind == TokKind::Word && t.text == k) return true;
    return false;
  };
  // `set X ...` with an unknown X: what the rest of the line means is unknown too.
  if (toks.size() > 1 && !isKey(toks[1]) &&
      !(toks[1].kind == TokKind::Word && toks[1].text == "particle_property")) {
    std::string hint = toks[1].kind == TokKind::Word ? didYouMean(toks[1].text, {"particle_property"}) : "";
    c.error(cl.line.loc(toks[1].off), "unknown 'set' target " + shown(toks[1].text),
            hint.empty() ? "write 'set particle_property temperature|heat_source VALUE [region NAME]'" : hint);
    c.out.emplace_back(std::move(s));
    return;
  }
  Args a(c, cl, 1,
         {{"temperature", 1, "a temperature > 0 (K)"},
          {"heat_source", 1, "a number (W per particle)"},
          {"region", 1, "a region id"}},
         {"'particle_property'"});
  needHeat(c, s.loc, "set particle_property");
  const bool temp = a.has("temperature"), source = a.has("heat_source");
  if (temp && source) {
    const Token* second = a.keyToken("temperature")->off > a.keyToken("heat_source")->off
                              ? a.keyToken("temperature") : a.keyToken("heat_source");
    c.error(a.at(*second), "set particle_property sets 'temperature' or 'heat_source', not both",
            "use one set line per property");
  } else if (!temp && !source && a.pos(0) && !a.mistyped("temperature") && !a.mistyped("heat_source")) {
    c.error(s.loc, "set particle_property needs 'temperature T' or 'heat_source Q'",
            "e.g. set particle_property temperature 300");
  }
  if (source && !temp) {
    s.property = cmd::ParticleProperty::HeatSource;
    if (auto v = a.number("heat_source", powerRange())) s.value = *v;
  } else if (auto v = a.number("temperature", temperatureRange())) {
    s.value = *v;
  }
  if (const Token* t = a.value("region")) {
    s.region = t->text;
    lookupId(c, a, c.regions, "region", *t, "region id NAME type ...");
  }
  c.out.emplace_back(std::move(s));
}

void parseEnableCfdCoupling(ParseContext& c, const CommandLine& cl) {
  static const char* const kRanz[] = {"fluid_conductivity", "fluid_viscosity", "fluid_density",
                                      "fluid_heat_capacity", "fluid_velocity"};
  // Without ranz_marshall, fluid_heat_capacity is the per-cell capacity (header comment).
  static const char* const kRanzOnly[] = {"fluid_conductivity"};
  static const char* const kForces[] = {"fluid_viscosity", "fluid_velocity", "liquid_level", "drag_model",
                                        "liquid_cross_section"};
  Args a(c, cl, 0,
         {{"model", 1, "builtin"},
          {"fluid_temperature", 1, "a temperature > 0 (K)"},
          {"heat_transfer_coefficient", 1, "a number >= 0 (W/(m^2 K))"},
          {"ranz_marshall", 0, ""},
          {"fluid_conductivity", 1, "a number > 0 (W/(m K))"},
          {"fluid_viscosity", 1, "a number > 0 (Pa s)"},
          {"fluid_density", 1, "a number > 0 (kg/m^3)"},
          {"fluid_heat_capacity", 1, "a number > 0 (J/(kg K) with ranz_marshall, else J/K per cell)"},
          {"fluid_velocity", 1, "(vx,vy,vz)"},
          {"cell_size", 1, "a length > 0"},
          {"initial_liquid_mass", 1, "a mass >= 0 (kg per cell)"},
          {"cell_heat_capacity", 1, "a number > 0 (J/K per cell)"},
          {"liquid_level", 1, "a height (along -gravity)"},
          {"drag_model", 1, "schiller_naumann or di_felice"},
          {"liquid_cross_section", 1, "an area > 0 (m^2)"},
          {"liquid_emissivity", 1, "a number in [0, 1]"},
          {"gas_temperature", 1, "a temperature > 0 (K)"},
          {"gas_heat_transfer_coefficient", 1, "a number >= 0 (W/(m^2 K))"},
          {"gas_ranz_marshall", 0, ""},
          {"gas_conductivity", 1, "a number > 0 (W/(m K))"},
          {"gas_viscosity", 1, "a number > 0 (Pa s)"},
          {"gas_density", 1, "a number > 0 (kg/m^3)"},
          {"gas_heat_capacity", 1, "a number > 0 (J/(kg K))"},
          {"gas_velocity", 1, "(vx,vy,vz)"}});
  cmd::EnableCfdCoupling f;
  f.loc = a.cmdLoc();
  if (c.cfd)
    c.error(f.loc, "enable_cfd_coupling given twice", "the fluid is set up once; first at " + c.cfd->str());
  needHeat(c, f.loc, "enable_cfd_coupling");
  a.choice("model", {"builtin"});
  a.require("fluid_temperature");
  if (auto v = a.number("fluid_temperature", temperatureRange())) f.fluidTemperature = *v;

  const Token* htc = a.keyToken("heat_transfer_coefficient");
  const Token* ranz = a.keyToken("ranz_marshall");
  if (htc && ranz) {
    c.error(a.at(htc->off > ranz->off ? *htc : *ranz),
            "enable_cfd_coupling takes 'heat_transfer_coefficient' or 'ranz_marshall', not both",
            "they are mutually exclusive: keep one");
  } else if (!htc && !ranz && !a.mistyped("heat_transfer_coefficient") && !a.mistyped("ranz_marshall")) {
    c.error(f.loc, "enable_cfd_coupling needs 'heat_transfer_coefficient H' or 'ranz_marshall ...'",
            "e.g. heat_transfer_coefficient 100, or ranz_marshall fluid_conductivity KF fluid_viscosity MU "
            "fluid_density RHOF fluid_heat_capacity CF fluid_velocity (vx,vy,vz)");
  }
  if (auto h = a.number("heat_transfer_coefficient", htcRange())) f.heatTransferCoefficient = *h;
  if (ranz) {
    f.htcModel = cmd::HeatTransferCoefficientModel::RanzMarshall;
    for (const char* k : kRanz) a.requireFor(k, *ranz);
    if (auto v = a.number("fluid_conductivity", conductivityRange())) f.fluidConductivity = *v;
    if (auto v = a.number("fluid_viscosity", viscosityRange())) f.fluidViscosity = *v;
    if (auto v = a.number("fluid_density", densityRange())) f.fluidDensity = *v;
    if (auto v = a.number("fluid_heat_capacity", specificHeatRange())) f.fluidHeatCapacity = *v;
    if (auto v = a.vec3("fluid_velocity", speedRange())) f.fluidVelocity = *v;
  } else if (!a.mistyped("ranz_marshall")) {
    for (const char* k : kRanzOnly)
      a.notApplicable(k, "enable_cfd_coupling without 'ranz_marshall'",
                      "the fluid properties are the inputs of 'ranz_marshall'; with "
                      "'heat_transfer_coefficient' h is constant");
    if (auto v = a.number("fluid_viscosity", viscosityRange())) f.fluidViscosity = *v;
    if (auto v = a.number("fluid_density", densityRange())) f.fluidDensity = *v;
    if (auto v = a.vec3("fluid_velocity", speedRange())) f.fluidVelocity = *v;
  }
  if (a.has("fluid_density")) {
    f.forces = true;
  } else if (!ranz && !a.mistyped("fluid_density")) {  // ranz_marshall reports it missing
    for (const char* k : kForces)
      a.notApplicable(k, "enable_cfd_coupling without 'fluid_density'",
                      "buoyancy and drag need the liquid's density: add 'fluid_density RHOF'");
  }
  f.liquidLevel = a.number("liquid_level", lengthRange());
  f.levelCrossSection = a.number("liquid_cross_section", areaRange());
  if (const Token* t = a.keyToken("liquid_cross_section"); t && f.forces && !a.has("liquid_level"))
    c.error(a.at(*t), "liquid_cross_section makes the liquid level rise, but no liquid_level is given",
            "add 'liquid_level H' (the starting height of the free surface), or drop liquid_cross_section");
  if (const auto m = a.choice("drag_model", {"schiller_naumann", "di_felice"})) {
    if (*m == 1) f.dragModel = cmd::DragModel::DiFelice;
    if (f.forces && !a.has("fluid_viscosity"))
      c.error(a.at(*a.keyToken("drag_model")), "drag_model needs fluid_viscosity: without it there is no drag",
              "add 'fluid_viscosity MU' (Pa s), or drop drag_model");
  }
  if (const Token* t = a.keyToken("liquid_emissivity")) {
    f.liquidEmissivity = a.number("liquid_emissivity", Range{0, 1, false, false, "in [0, 1]", {}});
    f.liquidEmissivityLoc = a.at(*t);
    if (!a.has("liquid_level"))
      c.error(a.at(*t), "liquid_emissivity makes the liquid's free surface radiate, but no liquid_level is given",
              "add 'liquid_level H' (and fluid_density), or drop liquid_emissivity");
    else if (a.has("cell_heat_capacity") || (!ranz && a.has("fluid_heat_capacity")))
      c.error(a.at(*t), "liquid_emissivity needs a held fluid temperature: the radiation its surface exchanges would not reach the cells",
              "drop cell_heat_capacity (the fluid is then held at fluid_temperature), or drop liquid_emissivity");
  }
  readGas(c, a, f);
  f.cellSize = a.number("cell_size", positiveLength());
  if (auto v = a.number("initial_liquid_mass", massRange())) f.initialLiquidMass = *v;
  f.cellHeatCapacity = a.number("cell_heat_capacity", heatCapacityRange());
  if (!ranz && !a.mistyped("ranz_marshall") && a.has("fluid_heat_capacity")) {
    const Token* fhc = a.keyToken("fluid_heat_capacity");
    if (const Token* chc = a.keyToken("cell_heat_capacity")) {
      c.error(a.at(fhc->off > chc->off ? *fhc : *chc),
              "'fluid_heat_capacity' and 'cell_heat_capacity' both set the heat capacity per fluid cell "
              "(without ranz_marshall)",
              "keep one of them (J/K per cell); with ranz_marshall, fluid_heat_capacity is the fluid's "
              "specific heat (J/(kg K)) instead");
    } else {
      f.cellHeatCapacity = a.number("fluid_heat_capacity", heatCapacityRange());
    }
  }
  if (!c.cfd) c.cfd = f.loc;
  c.out.emplace_back(std::move(f));
}

void finishDeck(ParseContext& c) {
  if (c.liquidSolidification && !c.cfd)
    c.error(*c.liquidSolidification,
            "enable_liquid_solidification yes needs an enable_cfd_coupling command in the deck",
            "the liquid that solidifies comes from the fluid: add 'enable_cfd_coupling "
            "fluid_temperature TF heat_transfer_coefficient H' (before or after this line), or "
            "use 'enable_liquid_solidification no'");
}

}  // namespace meltdem::io
