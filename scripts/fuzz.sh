#!/usr/bin/env bash
# Builds the libFuzzer targets of canny_planner/fuzz/ (clang, ASan + UBSan) and
# runs each one: first over its committed corpus (the regression replay: every
# reproducer of a fixed bug lives there), then fuzzing for FUZZ_TIME seconds.
#   scripts/fuzz.sh [TARGET...]          (default: every target)
# Env: FUZZ_TIME (s per target, default 60), FUZZ_DIR (build folder, default
# /tmp/canny_fuzz), JOBS (default 2), CANNY_MSGS_INCLUDE (a devel/include with
# canny_msgs; default: the workspace's, or one generated under FUZZ_DIR).
# Findings are written to $FUZZ_DIR/findings/<target>/; the script exits 1 if
# any target crashed, leaked, hung or broke a property.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
DIR="${FUZZ_DIR:-/tmp/canny_fuzz}"
TIME="${FUZZ_TIME:-60}"
JOBS="${JOBS:-2}"
export PATH=/usr/bin:/bin:$PATH
ALL=(fuzz_urdf fuzz_scene fuzz_collision_object fuzz_octomap fuzz_plan_check fuzz_cache)
TARGETS=("${@:-${ALL[@]}}")
mkdir -p "$DIR"

# The generated canny_msgs headers: from the catkin devel space when there is
# one, else generate them alone (catkin_make of the message target only).
MSGS="${CANNY_MSGS_INCLUDE:-}"
if [ -z "$MSGS" ]; then
  for d in "${WS:-$ROOT/build}/devel/include" "$DIR/msg_ws/devel/include"; do
    if [ -f "$d/canny_msgs/CollisionObject.h" ]; then MSGS="$d"; break; fi
  done
fi
if [ -z "$MSGS" ]; then
  echo "fuzz: generating canny_msgs headers in $DIR/msg_ws"
  mkdir -p "$DIR/msg_ws/devel/lib/python3/dist-packages" && touch "$DIR/msg_ws/CATKIN_IGNORE"
  nice catkin_make -C "$DIR/msg_ws" --source "$ROOT" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DCATKIN_ENABLE_TESTING=OFF canny_msgs_generate_messages_cpp >"$DIR/msg_ws.log" 2>&1 ||
    { tail -20 "$DIR/msg_ws.log"; exit 1; }
  MSGS="$DIR/msg_ws/devel/include"
fi

FLAGS='-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -gline-tables-only'
nice cmake -S "$ROOT/canny_planner" -B "$DIR/build" -DCANNY_CORE_ONLY=ON -DCANNY_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS='-fsanitize=address,undefined' \
  -DCANNY_MSGS_INCLUDE="$MSGS" >"$DIR/cmake.log" 2>&1 || { tail -30 "$DIR/cmake.log"; exit 1; }
nice cmake --build "$DIR/build" -j"$JOBS" --target "${TARGETS[@]}"

export CANNY_SOURCE_DIR="$ROOT"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$ROOT/canny_planner/fuzz/lsan.supp:print_suppressions=0"
summary="$DIR/summary.txt"
: >"$summary"
status=0
for t in "${TARGETS[@]}"; do
  seeds="$ROOT/canny_planner/fuzz/corpus/$t"
  work="$DIR/corpus/$t"
  findings="$DIR/findings/$t"
  mkdir -p "$work" "$findings"
  dict=()
  [ -f "$ROOT/canny_planner/fuzz/$t.dict" ] && dict=(-dict="$ROOT/canny_planner/fuzz/$t.dict")
  echo "== $t: replaying $(ls "$seeds" | wc -l) committed inputs"
  if ! nice "$DIR/build/fuzz/$t" -rss_limit_mb=2560 -timeout=25 "$seeds"/* >"$DIR/$t.replay.log" 2>&1; then
    echo "$t: a committed input fails (see $DIR/$t.replay.log)"; tail -30 "$DIR/$t.replay.log"
    echo "$t replay FAILED" >>"$summary"; status=1; continue
  fi
  echo "== $t: fuzzing for ${TIME}s"
  set +e
  nice "$DIR/build/fuzz/$t" "${dict[@]}" -max_total_time="$TIME" -rss_limit_mb=2560 -timeout=25 \
    -max_len=4096 -print_final_stats=1 -artifact_prefix="$findings/" "$work" "$seeds" \
    >"$DIR/$t.log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$DIR/$t.log" | grep -o '[0-9]*$' || echo '?')
  cov=$(grep -o 'cov: [0-9]*' "$DIR/$t.log" | tail -1 | grep -o '[0-9]*' || echo '?')
  corpus=$(ls "$work" | wc -l)
  if [ $rc -ne 0 ]; then
    echo "$t: FINDING (exit $rc), artifacts in $findings"; grep -m5 -E 'ERROR|SUMMARY|violated|uncaught|terminate' "$DIR/$t.log" || true
    line="$t FAILED exit=$rc runs=$runs"; status=1
  else
    line="$t ok time=${TIME}s runs=$runs cov=$cov corpus=$corpus"
  fi
  echo "$line" | tee -a "$summary"
done
echo "fuzz summary ($summary):"; cat "$summary"
exit $status
