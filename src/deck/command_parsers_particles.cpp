// particle_template, particle_distribution, insertion, create_particle, read_particles.
#include <cmath>
#include <limits>
#include <unordered_set>

#include "core/content_hash.hpp"
#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/deck_files.hpp"
#include "deck/expr.hpp"
#include "deck/particle_csv.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {
constexpr std::int64_t kMaxCount = 1'000'000'000'000;  // 1e12: far beyond any real run
constexpr std::int64_t kMaxInt = std::numeric_limits<std::int64_t>::max();

int templateIndex(ParseContext& c, Args& a, const Token& t) {
  return lookupId(c, a, c.templates, "particle_template", t,
                  "particle_template id NAME material M radius R");
}
}  // namespace

void parseParticleTemplate(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0, {{"id", 1, "a name"}, {"material", 1, "a material name"}, {"radius", 1, "a number > 0"}});
  cmd::ParticleTemplate p;
  p.loc = a.cmdLoc();
  for (const char* k : {"id", "material", "radius"}) a.require(k);
  if (const Token* t = a.value("id"))
    if (auto n = a.nameOf(*t, "id")) {
      p.name = *n;
      defineId(c, a, c.templates, "particle_template", p.name, *t);
    }
  if (const Token* t = a.value("material")) {
    p.material = t->text;
    p.materialIndex = lookupMaterial(c, a, *t);
  } else if (!a.has("material")) {
    needBefore(c, a, c.materials, "materials", "materials {NAME,...}");
  }
  if (auto r = a.number("radius", positiveLength())) p.radius = *r;
  c.out.emplace_back(std::move(p));
}

void parseParticleDistribution(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"id", 1, "a name"},
          {"templates", 1, "a list {t1,t2,...}"},
          {"fractions", 1, "a list {f1,f2,...}"},
          {"mode", 1, "massbased|numberbased"}});
  cmd::ParticleDistribution d;
  d.loc = a.cmdLoc();
  for (const char* k : {"id", "templates", "fractions"}) a.require(k);
  if (const Token* t = a.value("id"))
    if (auto n = a.nameOf(*t, "id")) {
      d.name = *n;
      defineId(c, a, c.distributions, "particle_distribution", d.name, *t);
    }
  bool templatesOk = false, fractionsOk = false;
  if (const Token* t = a.value("templates"))
    if (const auto* items = a.listOf(*t, "templates")) {
      templatesOk = true;
      std::unordered_set<std::string> seen;
      for (const auto& it : *items) {
        Token w;
        w.text = it.text;
        w.off = it.off;
        if (!seen.insert(it.text).second) {
          c.error(a.at(it), "template " + shown(it.text) + " is listed twice", "list each template once");
          templatesOk = false;
        }
        const int idx = templateIndex(c, a, w);
        templatesOk = templatesOk && idx >= 0;
        d.templates.push_back(it.text);
        d.templateIndices.push_back(idx);
      }
    }
  if (const Token* t = a.value("fractions"))
    if (const auto* items = a.listOf(*t, "fractions")) {
      fractionsOk = true;
      for (const auto& it : *items) {
        auto f = a.numberOf(it.text, a.at(it), "fractions", positive());
        fractionsOk = fractionsOk && f.has_value();
        d.fractions.push_back(f.value_or(0));
      }
    }
  if (templatesOk && fractionsOk) {
    const Token& ft = *a.value("fractions");
    if (d.fractions.size() != d.templates.size()) {
      c.error(a.at(ft), "'fractions' has " + std::to_string(d.fractions.size()) +
                            " entries but 'templates' has " + std::to_string(d.templates.size()),
              "give one fraction per template");
    } else {
      double sum = 0;
      for (double f : d.fractions) sum += f;
      if (std::fabs(sum - 1.0) > 1e-6)
        c.error(a.at(ft), "'fractions' must sum to 1, got " + formatNumber(sum),
                "the fractions are shares of the whole distribution");
    }
  }
  if (auto m = a.choice("mode", {"massbased", "numberbased"})) d.massBased = *m == 0;
  c.out.emplace_back(std::move(d));
}

void parseInsertion(ParseContext& c, const CommandLine& cl) {
  // The modes that charge particles during the run have their own keywords.
  for (std::size_t k = 1; k + 1 < cl.tokens.size(); ++k)
    if (cl.tokens[k].text == "mode" && (cl.tokens[k + 1].text == "rate_in_region" || cl.tokens[k + 1].text == "stream"))
      return parseRateInsertion(c, cl);
  Args a(c, cl, 0,
         {{"mode", 1, "pack, rate_in_region or stream"},
          {"region", 1, "a region id"},
          {"particle_distribution", 1, "a particle_distribution id"},
          {"target_particle_count", 1, "an integer >= 1"},
          {"seed", 1, "an integer >= 0"},
          {"velocity", -1, "constant (vx,vy,vz) or uniform (vx,vy,vz) (dvx,dvy,dvz)"}});
  cmd::Insertion ins;
  ins.loc = a.cmdLoc();
  needDomain(c, a);
  noteParticles(c, a);
  for (const char* k : {"mode", "region", "particle_distribution", "target_particle_count"}) a.require(k);
  a.choice("mode", {"pack", "rate_in_region", "stream"});
  if (const Token* t = a.value("region")) {
    ins.region = t->text;
    lookupId(c, a, c.regions, "region", *t, "region id NAME type ...");
  }
  if (const Token* t = a.value("particle_distribution")) {
    ins.distribution = t->text;
    lookupId(c, a, c.distributions, "particle_distribution", *t,
             "particle_distribution id NAME templates {..} fractions {..}");
  }
  if (auto n = a.integer("target_particle_count", 1, kMaxCount)) ins.targetCount = *n;
  if (auto s = a.integer("seed", 0, kMaxInt)) ins.seed = static_cast<std::uint64_t>(*s);
  const auto vals = a.values("velocity");
  if (!vals.empty()) {
    const auto mode = a.choiceOf(*vals[0], "velocity", {"constant", "uniform"});
    if (mode) {
      ins.velocityMode = *mode == 0 ? cmd::VelocityMode::Constant : cmd::VelocityMode::Uniform;
      const std::size_t want = *mode == 0 ? 2 : 3;
      const std::string usage = *mode == 0 ? "velocity constant (vx,vy,vz)"
                                           : "velocity uniform (vx,vy,vz) (dvx,dvy,dvz)";
      if (vals.size() < want) {
        c.error(a.at(*vals.back()), "missing vector after " + shown(vals.back()->text), "write '" + usage + "'");
      } else {
        for (std::size_t k = want; k < vals.size(); ++k) a.unexpected(*vals[k], "write '" + usage + "'");
        if (auto v = a.vec3Of(*vals[1], "velocity", speedRange())) ins.velocity = *v;
        if (want == 3)
          if (auto dv = a.vec3Of(*vals[2], "velocity spread", speedRange())) {
            if ((dv->array() < 0).any())
              c.error(a.at(*vals[2]), "'velocity uniform' spread must be >= 0 in every component");
            else
              ins.velocitySpread = *dv;
          }
      }
    }
  }
  c.out.emplace_back(std::move(ins));
}

void parseCreateParticle(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"template", 1, "a particle_template id"},
          {"position", 1, "(x,y,z)"},
          {"velocity", 1, "(vx,vy,vz)"},
          {"angular_velocity", 1, "(wx,wy,wz)"},
          {"fixed", 1, "yes|no"}});
  cmd::CreateParticle p;
  p.loc = a.cmdLoc();
  needDomain(c, a);
  a.require("template");
  a.require("position");
  noteParticles(c, a);
  if (const Token* t = a.value("template")) {
    p.templateName = t->text;
    p.templateIndex = templateIndex(c, a, *t);
  }
  if (auto v = a.vec3("position", lengthRange())) p.position = *v;
  if (auto v = a.vec3("velocity", speedRange())) p.velocity = *v;
  if (auto v = a.vec3("angular_velocity", angularSpeedRange())) p.angularVelocity = *v;
  if (auto f = a.yesNo("fixed")) p.fixed = *f;
  c.out.emplace_back(std::move(p));
}

void parseReadParticles(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0, {{"file", 1, "a CSV file name"}, {"template", 1, "a particle_template id"}});
  cmd::ReadParticles r;
  r.loc = a.cmdLoc();
  needDomain(c, a);
  noteParticles(c, a);
  a.require("file");
  a.require("template");
  if (const Token* t = a.value("template")) {
    r.templateName = t->text;
    r.templateIndex = templateIndex(c, a, *t);
  }
  if (const Token* t = a.value("file"))
    if (auto name = a.nameOf(*t, "file")) {
      r.file = resolvePath(a.baseDir(), *name);
      std::string text, why;
      if (!c.readParticleFiles)
        r.deferred = true;
      else if (!readWholeFile(r.file, text, why))
        c.error(a.at(*t), "cannot read particle file " + shown(r.file) + ": " + why,
                "paths are relative to the folder of the deck file");
      else {
        if (c.files) noteSourceFile(*c.files, r.file, contentHash(text));
        r.rows = parseParticleCsv(text, r.file, c.diags);
      }
    }
  c.out.emplace_back(std::move(r));
}

}  // namespace meltdem::io
