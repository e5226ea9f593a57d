#!/usr/bin/env bash
# Builds plnav and runs every test: a Release build, then an ASan+UBSan build of the tests.
# Prints the wall time of every stage ("[ci] stage <name>: <s> s").
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="$(nproc)"
stage() {
  local name="$1"
  shift
  local t0
  t0=$(date +%s)
  "$@"
  echo "[ci] stage $name: $(($(date +%s) - t0)) s"
}
stage format bash scripts/check-format.sh
stage configure cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
stage build cmake --build build -j"$JOBS"
stage test ctest --test-dir build --output-on-failure -j"$JOBS"
if [ "${1:-}" != "--no-sanitize" ]; then
  # -O1 -g1: half the compile time of RelWithDebInfo's -O2 -g, with line numbers in reports.
  stage asan-configure cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DPLNAV_SANITIZE=ON -DPLNAV_BUILD_BENCH=OFF -DPLNAV_BUILD_FUZZ=ON
  stage asan-build cmake --build build-asan -j"$JOBS"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    stage asan-test ctest --test-dir build-asan --output-on-failure -j"$JOBS" -LE slow
  # Two minutes of mutation fuzzing under ASan+UBSan (docs/reliability.md): the RINEX and the
  # CSV/IMU reader families, those with a clean 30-minute sanitizer run; `scripts/fuzz.sh` alone
  # runs the YAML families too.
  FUZZ_BUILD=build-asan FUZZ_TARGETS="${PLNAV_FUZZ_TARGETS:-fuzz_rinex fuzz_io}" \
    stage fuzz bash scripts/fuzz.sh "${PLNAV_FUZZ_SECONDS:-120}"
fi
echo "all tests passed"
