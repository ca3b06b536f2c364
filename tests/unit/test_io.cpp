// Run-folder outputs: atomic files, monitors, manifest, folder protection, checkpoints.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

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
  checkRunFolder(PETSC_COMM_WORLD, dir / "run", false, false);  // new: fine
  fs::create_directories(dir / "run");
  writeFileAtomically(dir / "run" / "manifest.yaml", "x: 1\n");
  EXPECT_THROW(checkRunFolder(PETSC_COMM_WORLD, dir / "run", false, false), InputError);
  checkRunFolder(PETSC_COMM_WORLD, dir / "run", true, false);
  {
    RunFolderLock lock(PETSC_COMM_WORLD, dir / "run");
    prepareRunFolder(PETSC_COMM_WORLD, dir / "run", true);            // a run folder: emptied ...
    EXPECT_TRUE(fs::exists(dir / "run" / RunFolderLock::kFileName));  // ... but for the lock
    EXPECT_FALSE(fs::exists(dir / "run" / "manifest.yaml"));
  }
  EXPECT_TRUE(fs::is_empty(dir / "run"));  // the lock file goes with the lock
  writeFileAtomically(dir / "mine" / "notes.txt", "keep");
  EXPECT_THROW(checkRunFolder(PETSC_COMM_WORLD, dir / "mine", true, false), InputError);
  EXPECT_EQ(readFile(dir / "mine" / "notes.txt"), "keep");
  checkRunFolder(PETSC_COMM_WORLD, dir / "mine", false, true);  // resume keeps it
  EXPECT_EQ(readFile(dir / "mine" / "notes.txt"), "keep");
}

TEST(RunFolder, ALockIsExclusiveAndAStaleOneIsReported) {
  const fs::path dir = scratch("lock");
  {
    RunFolderLock first(PETSC_COMM_WORLD, dir);
    EXPECT_TRUE(first.staleHolder().empty());
    // flock locks belong to open files: a second open in this process conflicts like another
    // process would.
    try {
      RunFolderLock second(PETSC_COMM_WORLD, dir);
      ADD_FAILURE() << "a second lock on the same folder was granted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("is in use by another run (pid "), std::string::npos)
          << error.what();
    }
  }
  // A lock file left by a dead run (nobody holds the lock): taken over and reported.
  writeFileAtomically(dir / RunFolderLock::kFileName, "pid 4242 on elsewhere, started then\n");
  RunFolderLock third(PETSC_COMM_WORLD, dir);
  EXPECT_EQ(third.staleHolder(), "pid 4242 on elsewhere, started then");
}

TEST(MonitorTable, WritesCsvAndResumesUpToATime) {
  const fs::path dir = scratch("monitors");
  MonitorTable table(PETSC_COMM_WORLD, dir / "m.csv", {"volume"});
  table.start();
  table.add(0.0, 0.0, 0, {1.0});
  table.add(0.5, 0.5, 1, {2.0});
  // Each row is in the file as soon as it is added (a batch job shows its progress).
  EXPECT_EQ(readFile(dir / "m.csv"), "time,dt,step,volume\n0,0,0,1\n0.5,0.5,1,2\n");
  table.add(1.0, 0.5, 2, {3.0});
  EXPECT_EQ(readFile(dir / "m.csv"), "time,dt,step,volume\n0,0,0,1\n0.5,0.5,1,2\n1,0.5,2,3\n");
  // A crash mid-row leaves a partial last line: a restart drops it with the rows after t.
  {
    std::ofstream out(dir / "m.csv", std::ios::app);
    out << "1.5,0.5";
  }
  MonitorTable resumed(PETSC_COMM_WORLD, dir / "m.csv", {"volume"});
  resumed.resume(0.5);
  resumed.add(0.75, 0.25, 2, {9.0});
  EXPECT_EQ(readFile(dir / "m.csv"), "time,dt,step,volume\n0,0,0,1\n0.5,0.5,1,2\n0.75,0.25,2,9\n");
  MonitorTable cut(PETSC_COMM_WORLD, dir / "m.csv", {"volume"});
  {
    std::ofstream out(dir / "m.csv", std::ios::app);
    out << "2,0.5,3,4";  // complete fields but no newline: cut before its end
  }
  cut.resume(10.0);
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
  writeCheckpoint(dir / "c.h5", {1.25, 42, 0.01, {{"gate", 0.3}}, {{"run_id", "abc"}}}, {&a, &b});
  Field a2(grid, Location::cell(), "a"), b2(grid, Location::faceNormalTo(0), "b");
  const CheckpointHeader header = readCheckpoint(dir / "c.h5", {&a2, &b2}, {"gate"});
  EXPECT_EQ(header.time, 1.25);
  EXPECT_EQ(header.step, 42);
  EXPECT_EQ(header.dt, 0.01);
  EXPECT_EQ(header.extras.at("gate"), 0.3);
  EXPECT_EQ(header.labels.at("run_id"), "abc");
  EXPECT_EQ(header.labels.at("fields"), "a,b");
  auto va = a.readOwned();
  auto va2 = a2.readOwned();
  forEach(a.owned(), [&](int i, int j, int k) { EXPECT_EQ(va(i, j, k), va2(i, j, k)); });
  auto vb = b.readOwned();
  auto vb2 = b2.readOwned();
  forEach(b.owned(), [&](int i, int j, int k) { EXPECT_EQ(vb(i, j, k), vb2(i, j, k)); });
  Field missing(grid, Location::cell(), "nope");
  EXPECT_THROW(readCheckpoint(dir / "c.h5", {&missing}), CheckpointError);
  EXPECT_THROW(readCheckpoint(dir / "absent.h5", {&a2}), CheckpointError);
  EXPECT_THROW(writeCheckpoint(dir / "d.h5", {0, 0, 0, {}, {{"colour", "red"}}}, {&a}),
               std::logic_error);  // labels are a fixed set
}

TEST(Checkpoint, ChecksumIsTheSameOnAnyDecompositionAndSeesOneBit) {
  GridSpec spec;
  spec.cells = {9, 6, 1};
  const auto fill = [](Field& field) {
    auto values = field.writeOwned();
    forEach(field.owned(),
            [&](int i, int j, int k) { values(i, j, k) = std::sin(1.0 + i + 7.0 * j + k); });
  };
  Grid grid(PETSC_COMM_WORLD, spec);  // this test's ranks
  Field a(grid, Location::faceNormalTo(1), "a");
  fill(a);
  bool finite = false;
  const std::uint64_t sum = fieldChecksum(a, finite);
  EXPECT_TRUE(finite);

  Grid one(PETSC_COMM_SELF, spec);  // one rank: the sum is order-independent, so they agree
  Field b(one, Location::faceNormalTo(1), "a");
  fill(b);
  EXPECT_EQ(fieldChecksum(b, finite), sum);
  const auto flipLowestBit = [&] {
    auto values = b.writeOwned();
    std::uint64_t bits = 0;
    std::memcpy(&bits, &values(3, 2, 0), sizeof bits);
    bits ^= 1;
    std::memcpy(&values(3, 2, 0), &bits, sizeof bits);
  };
  flipLowestBit();
  EXPECT_NE(fieldChecksum(b, finite), sum);
  flipLowestBit();
  EXPECT_EQ(fieldChecksum(b, finite), sum);
  {
    auto values = b.writeOwned();  // two values swapped: a plain sum of values would not see it
    std::swap(values(3, 2, 0), values(4, 2, 0));
  }
  EXPECT_NE(fieldChecksum(b, finite), sum);
  {
    auto values = b.writeOwned();
    values(0, 0, 0) = std::nan("");
  }
  fieldChecksum(b, finite);
  EXPECT_FALSE(finite);
}
