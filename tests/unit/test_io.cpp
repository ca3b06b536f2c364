// Run-folder outputs: atomic files, monitors, manifest, folder protection, checkpoints.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <filesystem>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/io/run_folder.hpp"

using namespace granflow;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_unit_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
}  // namespace

TEST(AtomicFile, WritesWholeContentAndLeavesNoTemporary) {
  const fs::path dir = scratch("atomic");
  writeFileAtomically(dir / "sub" / "a.txt", "hello\n");
  EXPECT_EQ(readFile(dir / "sub" / "a.txt"), "hello\n");
  EXPECT_FALSE(fs::exists(temporaryPathFor(dir / "sub" / "a.txt")));
  writeFileAtomically(dir / "sub" / "a.txt", "second");
  EXPECT_EQ(readFile(dir / "sub" / "a.txt"), "second");
  EXPECT_THROW(readFile(dir / "missing.txt"), std::runtime_error);
}

TEST(RunFolder, RefusesExistingFolderWithoutForceAndNeverEmptiesForeignData) {
  const fs::path dir = scratch("runfolder");
  prepareRunFolder(PETSC_COMM_WORLD, dir / "run", false, false);
  EXPECT_TRUE(fs::is_directory(dir / "run"));
  writeFileAtomically(dir / "run" / "manifest.yaml", "x: 1\n");
  EXPECT_THROW(prepareRunFolder(PETSC_COMM_WORLD, dir / "run", false, false), std::runtime_error);
  prepareRunFolder(PETSC_COMM_WORLD, dir / "run", true, false);  // a run folder: emptied
  EXPECT_TRUE(fs::is_empty(dir / "run"));
  writeFileAtomically(dir / "mine" / "notes.txt", "keep");
  EXPECT_THROW(prepareRunFolder(PETSC_COMM_WORLD, dir / "mine", true, false), std::runtime_error);
  EXPECT_EQ(readFile(dir / "mine" / "notes.txt"), "keep");
  prepareRunFolder(PETSC_COMM_WORLD, dir / "mine", false, true);  // resume keeps it
  EXPECT_EQ(readFile(dir / "mine" / "notes.txt"), "keep");
}

TEST(MonitorTable, WritesCsvAndResumesUpToATime) {
  const fs::path dir = scratch("monitors");
  MonitorTable table(PETSC_COMM_WORLD, dir / "m.csv", {"volume"});
  table.add(0.0, 0.0, 0, {1.0});
  table.add(0.5, 0.5, 1, {2.0});
  table.add(1.0, 0.5, 2, {3.0});
  table.flush();
  EXPECT_EQ(readFile(dir / "m.csv"), "time,dt,step,volume\n0,0,0,1\n0.5,0.5,1,2\n1,0.5,2,3\n");
  MonitorTable resumed(PETSC_COMM_WORLD, dir / "m.csv", {"volume"});
  resumed.resume(0.5);
  resumed.add(0.75, 0.25, 2, {9.0});
  resumed.flush();
  EXPECT_EQ(readFile(dir / "m.csv"), "time,dt,step,volume\n0,0,0,1\n0.5,0.5,1,2\n0.75,0.25,2,9\n");
}

TEST(Manifest, KeepsInsertionOrderAndUpdatesInPlace) {
  const fs::path dir = scratch("manifest");
  Manifest manifest(PETSC_COMM_WORLD, dir / "manifest.yaml");
  manifest.set("status", std::string("running"));
  manifest.set("ranks", 2LL);
  manifest.set("status", std::string("say \"done\""));
  manifest.set("wall_time_s", 1.5);
  manifest.write();
  EXPECT_EQ(readFile(dir / "manifest.yaml"),
            "# granflow run manifest\nstatus: \"say \\\"done\\\"\"\nranks: 2\nwall_time_s: 1.5\n");
}

TEST(Checkpoint, RoundTripsFieldsAndHeader) {
  const fs::path dir = scratch("checkpoint");
  GridSpec spec;
  spec.cells = {7, 5, 1};
  Grid grid(PETSC_COMM_WORLD, spec);
  Field a(grid, Location::cell(), "a"), b(grid, Location::faceNormalTo(0), "b");
  {
    auto va = a.writeOwned();
    forEach(a.owned(), [&](int i, int j, int k) { va(i, j, k) = 0.1 * i + j + k; });
    auto vb = b.writeOwned();
    forEach(b.owned(), [&](int i, int j, int k) { vb(i, j, k) = -1.0 * i * j; });
  }
  writeCheckpoint(dir / "c.h5", {1.25, 42, 0.01, {{"gate", 0.3}}}, {&a, &b});
  Field a2(grid, Location::cell(), "a"), b2(grid, Location::faceNormalTo(0), "b");
  const CheckpointHeader header = readCheckpoint(dir / "c.h5", {&a2, &b2}, {"gate"});
  EXPECT_EQ(header.time, 1.25);
  EXPECT_EQ(header.step, 42);
  EXPECT_EQ(header.dt, 0.01);
  EXPECT_EQ(header.extras.at("gate"), 0.3);
  auto va = a.readOwned();
  auto va2 = a2.readOwned();
  forEach(a.owned(), [&](int i, int j, int k) { EXPECT_EQ(va(i, j, k), va2(i, j, k)); });
  auto vb = b.readOwned();
  auto vb2 = b2.readOwned();
  forEach(b.owned(), [&](int i, int j, int k) { EXPECT_EQ(vb(i, j, k), vb2(i, j, k)); });
  Field missing(grid, Location::cell(), "nope");
  EXPECT_THROW(readCheckpoint(dir / "c.h5", {&missing}), std::runtime_error);
  EXPECT_THROW(readCheckpoint(dir / "absent.h5", {&a2}), std::runtime_error);
}
