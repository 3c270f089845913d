#!/usr/bin/env bash
# make demo: the planning node on the embedded default robot and scene.
# Starts a roscore if none is running, launches the node, shows the roadmap
# build, asks for a feasible and an infeasible motion, prints both answers.
# RVIZ=1 also opens rviz (canny_rviz's demo configuration).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
URDF=${URDF:-$ROOT/config/robots/default_arm.urdf}
SCENE=${SCENE:-$ROOT/config/scenes/default.yaml}
# Joint values (radians) of the two queries, in the group's joint order. The
# feasible one stays in the east room; the straight line between its ends runs
# link2 into pillar_east, so the roadmap's path folds the arm around it. The
# infeasible one asks to cross into the west room (joint1 < 0).
FEASIBLE_START=${FEASIBLE_START:-0.5,-1.1,0.2}
FEASIBLE_GOAL=${FEASIBLE_GOAL:-0.75,0.1,0.0}
INFEASIBLE_START=${INFEASIBLE_START:-0.5,-1.1,0.2}
INFEASIBLE_GOAL=${INFEASIBLE_GOAL:--1.57,0.0,0.0}
CACHE=${CACHE:-$ROOT/build/cache}
mkdir -p "$CACHE" "$ROOT/build/logs"
export ROS_LOG_DIR="$ROOT/build/logs"

pids=()
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill -INT "${pids[$i]}" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "${pids[$i]}" 2>/dev/null || break; sleep 0.1; done
    kill -TERM "${pids[$i]}" 2>/dev/null || true
  done
}
trap cleanup EXIT

if ! rostopic list >/dev/null 2>&1; then
  port=11311
  while (echo >/dev/tcp/127.0.0.1/$port) 2>/dev/null; do port=$((port + 1)); done
  export ROS_MASTER_URI=http://127.0.0.1:$port
  echo "starting roscore on port $port"
  roscore -p "$port" >"$ROOT/build/logs/roscore.out" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
fi

launch=planner.launch
extra=()
if [[ "${RVIZ:-0}" == "1" ]]; then launch=demo.launch; extra=(rviz:=true); fi
echo "launching canny_planner: robot $(basename "$URDF"), scene $(basename "$SCENE")"
roslaunch "$ROOT/launch/$launch" urdf:="$URDF" scene:="$SCENE" cache_dir:="$CACHE" "${extra[@]}" \
  >"$ROOT/build/logs/demo_node.out" 2>&1 &
pids+=($!)

status=0
rosrun canny_planner demo_client.py --feasible-start="$FEASIBLE_START" --feasible-goal="$FEASIBLE_GOAL" \
  --infeasible-start="$INFEASIBLE_START" --infeasible-goal="$INFEASIBLE_GOAL" || status=$?
if [[ "${RVIZ:-0}" == "1" && $status -eq 0 ]]; then
  echo "rviz is open; press Enter to stop"
  read -r _ || true
fi
if [[ $status -ne 0 ]]; then
  echo "node log (last lines):"
  tail -20 "$ROOT/build/logs/demo_node.out" || true
fi
exit $status
