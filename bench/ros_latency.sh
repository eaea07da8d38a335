#!/usr/bin/env bash
# End-to-end latency over ROS 1, from a published 640 x 480 depth message to the /cmd_vel
# socnav_navigator publishes for it: starts a rosmaster on a free port and the navigator
# (with POLICY, or the paper's generator untrained: the same work per decision), runs
# build/bench/ros_latency for FRAMES frames and stops both.
# usage: bench/ros_latency.sh [BUILD] [FRAMES]
set -euo pipefail
build=${1:-build}
frames=${2:-1000}
tmp=$(mktemp -d)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOSTNAME=127.0.0.1 ROS_HOME=$tmp ROS_LOG_DIR=$tmp
policy=${POLICY:-$tmp/policy.socnav}
[ -n "${POLICY:-}" ] || "$build/bench/ros_latency" --write-policy "$policy"
pids=()
trap 'kill -INT "${pids[@]}" 2>/dev/null; wait; rm -rf "$tmp"' EXIT
rosmaster --core -p "$port" >"$tmp/rosmaster.log" 2>&1 &
pids+=($!)
sleep 2
"$build/ros/socnav/socnav_navigator" _policy:="$policy" _camera_height_m:=0.104 >"$tmp/navigator.log" 2>&1 &
pids+=($!)
"$build/bench/ros_latency" "$frames"
