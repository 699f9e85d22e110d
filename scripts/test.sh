#!/usr/bin/env bash
# Install the dependencies, build (Release, build/), and run every test with ctest: the unit,
# scenario, oracle and python tests, the clang-format check and the install/find_package test.
#   bash scripts/test.sh [BUILD_DIR]
# Exits non-zero if anything fails. The build log is printed only on failure; ctest prints the
# output of every failing test and closes with its summary line.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
BUILD_DIR=${1:-build}
start=$SECONDS

bash scripts/install_deps.sh
BUILD_QUIET=1 bash scripts/build.sh "$BUILD_DIR"

echo "test: running ctest (-j${CTEST_JOBS:-2})"
rc=0
ctest --test-dir "$BUILD_DIR" --output-on-failure --no-tests=error -j"${CTEST_JOBS:-2}" \
  ${CTEST_ARGS:-} >"$BUILD_DIR/ctest.log" 2>&1 || rc=$?
# Quiet-ish: drop the per-test "Passed" lines, keep failures, their output and the summary.
grep -v -E '^ *(Start +[0-9]+:|[0-9]+/[0-9]+ Test +#[0-9]+: .* +Passed +)' "$BUILD_DIR/ctest.log" || true
echo "test: full ctest log: $BUILD_DIR/ctest.log; total $((SECONDS - start)) s"
if ((rc != 0)); then
  echo "test: FAILED (ctest exit code $rc)" >&2
fi
exit "$rc"
