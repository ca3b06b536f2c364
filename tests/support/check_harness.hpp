#pragma once
// The harness of the integration test programs (tests/integration/*.cpp). A program lists its
// checks, each a name and a function, and hands them to runChecks() as its whole main():
//   PROGRAM CHECK      runs that check (CTest registers one test per check: granflow_checks() in
//                      tests/integration/CMakeLists.txt), PROGRAM alone runs them all in order;
//   PROGRAM --list     prints the names; PROGRAM --expect-checks A,B,... fails unless those are
//                      exactly the program's checks (a test, so that CMake's list runs them all).
// expect(ok, what) counts an expectation on every rank of a communicator: it fails when it fails
// on any rank, rank 0 prints "ok: WHAT", and the lowest failing rank prints
// "FAIL CHECK: WHAT" (so a failing check names itself in `ctest --output-on-failure`); a check
// that throws prints "FAIL CHECK: threw: MESSAGE". The exit status is non-zero on any failure.

#include <mpi.h>
#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/util/petsc_error.hpp"

namespace granflow::test_support {

struct Check {
  std::string name;
  std::function<void()> run;
};

struct CheckTally {
  int passed = 0, failed = 0;
  std::string current;                                 // the check being run
  std::vector<std::filesystem::path> scratch_folders;  // removed by rank 0 at the end
};

inline CheckTally& tally() {
  static CheckTally counts;
  return counts;
}

inline int worldRank() {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  return rank;
}

// Collective over comm.
inline void expect(bool ok, const std::string& what, MPI_Comm comm = PETSC_COMM_WORLD) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int first_failing = ok ? size : rank, failing = ok ? 0 : 1;
  MPI_Allreduce(MPI_IN_PLACE, &first_failing, 1, MPI_INT, MPI_MIN, comm);
  MPI_Allreduce(MPI_IN_PLACE, &failing, 1, MPI_INT, MPI_SUM, comm);
  if (failing == 0) {
    ++tally().passed;
    if (rank == 0) std::printf("ok: %s\n", what.c_str());
  } else {
    ++tally().failed;
    if (rank == first_failing) {
      if (size > 1)
        std::printf("FAIL %s: %s (on %d of %d ranks; shown: rank %d)\n", tally().current.c_str(),
                    what.c_str(), failing, size, rank);
      else
        std::printf("FAIL %s: %s\n", tally().current.c_str(), what.c_str());
    }
  }
  std::fflush(stdout);
}

// One check per case, named by the case's `name`: run(case).
template <typename Case, typename Run>
std::vector<Check> checksOf(const std::vector<Case>& cases, Run run) {
  std::vector<Check> checks;
  for (const Case& c : cases) checks.push_back({c.name, [c, run] { run(c); }});
  return checks;
}

namespace detail {

inline std::string joined(const std::vector<Check>& checks, const char* separator) {
  std::string names;
  for (const Check& check : checks) names += (names.empty() ? "" : separator) + check.name;
  return names;
}

// The names in a comma-separated list, sorted.
inline std::vector<std::string> sortedNames(const std::string& list) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    if (end > start) names.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The checks argv selects (argv[1]: a name, or none for all); throws on an unknown name.
inline std::vector<Check> selected(const std::vector<Check>& checks, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return checks;
  for (const Check& check : checks)
    if (check.name == argv[1]) return {check};
  throw std::invalid_argument(std::string("unknown check '") + argv[1] + "' (" +
                              joined(checks, ", ") + ")");
}

}  // namespace detail

// The whole main() of a test program: PETSc up, the selected checks run, "PROGRAM [CHECK] on N
// rank(s): P passed, F failed" printed by rank 0, the scratch folders removed, PETSc down.
inline int runChecks(int argc, char** argv, const char* program, const std::vector<Check>& checks) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  usePetscExceptions();
  int rank = 0, size = 1, status = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const std::string option = argc > 1 ? argv[1] : "";
  try {
    if (option == "--list") {
      if (rank == 0) std::printf("%s\n", detail::joined(checks, "\n").c_str());
    } else if (option == "--expect-checks") {
      const std::string expected = argc > 2 ? argv[2] : "";
      if (detail::sortedNames(expected) != detail::sortedNames(detail::joined(checks, ","))) {
        if (rank == 0)
          std::printf("FAIL %s: CMake registers the checks %s, the program has %s\n", program,
                      expected.c_str(), detail::joined(checks, ",").c_str());
        status = 1;
      }
    } else {
      for (const Check& check : detail::selected(checks, argc, argv)) {
        tally().current = check.name;
        check.run();
      }
      if (rank == 0) {
        const std::string which = argc > 1 ? std::string(" ") + argv[1] : "";
        std::printf("%s%s on %d rank(s): %d passed, %d failed\n", program, which.c_str(), size,
                    tally().passed, tally().failed);
        for (const auto& folder : tally().scratch_folders) std::filesystem::remove_all(folder);
      }
      status = tally().failed == 0 ? 0 : 1;
    }
  } catch (const std::exception& error) {
    std::printf("FAIL %s: threw: %s\n", tally().current.empty() ? program : tally().current.c_str(),
                error.what());
    std::fflush(stdout);
    status = 1;
  }
  PetscFinalize();
  return status;
}

}  // namespace granflow::test_support
