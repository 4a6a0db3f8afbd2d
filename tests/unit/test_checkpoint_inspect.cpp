// inspectCheckpoint (what `meltdem info` shows) on a serially written checkpoint, and its
// errors for files that are not checkpoints.
#include <fstream>

#include "mpi/test_checkpoint_support.hpp"

using namespace meltdem;
using namespace meltdem::iotest;

TEST(CheckpointInspect, ReportsEverything) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  ParticleStore s;
  registerExtras(s);
  fillParticles(s, 0, 25);
  io::writeCheckpoint(MPI_COMM_SELF, path, s, contactsFor(0, 1), testState());
  const io::CheckpointInfo i = io::inspectCheckpoint(path);
  EXPECT_EQ(i.formatVersion, io::kCheckpointFormatVersion);
  EXPECT_EQ(i.units, "SI");
  EXPECT_EQ(i.ranks, 1);
  EXPECT_EQ(i.particles, 25);
  EXPECT_EQ(i.contacts, static_cast<std::int64_t>(contactsFor(0, 1).size()));
  EXPECT_FALSE(i.meltdemVersion.empty());
  EXPECT_FALSE(i.gitCommit.empty());
  EXPECT_EQ(i.created.size(), 20u);
  EXPECT_EQ(i.deck, testState().deck);
  EXPECT_EQ(i.ints, testState().ints);
  EXPECT_EQ(i.reals.size(), testState().reals.size());
  auto has = [&](const std::string& f) { return std::count(i.fields.begin(), i.fields.end(), f) == 1; };
  EXPECT_TRUE(has("x (3, float64)"));
  EXPECT_TRUE(has("id (1, int64)"));
  EXPECT_TRUE(has("shell_temperature (10, float64)"));
  EXPECT_TRUE(has("wall_hits (2, int64)"));
  EXPECT_EQ(i.fields.size(), s.registry().withFlag(kCheckpoint).size());
}

TEST(CheckpointInspect, NotACheckpoint) {
  TempDir dir;
  const std::string text = dir.file("notes.h5");
  std::ofstream(text) << "hello\n";
  try {
    io::inspectCheckpoint(text);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(text + ": error: file is not an HDF5 file"), std::string::npos) << e.what();
  }
  // An HDF5 file, but not one meltdem wrote.
  const std::string foreign = dir.file("foreign.h5");
  H5Fclose(H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  try {
    io::inspectCheckpoint(foreign);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no format_version attribute"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::inspectCheckpoint(dir.file("missing.h5")), InputError);
  EXPECT_THROW(io::inspectCheckpoint(dir.path()), InputError);  // a folder
}
