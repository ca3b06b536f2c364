# The harness of the end-to-end test scripts (tests/integration/*_test.sh), sourced by each:
#   source tests/support/cli_harness.sh SCENARIO BUILD_DIR SOURCE_DIR
# It sets scenario, build, source_dir, granflow (the program), cases (tests/data/cases) and
# mpirun_cmd, moves into a scratch folder removed on exit, and defines the checks below. A failed
# check prints "FAIL (SCENARIO): what" and exits 1, so CTest shows which check failed.
set -euo pipefail
scenario=$1
build=$(cd "$2" && pwd)
source_dir=$(cd "$3" && pwd)
granflow="$build/granflow"
cases="$source_dir/tests/data/cases"
mpirun_cmd=(mpirun --oversubscribe -np)
work=$(mktemp -d "${TMPDIR:-/tmp}/granflow-$scenario.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

fail() { echo "FAIL ($scenario): $*" >&2; exit 1; }
expect_code() {  # expect_code CODE command...: runs it, output in out.txt and err.txt
  local want=$1; shift
  set +e; "$@" >out.txt 2>err.txt; local got=$?; set -e
  [ "$got" -eq "$want" ] || { cat out.txt err.txt >&2; fail "'$*' exited $got, expected $want"; }
}
expect_text() {  # expect_text FILE TEXT
  grep -qF -- "$2" "$1" || { cat "$1" >&2; fail "'$2' not found in $1"; }
}
status_of() {  # status_of RUN_FOLDER: the manifest's status
  sed -n 's/^status: "\(.*\)"$/\1/p' "$1/manifest.yaml"
}
