// enable_gravity, write_to_terminal_timestep, status_style, simulate.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "config/thermo_columns.hpp"
#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {
// The names of config/thermo_columns.hpp, as the suggestion helpers take them.
std::vector<std::string> namesOf(const cmd::ThermoColumnInfo* begin, const cmd::ThermoColumnInfo* end) {
  std::vector<std::string> out;
  for (const auto* c = begin; c != end; ++c) out.emplace_back(c->name);
  return out;
}
const std::vector<std::string> kStatusColumns = namesOf(std::begin(cmd::kRunColumns), std::end(cmd::kRunColumns));
const std::vector<std::string> kHeatMembers = namesOf(std::begin(cmd::kHeatColumns), std::end(cmd::kHeatColumns));
const std::vector<std::string> kInsertionMembers =
    namesOf(std::begin(cmd::kInsertionColumns), std::end(cmd::kInsertionColumns));
const std::vector<std::string> kMeshMembers = namesOf(std::begin(cmd::kMeshLoadColumns), std::end(cmd::kMeshLoadColumns));
constexpr std::int64_t kMaxSteps = 1'000'000'000'000;  // 1e12
}  // namespace

void parseEnableGravity(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0, {{"direction", 1, "(x,y,z), non-zero"}, {"magnitude", 1, "a number >= 0"}});
  cmd::EnableGravity g;
  g.loc = a.cmdLoc();
  if (auto d = a.vec3("direction")) {
    const double n = d->norm();
    if (!(n > 0) || !std::isfinite(n))
      c.error(a.at(*a.value("direction")), "gravity 'direction' must be a non-zero vector",
              "e.g. direction (0,0,-1)");
    else
      g.direction = *d / n;
  }
  if (auto m = a.number("magnitude", nonNegative())) g.magnitude = *m;
  c.out.emplace_back(std::move(g));
}

void parseWriteToTerminalTimestep(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 1, {}, {"interval DT_LOG"});
  cmd::WriteToTerminalTimestep w;
  w.loc = a.cmdLoc();
  if (const Token* t = a.pos(0))
    if (auto v = a.numberOf(*t, "write_to_terminal_timestep", positive())) w.interval = *v;
  c.out.emplace_back(std::move(w));
}

void parseStatusStyle(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 1, {}, {"the list of columns {time,step,...}, or all"});
  cmd::StatusStyle s;
  s.loc = a.cmdLoc();
  const Token* t = a.pos(0);
  if (t && t->kind == TokKind::Word && t->text == cmd::kAllColumns) {
    s.columns.emplace_back(cmd::kAllColumns);
    c.out.emplace_back(std::move(s));
    return;
  }
  const auto* items = t ? a.listOf(*t, "status_style") : nullptr;
  for (std::size_t i = 0; items && i < items->size(); ++i) {
    const Token::Item& it = (*items)[i];
    const std::string& name = it.text;
    bool ok = name == cmd::kAllColumns;
    for (const auto& col : kStatusColumns) ok = ok || col == name;
    if (!ok && name.rfind("id_", 0) == 0) {
      const std::size_t dot = name.rfind('.');
      if (dot == std::string::npos || dot <= 3) {
        c.error(a.at(it), "module value " + shown(name) + " needs the form id_ID.member",
                "e.g. id_heat.molten_mass");
        continue;
      }
      const std::string id = name.substr(3, dot - 3), member = name.substr(dot + 1);
      if (c.insertions.find(id) >= 0) {
        if (std::find(kInsertionMembers.begin(), kInsertionMembers.end(), member) == kInsertionMembers.end()) {
          c.error(SourceLoc{a.at(it).file, a.at(it).line, a.at(it).col + static_cast<int>(dot) + 1},
                  "unknown member " + shown(member) + " of insertion " + shown(id), "members are: " + joinNames(kInsertionMembers));
          continue;
        }
        s.columns.push_back(name);
        continue;
      }
      // A mesh's load: id_MESH.force_x ... torque_z (ContactModule offers them).
      if (c.heatIds.find(id) < 0 && c.walls.find(id) >= 0) {
        if (std::find(kMeshMembers.begin(), kMeshMembers.end(), member) == kMeshMembers.end()) {
          std::string hint = didYouMean(member, kMeshMembers);
          if (hint.empty()) hint = "members are: " + joinNames(kMeshMembers);
          c.error(SourceLoc{a.at(it).file, a.at(it).line, a.at(it).col + static_cast<int>(dot) + 1},
                  "unknown member " + shown(member) + " of mesh " + shown(id), hint);
          continue;
        }
        s.columns.push_back(name);
        continue;
      }
      if (c.heatIds.find(id) < 0) {
        std::string hint = didYouMean(id, c.heatIds.names);
        if (hint.empty())
          hint = c.heatIds.names.empty() ? "no enable_heat_transfer precedes this line"
                                         : "ids defined so far: " + joinNames(c.heatIds.names);
        c.error(a.at(it), "unknown module id " + shown(id) + " in " + shown(name), hint);
        continue;
      }
      bool memberOk = false;
      for (const auto& m : kHeatMembers) memberOk = memberOk || m == member;
      if (!memberOk) {
        std::string hint = didYouMean(member, kHeatMembers);
        if (hint.empty()) hint = "members are: " + joinNames(kHeatMembers);
        c.error(SourceLoc{a.at(it).file, a.at(it).line, a.at(it).col + static_cast<int>(dot) + 1},
                "unknown member " + shown(member) + " of module " + shown(id), hint);
        continue;
      }
      ok = true;
    } else if (!ok) {
      std::string hint = didYouMean(name, kStatusColumns);
      if (hint.empty()) hint = "columns are: " + joinNames(kStatusColumns) + ", id_ID.member, or all";
      c.error(a.at(it), "unknown status column " + shown(name), hint);
      continue;
    }
    s.columns.push_back(name);
  }
  c.out.emplace_back(std::move(s));
}

void parseSimulate(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0, {{"time", 1, "a number > 0"}, {"time_steps", 1, "an integer >= 1"}});
  cmd::Simulate s;
  s.loc = a.cmdLoc();
  needDomain(c, a);
  noteGridFixed(c, a);
  if (a.has("time") && a.has("time_steps")) {
    const Token* second = a.keyToken("time")->off > a.keyToken("time_steps")->off
                              ? a.keyToken("time") : a.keyToken("time_steps");
    c.error(a.at(*second), "simulate takes either 'time' or 'time_steps', not both");
  } else if (!a.has("time") && !a.has("time_steps")) {
    c.error(s.loc, "simulate needs 'time T' or 'time_steps N'", "e.g. simulate time 0.5");
  }
  s.time = a.number("time", positive());
  s.timeSteps = a.integer("time_steps", 1, kMaxSteps);
  if (!c.timestepSeen && c.once("need:simulation_timestep"))
    c.error(s.loc, "simulate before any simulation_timestep",
            "add 'simulation_timestep DT' above the first simulate");
  if (!c.firstSimulate) {
    // The particles exist from here on, so every material must be fully described.
    for (std::size_t i = 0; i < c.materialNames.size(); ++i)
      if (!c.materialProps[i])
        c.error(s.loc, "material '" + c.materialNames[i] + "' has no material_properties before the first simulate",
                "add 'material_properties " + c.materialNames[i] + " density ... youngsModulus ...'");
    c.firstSimulate = s.loc;
  }
  c.out.emplace_back(std::move(s));
}

}  // namespace meltdem::io
