// materials, material_properties, material_interaction_properties.
#include <algorithm>
#include <unordered_set>

#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

void parseMaterials(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 1, {}, {"the list of material names {NAME,...}"});
  cmd::Materials m;
  m.loc = a.cmdLoc();
  const bool first = !c.materials;
  if (!first)
    c.error(m.loc, "materials given twice", "list every material once; first at " + c.materials->str());
  else
    setupOnly(c, a);
  if (const Token* t = a.pos(0)) {
    if (const auto* items = a.listOf(*t, "materials")) {
      std::unordered_set<std::string> seen;  // a set: a list may hold a million names
      for (const auto& it : *items) {
        Token word;
        word.text = it.text;
        word.off = it.off;
        auto name = a.nameOf(word, "materials");
        if (!name) continue;
        if (!seen.insert(*name).second) {
          c.error(a.at(it), "material " + shown(*name) + " is listed twice", "material names must be unique");
          continue;
        }
        m.names.push_back(*name);
      }
    }
  }
  if (first) {
    c.materials = m.loc;
    c.materialNames = m.names;
    for (std::size_t i = 0; i < m.names.size(); ++i) c.materialIndex.emplace(m.names[i], static_cast<int>(i));
    c.materialProps.assign(m.names.size(), std::nullopt);
  }
  c.out.emplace_back(std::move(m));
}

void parseMaterialProperties(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 1,
         {{"density", 1, "a number > 0"},
          {"youngsModulus", 1, "a number > 0"},
          {"poissonsRatio", 1, "a number in (-1, 0.5)"},
          {"coefficientRestitution", 1, "a number in (0, 1]"},
          {"coefficientFriction", 1, "a number >= 0"},
          {"coefficientRollingFriction", 1, "a number >= 0"},
          {"thermalConductivity", 1, "a number > 0"},
          {"thermalCapacity", 1, "a number > 0"},
          {"youngsModulusOriginal", 1, "a number > 0"},
          {"latentHeat", 1, "a number > 0"},
          {"Tmelt", 1, "a number > 0"},
          {"emissivity", 1, "a number in [0, 1]"}},
         {"material name"});
  cmd::MaterialProperties p;
  p.loc = a.cmdLoc();
  if (const Token* t = a.pos(0)) {
    p.name = t->text;
    p.index = lookupMaterial(c, a, *t);
    if (p.index >= 0) {
      auto& given = c.materialProps[static_cast<std::size_t>(p.index)];
      if (given)
        c.error(a.at(*t), "material_properties for " + shown(p.name) + " given twice",
                "first given at " + given->str());
      else
        given = p.loc;
    }
  } else {
    needBefore(c, a, c.materials, "materials", "materials {NAME,...}");
  }
  for (const char* k : {"density", "youngsModulus", "poissonsRatio", "coefficientRestitution",
                        "coefficientFriction"})
    a.require(k);
  if (auto v = a.number("density", densityRange())) p.density = *v;
  if (auto v = a.number("youngsModulus", modulusRange())) p.youngsModulus = *v;
  if (auto v = a.number("poissonsRatio", openOpen(-1, 0.5))) p.poissonsRatio = *v;
  if (auto v = a.number("coefficientRestitution", openClosed(0, 1))) p.coefficientRestitution = *v;
  if (auto v = a.number("coefficientFriction", nonNegative())) p.coefficientFriction = *v;
  if (auto v = a.number("coefficientRollingFriction", nonNegative())) p.coefficientRollingFriction = *v;
  p.thermalConductivity = a.number("thermalConductivity", conductivityRange());
  p.thermalCapacity = a.number("thermalCapacity", specificHeatRange());
  p.youngsModulusOriginal = a.number("youngsModulusOriginal", modulusRange());
  p.latentHeat = a.number("latentHeat", latentHeatRange());
  p.Tmelt = a.number("Tmelt", temperatureRange());
  p.emissivity = a.number("emissivity", Range{0, 1, false, false, "in [0, 1]", {}});
  c.out.emplace_back(std::move(p));
}

void parseMaterialInteraction(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 2,
         {{"coefficientRestitution", 1, "a number in (0, 1]"},
          {"coefficientFriction", 1, "a number >= 0"},
          {"coefficientRollingFriction", 1, "a number >= 0"}},
         {"first material name", "second material name"});
  cmd::MaterialInteractionProperties p;
  p.loc = a.cmdLoc();
  const Token* ta = a.pos(0);
  const Token* tb = a.pos(1);
  if (ta) p.a = ta->text, p.indexA = lookupMaterial(c, a, *ta);
  if (tb) p.b = tb->text, p.indexB = lookupMaterial(c, a, *tb);
  if (!ta && !tb) needBefore(c, a, c.materials, "materials", "materials {NAME,...}");
  if (p.indexA >= 0 && p.indexB >= 0) {
    const auto key = std::minmax(p.indexA, p.indexB);
    if (auto it = c.interactions.find(key); it != c.interactions.end())
      c.error(a.at(*ta), "material_interaction_properties for " + shown(p.a) + " and " +
                             shown(p.b) + " given twice",
              "first given at " + it->second.str());
    else
      c.interactions.emplace(key, p.loc);
  }
  a.require("coefficientRestitution");
  a.require("coefficientFriction");
  if (auto v = a.number("coefficientRestitution", openClosed(0, 1))) p.coefficientRestitution = *v;
  if (auto v = a.number("coefficientFriction", nonNegative())) p.coefficientFriction = *v;
  p.coefficientRollingFriction = a.number("coefficientRollingFriction", nonNegative());
  c.out.emplace_back(std::move(p));
}

}  // namespace meltdem::io
