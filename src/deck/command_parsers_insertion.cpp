// insertion mode rate_in_region|stream (particles charged during the run) and
// disable_command id ID.
#include <algorithm>
#include <cmath>
#include <limits>

#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {
constexpr std::int64_t kMaxInt = std::numeric_limits<std::int64_t>::max();
const char* const kFaces[] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};

// velocity constant (v) | uniform (v) (dv) | gaussian (v) (sigma)
void readVelocity(ParseContext& c, Args& a, cmd::RateInsertion& ins) {
  const auto vals = a.values("velocity");
  if (vals.empty()) return;
  const auto mode = a.choiceOf(*vals[0], "velocity", {"constant", "uniform", "gaussian"});
  if (!mode) return;
  static const char* const kUsage[] = {"velocity constant (vx,vy,vz)", "velocity uniform (vx,vy,vz) (dvx,dvy,dvz)",
                                       "velocity gaussian (vx,vy,vz) (sx,sy,sz)"};
  ins.velocityMode = *mode == 0 ? cmd::VelocityMode::Constant
                                : *mode == 1 ? cmd::VelocityMode::Uniform : cmd::VelocityMode::Gaussian;
  const std::size_t want = *mode == 0 ? 2 : 3;
  const std::string usage = kUsage[*mode];
  if (vals.size() < want) {
    c.error(a.at(*vals.back()), "missing vector after " + shown(vals.back()->text), "write '" + usage + "'");
    return;
  }
  for (std::size_t k = want; k < vals.size(); ++k) a.unexpected(*vals[k], "write '" + usage + "'");
  if (auto v = a.vec3Of(*vals[1], "velocity")) ins.velocity = *v;
  if (want == 3)
    if (auto dv = a.vec3Of(*vals[2], "velocity spread")) {
      if ((dv->array() < 0).any())
        c.error(a.at(*vals[2]), "the velocity spread must be >= 0 in every component", "write '" + usage + "'");
      else
        ins.velocitySpread = *dv;
    }
}
}  // namespace

void parseRateInsertion(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"mode", 1, "rate_in_region or stream"},
          {"id", 1, "a name"},
          {"region", 1, "a region id"},
          {"particle_distribution", 1, "a particle_distribution id"},
          {"mass_rate", 1, "a number > 0 (kg/s)"},
          {"particle_rate", 1, "a number > 0 (1/s)"},
          {"mass", 1, "a mass > 0 (kg, the total from start_time to end_time)"},
          {"particle_count", 1, "an integer >= 1 (the total from start_time to end_time)"},
          {"insert_every_time", 1, "a time > 0 (s)"},
          {"start_time", 1, "a time >= 0 (s)"},
          {"end_time", 1, "a time > 0 (s)"},
          {"check_overlap", 1, "yes|no"},
          {"insertion_attempts", 1, "an integer >= 1"},
          {"all_in", 1, "yes|no"},
          {"seed", 1, "an integer >= 0"},
          {"velocity", -1, "constant (vx,vy,vz), uniform (vx,vy,vz) (dvx,dvy,dvz) or gaussian (vx,vy,vz) (sx,sy,sz)"},
          {"set_particle_property_scalar", 2, "temperature VALUE"},
          {"insertion_face", 1, "xlo|xhi|ylo|yhi|zlo|zhi"},
          {"extrude_length", 1, "a length > 0 (m)"}});
  cmd::RateInsertion ins;
  ins.loc = a.cmdLoc();
  ins.startTime = -1;  // not given: from the time of the command
  needDomain(c, a);
  noteGridFixed(c, a);  // the set-up fixes the rank grid here: no processors after it
  for (const char* k : {"mode", "id", "region", "particle_distribution"}) a.require(k);
  if (auto m = a.choice("mode", {"rate_in_region", "stream"}))
    ins.mode = *m == 0 ? cmd::RateMode::RateInRegion : cmd::RateMode::Stream;
  const bool stream = ins.mode == cmd::RateMode::Stream;
  if (const Token* t = a.value("id"))
    if (auto n = a.nameOf(*t, "id")) {
      ins.id = *n;
      defineId(c, a, c.insertions, "insertion", *n, *t);
    }
  if (const Token* t = a.value("region")) {
    ins.region = t->text;
    lookupId(c, a, c.regions, "region", *t, "region id NAME type ...");
  }
  if (const Token* t = a.value("particle_distribution")) {
    ins.distribution = t->text;
    lookupId(c, a, c.distributions, "particle_distribution", *t,
             "particle_distribution id NAME templates {..} fractions {..}");
  }
  // One way to say the charge: a rate, or (Aspherix's spelling) a total over the interval.
  static const char* const kAmounts[] = {"mass_rate", "particle_rate", "mass", "particle_count"};
  std::vector<const Token*> given;
  for (const char* k : kAmounts)
    if (const Token* t = a.keyToken(k)) given.push_back(t);
  std::sort(given.begin(), given.end(), [](const Token* x, const Token* y) { return x->off < y->off; });
  if (given.size() > 1) {
    c.error(a.at(*given[1]), "give one of 'mass_rate', 'particle_rate', 'mass' and 'particle_count', not " +
                                 shown(given[0]->text) + " and " + shown(given[1]->text),
            "mass_rate is kg/s, particle_rate particles/s; mass (kg) and particle_count are totals from start_time to end_time");
  } else if (given.empty() && !a.mistyped("mass_rate") && !a.mistyped("particle_rate") && !a.mistyped("mass") &&
             !a.mistyped("particle_count")) {
    c.error(ins.loc, "insertion mode " + std::string(stream ? "stream" : "rate_in_region") +
                         " needs 'mass_rate KG_PER_S', 'particle_rate N_PER_S', 'mass KG' or 'particle_count N'",
            "e.g. mass_rate 0.5, or mass 2 with end_time");
  }
  if (auto r = a.number("mass_rate", positiveMass("kg/s"))) ins.massRate = true, ins.rate = *r;
  if (auto r = a.number("particle_rate", positive())) ins.massRate = false, ins.rate = *r;
  if (auto m = a.number("mass", positiveMass("kg"))) ins.massRate = true, ins.total = *m;
  if (auto n = a.integer("particle_count", 1, kMaxInt)) ins.massRate = false, ins.total = static_cast<double>(*n);
  for (const char* k : {"mass", "particle_count"})
    if (const Token* t = a.keyToken(k); t && !a.has("end_time") && !a.mistyped("end_time"))
      c.error(a.at(*t), std::string("'") + k + "' is the total charged from start_time to end_time, but no end_time is given",
              std::string("add 'end_time T', or give a rate (") + (k[0] == 'm' ? "mass_rate KG_PER_S" : "particle_rate N_PER_S") +
                  ") instead");
  if (auto v = a.number("insert_every_time", positive())) ins.everyTime = *v;
  if (auto v = a.number("start_time", nonNegative())) ins.startTime = *v;
  if (auto v = a.number("end_time", positive())) {
    ins.endTime = *v;
    if (ins.startTime >= 0 && *v <= ins.startTime)
      c.error(a.at(*a.value("end_time")), "end_time " + shown(a.value("end_time")->text) + " is not after start_time",
              "end_time must be later than start_time");
  }
  if (auto v = a.yesNo("check_overlap")) ins.checkOverlap = *v;
  if (auto v = a.integer("insertion_attempts", 1, 1'000'000'000)) ins.attempts = *v;
  if (auto v = a.yesNo("all_in")) ins.allIn = *v;
  if (auto s = a.integer("seed", 0, kMaxInt)) ins.seed = static_cast<std::uint64_t>(*s);
  readVelocity(c, a, ins);
  const auto prop = a.values("set_particle_property_scalar");
  if (prop.size() == 2) {
    if (a.choiceOf(*prop[0], "set_particle_property_scalar", {"temperature"})) {
      if (!c.heat)
        c.error(a.at(*a.keyToken("set_particle_property_scalar")),
                "set_particle_property_scalar temperature needs enable_heat_transfer before this insertion",
                "move enable_heat_transfer above this line, or drop the temperature");
      else if (auto T = a.numberOf(*prop[1], "temperature", temperatureRange()))
        ins.temperature = *T;
    }
  }
  if (stream) {
    a.require("insertion_face");
    if (auto f = a.choice("insertion_face", {kFaces[0], kFaces[1], kFaces[2], kFaces[3], kFaces[4], kFaces[5]})) {
      ins.faceAxis = static_cast<cmd::Axis>(*f / 2);
      ins.faceSide = *f % 2 == 0 ? -1 : +1;
      // The stream enters through the face: its velocity must point into the region.
      const double inward = -ins.faceSide * ins.velocity[static_cast<int>(ins.faceAxis)];
      if (!(inward > 0))
        c.error(a.at(*a.value("insertion_face")),
                "insertion mode stream through " + std::string(kFaces[*f]) + " needs a velocity pointing into the region",
                std::string("give 'velocity constant (..)' with a ") + (ins.faceSide > 0 ? "negative " : "positive ") +
                    "xyz"[static_cast<int>(ins.faceAxis)] + " component");
    }
    if (auto v = a.number("extrude_length", positive())) ins.extrudeLength = *v;
  } else {
    for (const char* k : {"insertion_face", "extrude_length"})
      if (a.has(k)) a.notApplicable(k, "insertion mode rate_in_region", "it belongs to insertion mode stream");
  }
  c.out.emplace_back(std::move(ins));
}

void parseDisableCommand(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0, {{"id", 1, "the id of an insertion"}});
  cmd::DisableCommand d;
  d.loc = a.cmdLoc();
  a.require("id");
  if (const Token* t = a.value("id")) {
    d.id = t->text;
    lookupId(c, a, c.insertions, "insertion", *t, "insertion mode rate_in_region id NAME ...");
  }
  c.out.emplace_back(std::move(d));
}

}  // namespace meltdem::io
