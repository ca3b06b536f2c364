// MPI test of io/collective_write.hpp: a write that fails on one rank only makes every rank
// throw, with that rank's message, instead of leaving the others in the next collective call
// (issue 19: a full disk under mpirun). Also the run folder's rank-0 writers (monitors, manifest)
// that use it. Run with 2 and 3 ranks, one check per run (support/check_harness.hpp).

#include <petscsys.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "granflow/io/collective_write.hpp"
#include "granflow/io/run_folder.hpp"
#include "support/check_harness.hpp"

using namespace granflow;

namespace {

using test_support::expect;
using test_support::worldRank;

// What collectively() threw on this rank ("" if nothing).
std::string thrownBy(int failing_rank, const std::string& message) {
  const int rank = worldRank();
  try {
    collectively(PETSC_COMM_WORLD, [&] {
      if (rank == failing_rank) throw std::runtime_error(message);
    });
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

// All ranks run each check.
void nobodyFails() {
  expect(thrownBy(-1, "").empty(), "nothing fails: nobody throws");
}

void oneFails() {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  for (int failing = 0; failing < size; ++failing) {
    const std::string message = "disk full on rank " + std::to_string(failing);
    expect(thrownBy(failing, message) == message,
           "rank " + std::to_string(failing) + " fails: every rank throws its message");
  }
}

// The first failing rank's message wins when several fail.
void severalFail() {
  const int rank = worldRank();
  int which = 0;
  try {
    collectively(PETSC_COMM_WORLD, [&] {
      if (rank >= 1) throw std::runtime_error("rank " + std::to_string(rank));
    });
  } catch (const std::runtime_error& error) {
    which = std::string(error.what()) == "rank 1" ? 1 : -1;
  }
  expect(which == 1, "several fail: the lowest failing rank's message everywhere");
}

// Rank 0's monitors file under a plain file, not a folder: every rank throws, none hangs.
void monitorsUnwritable() {
  const int rank = worldRank();
  long id = static_cast<long>(getpid());  // the 2- and 3-rank runs may overlap
  MPI_Bcast(&id, 1, MPI_LONG, 0, PETSC_COMM_WORLD);
  const auto blocker = std::filesystem::temp_directory_path() /
                       ("granflow_collective_blocker_" + std::to_string(id));
  test_support::tally().scratch_folders.push_back(blocker);
  if (rank == 0) {
    std::filesystem::remove_all(blocker);
    std::FILE* file = std::fopen(blocker.c_str(), "w");
    if (file) std::fclose(file);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  const auto missing = blocker / "m.csv";
  MonitorTable table(PETSC_COMM_WORLD, missing, {"volume"});
  bool threw = false;
  try {
    table.start();
  } catch (const std::runtime_error&) {
    threw = true;
  }
  expect(threw, "a monitors file rank 0 cannot write makes every rank throw");
}

}  // namespace

int main(int argc, char** argv) {
  return test_support::runChecks(argc, argv, "collective_write",
                                 {{"nobody_fails", nobodyFails},
                                  {"one_fails", oneFails},
                                  {"several_fail", severalFail},
                                  {"monitors_unwritable", monitorsUnwritable}});
}
