// gtest main that brings PETSc (and MPI) up once for the whole unit-test executable.
#include <gtest/gtest.h>
#include <petscsys.h>

// In sanitizer builds: OpenMPI keeps allocations until exit by design, and LeakSanitizer would
// fail every run on them (test discovery at build time included). Ignored by other builds.
extern "C" const char* __asan_default_options() {
  return "detect_leaks=0";
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  const int result = RUN_ALL_TESTS();
  PetscFinalize();
  return result;
}
