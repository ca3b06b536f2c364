#!/usr/bin/env bash
# Runs the whole test suite (CTest) twice: in a Release build with warnings as errors (build/),
# then in a build with address and undefined-behaviour sanitizers (build-sanitize/).
#   GRANFLOW_SKIP_SANITIZERS=1   skip the sanitizer pass (quicker local runs)
#   GRANFLOW_LONG_TESTS=1        also run the long validation tests (CTest label "long")
# Needs the dependencies of scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
jobs=$(nproc)
long_args=(-LE long)
[ "${GRANFLOW_LONG_TESTS:-0}" = 1 ] && long_args=()

echo "== Release build, warnings as errors =="
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_WERROR=ON >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build -j"$jobs" --output-on-failure "${long_args[@]}"

if [ "${GRANFLOW_SKIP_SANITIZERS:-0}" != 1 ]; then
  echo "== Address + undefined-behaviour sanitizers =="
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANFLOW_SANITIZE=ON \
    -DGRANFLOW_WERROR=ON >/dev/null
  cmake --build build-sanitize -j"$jobs"
  # OpenMPI keeps allocations until exit by design: leak reports would be its, not ours.
  # The fuzz test checks 400 mutants here (2000 in the Release pass): ASan runs are slower.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    GRANFLOW_FUZZ_COUNT=400 \
    ctest --test-dir build-sanitize -j"$jobs" --output-on-failure -LE 'long|validation'
fi
