// A rotating drum (a closed cylinder of triangles about y, turning with mesh_module motion):
// bit-identical on every rank count (the run on all ranks of this mpirun against rank 0
// alone), and a checkpoint written mid-rotation resumes to the same bits as the run that
// wrote it, on this rank count and on one rank. The pose is a function of the restored time
// and the triangle candidates are re-derived on load, so nothing of the motion is stored.
// Not asserted: the run with the checkpoint against one straight simulate. Any second
// simulate (or a resume) rebuilds the neighbour list out of schedule, and the list orders
// each particle's partners by their bins at the build; in a bed that keeps flowing a
// particle has changed bins since the last scheduled build, so its force sum is reordered
// (last-bit differences, seen with the mesh and without it). The numbers are printed.
// A bed resting in a fixed box mesh: the force the mesh reports (id_box.force_z, summed in
// particle-id order) is the bed's weight, and the same bits on every rank count.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "files/checkpoint.hpp"
#include "support/checksum_log.hpp"
#include "support/deck_runner.hpp"
#include "walls/stl_file.hpp"

using namespace meltdem;
namespace fs = std::filesystem;

namespace {
constexpr double kDrumR = 0.015, kHalfLen = 0.005;

std::string tempDir(const std::string& name) {
  int pid = static_cast<int>(::getpid());
  MPI_Bcast(&pid, 1, MPI_INT, 0, MPI_COMM_WORLD);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const fs::path d = fs::temp_directory_path() / ("meltdem_drum_" + name + "_" + std::to_string(pid) + "_" + std::to_string(size));
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) fs::create_directories(d);
  MPI_Barrier(MPI_COMM_WORLD);
  return d.string();
}

// A closed cylinder about y: n segments around, two end discs as fans.
TriangleMesh drumMesh(int n) {
  TriangleMesh m;
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      m.vertices.push_back(Vec3(kDrumR * std::cos(a), s ? kHalfLen : -kHalfLen, kDrumR * std::sin(a)));
    }
  m.vertices.push_back(Vec3(0, -kHalfLen, 0));
  m.vertices.push_back(Vec3(0, kHalfLen, 0));
  const int c0 = 2 * n, c1 = 2 * n + 1;
  for (int k = 0; k < n; ++k) {
    const int a = k, b = (k + 1) % n;
    m.triangles.push_back({a, b, n + b});
    m.triangles.push_back({a, n + b, n + a});
    m.triangles.push_back({c0, b, a});
    m.triangles.push_back({c1, n + a, n + b});
  }
  return m;
}

std::string drumDeck(const std::string& stl, const std::string& tail) {
  return "simulation_domain low (-0.016,-0.006,-0.016) high (0.016,0.006,0.016)\n"
         "materials {glass}\n"
         "material_properties glass density 2500 youngsModulus 5e6 poissonsRatio 0.25 "
         "coefficientRestitution 0.5 coefficientFriction 0.5\n"
         "particle_contact_model normal hertz tangential history\n"
         "wall_contact_model normal hertz tangential history\n"
         "mesh id drum file " + stl + " material glass\n"
         "mesh_module motion id spin mesh drum angular_velocity 3 axis (0,1,0) point (0,0,0)\n"
         "particle_template id bead material glass radius 0.001\n"
         "particle_distribution id beads templates {bead} fractions {1}\n"
         "region id fill type block low (-0.009,-0.004,-0.009) high (0.009,0.004,0.009)\n"
         "insertion mode pack region fill particle_distribution beads target_particle_count 150 seed 5\n"
         "enable_gravity direction (0,0,-1) magnitude 9.81\n"
         "simulation_timestep 1e-5\n" + tail;
}

std::unique_ptr<Simulation> resumeFrom(const std::string& cp, MPI_Comm comm, std::int64_t steps, const std::string& out) {
  const io::CheckpointInfo info = io::inspectCheckpoint(cp);
  io::Deck deck = io::parseDeckString(info.deck, cp + ":deck", "", {});
  RunOptions opts;
  opts.quiet = true;
  opts.writeFiles = true;
  opts.outDir = out;
  opts.resumeFrom = cp;
  opts.resumeSteps = steps;
  auto sim = std::make_unique<Simulation>(comm, std::move(deck), opts);
  sim->run();
  testsupport::logChecksum(*sim, comm, info.deck);
  return sim;
}

// The last row of thermo.csv as column -> text.
std::map<std::string, std::string> lastRow(const std::string& dir) {
  std::ifstream f(dir + "/thermo.csv");
  std::string header, line, last;
  std::getline(f, header);
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  std::map<std::string, std::string> out;
  std::stringstream h(header), v(last);
  std::string a, b;
  while (std::getline(h, a, ',') && std::getline(v, b, ',')) out[a] = b;
  return out;
}
}  // namespace

TEST(MeshDrum, RotatingDrumSameOnEveryRankCountAndRestartsBitForBit) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string dir = tempDir("spin");
  const std::string stl = dir + "/drum.stl", cp = dir + "/cp.h5";
  if (rank == 0) writeStlBinary(stl, drumMesh(48));
  MPI_Barrier(MPI_COMM_WORLD);
  // 0.16 s: the bed falls to the bottom and is dragged up the rising side (0.48 rad).
  const std::string straightDeck = drumDeck(stl, "simulate time_steps 16000\n");
  auto straight = testsupport::runDeck(straightDeck, {}, MPI_COMM_WORLD);
  const std::string sum = straight->summary().checksum;
  auto first = testsupport::runDeck(
      drumDeck(stl, "simulate time_steps 8000\nwrite_restart " + cp + "\nsimulate time_steps 8000\n"), {}, MPI_COMM_WORLD);
  const std::string split = first->summary().checksum;
  auto resumed = resumeFrom(cp, MPI_COMM_WORLD, 8000, dir + "/same");
  EXPECT_EQ(resumed->step(), 16000);
  EXPECT_EQ(resumed->summary().checksum, split) << "the resumed drum differs from the run that wrote the checkpoint";

  int ok = 1;
  if (rank == 0) {
    auto serial = testsupport::runDeck(straightDeck, {}, MPI_COMM_SELF);
    auto one = resumeFrom(cp, MPI_COMM_SELF, 8000, dir + "/one");
    std::printf("drum: straight %s on all ranks, %s on rank 0 alone; with the checkpoint %s, resumed on one %s\n",
                sum.c_str(), serial->summary().checksum.c_str(), split.c_str(), one->summary().checksum.c_str());
    ok = (serial->summary().checksum == sum) + 2 * (one->summary().checksum == split);
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(ok & 1) << "the drum on one rank differs from the drum on all ranks";
  EXPECT_TRUE(ok & 2) << "resuming on one rank differs";

  // The bed turns with the drum: its centre of mass has moved to the rising side (+x for a
  // positive turn about y takes the bottom (0,0,-R) towards (-R,0,0)... so: -x).
  const auto& p = resumed->particles();
  double loc[2] = {0, static_cast<double>(p.nOwned())}, g[2];
  for (int i = 0; i < p.nOwned(); ++i) loc[0] += p.x()[i].x();
  MPI_Allreduce(loc, g, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  if (rank == 0) std::printf("drum: mean x of the bed %.6f m\n", g[0] / g[1]);
  EXPECT_LT(g[0] / g[1], -2e-4) << "the bed was not dragged by the turning drum";
}

TEST(MeshDrum, RestingBedWeighsOnTheMesh) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string dir = tempDir("weight");
  const std::string stl = dir + "/drum.stl";
  if (rank == 0) writeStlBinary(stl, drumMesh(48));
  MPI_Barrier(MPI_COMM_WORLD);
  std::string deck = drumDeck(stl, "status_style all\nsimulate time 0.3\n");
  deck.replace(deck.find("mesh_module"), deck.find('\n', deck.find("mesh_module")) - deck.find("mesh_module") + 1, "");
  auto sim = testsupport::runDeck(deck, {}, MPI_COMM_WORLD, dir + "/all");
  const auto& p = sim->particles();
  double m = 0;
  for (int i = 0; i < p.nOwned(); ++i) m += p.mass()[i];
  const double weight = sim->globalSum(m) * 9.81;
  int ok = 1;
  if (rank == 0) {
    testsupport::runDeck(deck, {}, MPI_COMM_SELF, dir + "/one");
    const auto all = lastRow(dir + "/all"), one = lastRow(dir + "/one");
    const double fz = std::stod(all.at("id_drum.force_z"));
    std::printf("bed weight %.9g N, force on the drum mesh %.9g N (all ranks) %s (one rank), ke %s J\n", weight, fz,
                one.at("id_drum.force_z").c_str(), all.at("ke").c_str());
    // The bed has settled for 0.3 s (about 30 bounce times); what is left moving carries
    // much less than 0.5 % of its weight as inertia.
    ok = std::abs(fz + weight) <= 5e-3 * weight;
    // The mesh lies symmetric about x: no net sideways force worth 1 % of the weight.
    ok = ok && std::abs(std::stod(all.at("id_drum.force_x"))) <= 1e-2 * weight;
    // The same bits on one rank (the sum runs in particle-id order).
    for (const char* c : {"id_drum.force_x", "id_drum.force_y", "id_drum.force_z", "id_drum.torque_x",
                          "id_drum.torque_y", "id_drum.torque_z"})
      if (all.at(c) != one.at(c)) {
        std::printf("%s: %s on all ranks, %s on one\n", c, all.at(c).c_str(), one.at(c).c_str());
        ok = 0;
      }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(ok);
}
