// particle_contact_model, wall_contact_model.
#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"

namespace meltdem::io {

namespace {

void parseContactModel(ParseContext& c, const CommandLine& cl, bool wall) {
  Args a(c, cl, 0,
         {{"normal", 1, "hertz|hooke"},
          {"tangential", 1, "history|no_history"},
          {"rolling_friction", 1, "off|cdt"},
          {"characteristic_velocity", 1, "a number > 0"}});
  cmd::ContactModel m;
  m.loc = a.cmdLoc();
  m.wall = wall;
  setupOnly(c, a);
  a.require("normal");
  a.require("tangential");
  const auto normal = a.choice("normal", {"hertz", "hooke"});
  if (normal) m.normal = *normal == 0 ? cmd::NormalModel::Hertz : cmd::NormalModel::Hooke;
  if (auto t = a.choice("tangential", {"history", "no_history"}))
    m.tangential = *t == 0 ? cmd::TangentialModel::History : cmd::TangentialModel::NoHistory;
  if (auto r = a.choice("rolling_friction", {"off", "cdt"}))
    m.rolling = *r == 0 ? cmd::RollingModel::Off : cmd::RollingModel::Cdt;
  if (normal && m.normal == cmd::NormalModel::Hertz)
    a.notApplicable("characteristic_velocity", "'normal hertz'",
                    "characteristic_velocity sets the stiffness of 'normal hooke' only");
  else if (auto v = a.number("characteristic_velocity", speedBound()))
    m.characteristicVelocity = *v;
  c.out.emplace_back(std::move(m));
}

}  // namespace

void parseParticleContactModel(ParseContext& c, const CommandLine& cl) { parseContactModel(c, cl, false); }
void parseWallContactModel(ParseContext& c, const CommandLine& cl) { parseContactModel(c, cl, true); }

}  // namespace meltdem::io
