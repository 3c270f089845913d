#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of the ROS-free core and
# its unit tests, then every unit test under ctest. Any sanitizer report makes
# the test that triggered it fail (halt_on_error / -fno-sanitize-recover).
#   scripts/sanitize.sh [BUILD_DIR]      (default /tmp/canny_sanitize)
# Env: JOBS (default 2), SAN_CC / SAN_CXX compilers (default gcc / g++).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
DIR="${1:-${SANITIZE_DIR:-/tmp/canny_sanitize}}"
JOBS="${JOBS:-2}"
FLAGS='-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined'
export PATH=/usr/bin:/bin:$PATH

nice cmake -S "$ROOT/canny_planner" -B "$DIR" -DCANNY_CORE_ONLY=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="${SAN_CC:-gcc}" -DCMAKE_CXX_COMPILER="${SAN_CXX:-g++}" \
  -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS='-fsanitize=address,undefined' >/dev/null
nice cmake --build "$DIR" -j"$JOBS"

export CANNY_SOURCE_DIR="$ROOT"
export CANNY_CACHE_DIR="$DIR/cache"
# detect_leaks: a leak is a report too. Reports go to the test's output and to
# $DIR/reports/*.<pid> so that a summary can count them.
mkdir -p "$DIR/reports"
rm -f "$DIR/reports/"*
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:log_path=$DIR/reports/asan:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$DIR/reports/ubsan"
set +e
(cd "$DIR" && nice ctest --output-on-failure -j"$JOBS")
rc=$?
set -e
reports=$(ls "$DIR/reports" 2>/dev/null | wc -l)
if [ "$reports" -gt 0 ]; then
  echo "sanitizer reports ($reports files):"
  for f in "$DIR/reports/"*; do echo "== $f"; head -40 "$f"; done
  rc=1
fi
echo "sanitize: ctest exit $rc, $reports sanitizer report files"
exit $rc
