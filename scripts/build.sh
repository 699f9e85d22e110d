#!/usr/bin/env bash
# Configure (Release) and build cpwalk:  bash scripts/build.sh [BUILD_DIR]   (default: build/)
#   CMAKE_ARGS="-D..."  extra configure options
#   JOBS=N              parallel jobs (default: nproc)
#   BUILD_QUIET=1       keep the build log in BUILD_DIR/build.log; print it only on failure
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${1:-"$ROOT/build"}
JOBS=${JOBS:-$(nproc)}
mkdir -p "$BUILD_DIR"

# shellcheck disable=SC2086
if ! cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-} \
    >"$BUILD_DIR/configure.log" 2>&1; then
  cat "$BUILD_DIR/configure.log" >&2
  echo "build: configure FAILED (log: $BUILD_DIR/configure.log)" >&2
  exit 1
fi
echo "build: configured $BUILD_DIR (Release)"

start=$SECONDS
if [[ "${BUILD_QUIET:-0}" == 1 ]]; then
  if ! cmake --build "$BUILD_DIR" -j"$JOBS" >"$BUILD_DIR/build.log" 2>&1; then
    cat "$BUILD_DIR/build.log" >&2
    echo "build: FAILED (log: $BUILD_DIR/build.log)" >&2
    exit 1
  fi
else
  cmake --build "$BUILD_DIR" -j"$JOBS"
fi
echo "build: built $BUILD_DIR in $((SECONDS - start)) s"
