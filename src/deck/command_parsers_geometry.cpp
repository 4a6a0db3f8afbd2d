// region, primitive_wall, mesh. region and primitive_wall: the type keyword decides which other keywords apply, so the
// keywords are collected first and checked against the type afterwards.
#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/deck_files.hpp"
#include "deck/expr.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

void parseRegion(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"id", 1, "a name"},
          {"type", 1, "block|sphere|cylinder"},
          {"low", 1, "(x,y,z) for a block, a number for a cylinder"},
          {"high", 1, "(x,y,z) for a block, a number for a cylinder"},
          {"center", 1, "(x,y,z) for a sphere, (a,b) for a cylinder"},
          {"radius", 1, "a number > 0"},
          {"axis", 1, "x|y|z"}});
  cmd::Region r;
  r.loc = a.cmdLoc();
  needDomain(c, a);
  a.require("id");
  a.require("type");
  if (const Token* t = a.value("id"))
    if (auto n = a.nameOf(*t, "id")) {
      r.name = *n;
      defineId(c, a, c.regions, "region", r.name, *t);
    }
  const auto type = a.choice("type", {"block", "sphere", "cylinder"});
  if (!type) {
    c.out.emplace_back(std::move(r));
    return;  // which keywords apply is unknown: checking them would only guess
  }
  r.type = static_cast<cmd::RegionType>(*type);
  switch (r.type) {
    case cmd::RegionType::Block: {
      for (const char* k : {"center", "radius", "axis"})
        a.notApplicable(k, "region type block", "a block takes: low (x,y,z) high (x,y,z)");
      a.require("low");
      a.require("high");
      const auto lo = a.vec3("low", lengthRange()), hi = a.vec3("high", lengthRange());
      if (lo) r.low = *lo;
      if (hi) r.high = *hi;
      if (lo && hi && !((r.high.array() > r.low.array()).all()))
        c.error(a.at(*a.value("high")), "region 'high' must exceed 'low' on every axis");
      break;
    }
    case cmd::RegionType::Sphere: {
      for (const char* k : {"low", "high", "axis"})
        a.notApplicable(k, "region type sphere", "a sphere takes: center (x,y,z) radius R");
      a.require("center");
      a.require("radius");
      if (auto v = a.vec3("center", lengthRange())) r.center = *v;
      if (auto v = a.number("radius", positiveLength())) r.radius = *v;
      break;
    }
    case cmd::RegionType::Cylinder: {
      a.require("axis");
      a.require("center");
      a.require("radius");
      if (auto ax = axisValue(a, "axis")) r.axis = *ax;
      if (auto v = a.vec2("center")) r.axisCenterA = (*v)[0], r.axisCenterB = (*v)[1];
      if (auto v = a.number("radius", positiveLength())) r.radius = *v;
      r.axisLow = a.number("low", lengthRange());
      r.axisHigh = a.number("high", lengthRange());
      if (r.axisLow && r.axisHigh && !(*r.axisHigh > *r.axisLow))
        c.error(a.at(*a.value("high")), "cylinder 'high' " + formatNumber(*r.axisHigh) +
                                            " must exceed 'low' " + formatNumber(*r.axisLow));
      break;
    }
  }
  c.out.emplace_back(std::move(r));
}

void parsePrimitiveWall(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"id", 1, "a name"},
          {"material", 1, "a material name"},
          {"type", 1, "plane|cylinder"},
          {"normal_axis", 1, "x|y|z"},
          {"offset", 1, "a number"},
          {"direction", 1, "+|-"},
          {"axis", 1, "x|y|z"},
          {"center", 1, "(a,b)"},
          {"radius", 1, "a number > 0"},
          {"temperature", 1, "a number > 0"}});
  cmd::PrimitiveWall w;
  w.loc = a.cmdLoc();
  needDomain(c, a);
  for (const char* k : {"id", "material", "type"}) a.require(k);
  if (const Token* t = a.value("id"))
    if (auto n = a.nameOf(*t, "id")) {
      w.name = *n;
      defineId(c, a, c.walls, "primitive_wall", w.name, *t);
    }
  if (const Token* t = a.value("material")) {
    w.material = t->text;
    w.materialIndex = lookupMaterial(c, a, *t);
  } else if (!a.has("material")) {
    needBefore(c, a, c.materials, "materials", "materials {NAME,...}");
  }
  w.temperature = a.number("temperature", temperatureRange());
  const auto type = a.choice("type", {"plane", "cylinder"});
  if (!type) {
    c.out.emplace_back(std::move(w));
    return;
  }
  w.type = static_cast<cmd::WallType>(*type);
  if (w.type == cmd::WallType::Plane) {
    for (const char* k : {"axis", "center", "radius"})
      a.notApplicable(k, "primitive_wall type plane",
                      "a plane takes: normal_axis x|y|z offset O [direction +|-]");
    a.require("normal_axis");
    a.require("offset");
    if (auto ax = axisValue(a, "normal_axis")) w.axis = *ax;
    if (auto v = a.number("offset", lengthRange())) w.offset = *v;
    if (auto d = a.choice("direction", {"+", "-"})) w.direction = *d == 0 ? +1 : -1;
  } else {
    for (const char* k : {"normal_axis", "offset", "direction"})
      a.notApplicable(k, "primitive_wall type cylinder",
                      "a cylinder takes: axis x|y|z center (a,b) radius R");
    a.require("axis");
    a.require("center");
    a.require("radius");
    if (auto ax = axisValue(a, "axis")) w.axis = *ax;
    if (auto v = a.vec2("center")) w.centerA = (*v)[0], w.centerB = (*v)[1];
    if (auto v = a.number("radius", positiveLength())) w.radius = *v;
  }
  c.out.emplace_back(std::move(w));
}

// mesh id NAME file F.stl material M [scale S] [translate (x,y,z)]
//      [rotate axis (ax,ay,az) angle DEG] [temperature T]
// The file is only checked to be readable here; its contents are read where the wall is
// built, so every rank holds the whole mesh.
void parseMeshWall(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"id", 1, "a name"},
          {"file", 1, "an STL file name"},
          {"material", 1, "a material name"},
          {"scale", 1, "a number > 0"},
          {"translate", 1, "(x,y,z)"},
          {"rotate", 4, "axis (ax,ay,az) angle DEG"},
          {"temperature", 1, "a number > 0"}});
  cmd::MeshWall w;
  w.loc = a.cmdLoc();
  needDomain(c, a);
  for (const char* k : {"id", "file", "material"}) a.require(k);
  if (const Token* t = a.value("id"))
    if (auto n = a.nameOf(*t, "id")) {
      w.name = *n;
      // The id names the dumps' mesh_ID.xdmf: a '/' would put it in another folder.
      if (n->find_first_of("/\\") != std::string::npos || *n == "." || *n == "..")
        c.error(a.at(*t), "mesh id " + shown(*n) + " holds a '/' or is a folder name",
                "the id names the file mesh_ID.xdmf of the dumps: use letters, digits, '_' or '-'");
      defineId(c, a, c.walls, "mesh", w.name, *t);
    }
  if (const Token* t = a.value("file"))
    if (auto name = a.nameOf(*t, "file")) {
      w.file = resolvePath(a.baseDir(), *name);
      std::string text, why;
      if (!readWholeFile(w.file, text, why))
        c.error(a.at(*t), "cannot read mesh file " + shown(w.file) + ": " + why,
                "paths are relative to the folder of the deck file");
    }
  if (const Token* t = a.value("material")) {
    w.material = t->text;
    w.materialIndex = lookupMaterial(c, a, *t);
  } else if (!a.has("material")) {
    needBefore(c, a, c.materials, "materials", "materials {NAME,...}");
  }
  if (auto v = a.number("scale", positive())) w.scale = *v;
  if (auto v = a.vec3("translate", lengthRange())) w.translate = *v;
  const auto rot = a.values("rotate");
  if (rot.size() == 4) {
    if (rot[0]->text != "axis") a.unexpected(*rot[0], "'rotate' takes: axis (ax,ay,az) angle DEG");
    else if (auto ax = a.vec3Of(*rot[1], "rotation axis")) {
      if (ax->norm() > 0) w.rotationAxis = *ax;
      else c.error(a.at(*rot[1]), "the rotation axis must not be zero");
    }
    if (rot[2]->text != "angle") a.unexpected(*rot[2], "'rotate' takes: axis (ax,ay,az) angle DEG");
    else if (auto deg = a.numberOf(*rot[3], "rotation angle", anyNumber())) w.rotationDegrees = *deg;
  }
  w.temperature = a.number("temperature", temperatureRange());
  c.out.emplace_back(std::move(w));
}

// mesh_module motion id ID mesh MESH [velocity (vx,vy,vz)]
//      [angular_velocity W axis (ax,ay,az) [point (px,py,pz)]] [start_time T]
void parseMeshModule(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 1,
         {{"id", 1, "a name"},
          {"mesh", 1, "a mesh id"},
          {"velocity", 1, "(vx,vy,vz) in m/s"},
          {"angular_velocity", 1, "a number (rad/s)"},
          {"axis", 1, "(ax,ay,az)"},
          {"point", 1, "(px,py,pz) on the rotation axis"},
          {"start_time", 1, "a time >= 0 (s)"}},
         {"'motion'"});
  cmd::MeshMotion m;
  m.loc = a.cmdLoc();
  if (const Token* t = a.pos(0); t && t->text != "motion") {
    c.error(a.at(*t), "mesh_module " + shown(t->text) + " is not supported",
            t->text == "heattransfer" ? "hold a mesh at a temperature with 'mesh ... temperature T'"
                                      : "write 'mesh_module motion id ID mesh MESH velocity (vx,vy,vz) ...'");
    return;
  }
  for (const char* k : {"id", "mesh"}) a.require(k);
  if (const Token* t = a.value("id"))
    if (auto n = a.nameOf(*t, "id")) m.name = *n;
  if (const Token* t = a.value("mesh")) {
    m.mesh = t->text;
    lookupId(c, a, c.walls, "mesh", *t, "mesh id NAME file F.stl material M");
  }
  if (auto v = a.vec3("velocity", speedRange())) m.velocity = *v;
  if (auto w = a.number("angular_velocity", angularSpeedRange())) m.angularVelocity = *w;
  if (auto ax = a.vec3("axis")) {
    if (ax->norm() > 0) m.axis = ax->normalized();
    else c.error(a.at(*a.value("axis")), "the rotation axis must not be zero", "e.g. axis (0,0,1)");
  }
  if (auto p = a.vec3("point", lengthRange())) m.point = *p;
  if (auto t0 = a.number("start_time", nonNegative())) m.startTime = *t0;
  if (a.has("angular_velocity") && !a.has("axis") && !a.mistyped("axis"))
    c.error(a.at(*a.keyToken("angular_velocity")), "a rotation needs its axis",
            "add 'axis (ax,ay,az)' and 'point (px,py,pz)' (a point on the axis, default the origin)");
  for (const char* k : {"axis", "point"})
    if (a.has(k) && !a.has("angular_velocity") && !a.mistyped("angular_velocity"))
      c.error(a.at(*a.keyToken(k)), std::string("'") + k + "' belongs to a rotation",
              std::string("add 'angular_velocity W' (rad/s), or remove '") + k + "'");
  if (!a.has("velocity") && !a.has("angular_velocity") && !a.mistyped("velocity") && !a.mistyped("angular_velocity"))
    c.error(m.loc, "mesh_module motion needs a 'velocity (vx,vy,vz)' or an 'angular_velocity W axis (ax,ay,az)'",
            "e.g. mesh_module motion id belt mesh floor velocity (0.1,0,0)");
  c.out.emplace_back(std::move(m));
}

}  // namespace meltdem::io
