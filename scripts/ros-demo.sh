#!/usr/bin/env bash
# Every MARCER part as its own ROS node on one machine, with a roscore if none is running.
# Send a command from another shell:
#   .venv/bin/marcer ros speech --text "stack the red block on the blue block"
# ROBOT_INTERFACE=ros: the robot_driver drives the robot_sim node through control_msgs
# actions (as it would a real arm, docs/real-robot.md) instead of the sim node.
set -euo pipefail
SCENE=${1:-examples/scenes/blocks.yaml}
INTERFACE=${ROBOT_INTERFACE:-sim}
export ROS_MASTER_URI=${ROS_MASTER_URI:-http://127.0.0.1:11311}
export ROS_IP=${ROS_IP:-127.0.0.1}
pids=()
cleanup() { kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; }
trap cleanup EXIT INT TERM
if ! .venv/bin/python -c 'import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)'; then
  port=${ROS_MASTER_URI##*:}; port=${port%%/*}
  roscore -p "$port" & pids+=($!)
fi
robot_nodes="sim"
[ "$INTERFACE" = ros ] && robot_nodes="robot_sim robot_driver"
for node in $robot_nodes scene_graph perception action_dispatcher rule_monitor rule_generator; do
  args=""
  case $node in sim|robot_sim|robot_driver|scene_graph|perception) args="--scene $SCENE" ;; esac
  case $node in perception|action_dispatcher) args="$args --robot-interface $INTERFACE" ;; esac
  # shellcheck disable=SC2086
  .venv/bin/marcer ros "$node" $args & pids+=($!)
done
echo "MARCER nodes up on $ROS_MASTER_URI; try: .venv/bin/marcer ros speech --text \"stack the red block on the blue block\""
wait
