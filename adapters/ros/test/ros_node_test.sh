#!/usr/bin/env bash
# The ROS node against a real ROS master (ctest ros:node_against_master):
#   1. rosmaster --core on a free loopback port (ROS_MASTER_URI etc. set for this script only);
#   2. pegnav_ros_node through its launch file (roslaunch pegnav pegnav.launch), with the test's
#      navigator config and the generated map's extent;
#   3. the simulated robot (pegnav_ros_sim_robot: generated map, LiDAR, differential drive)
#      sends the goal and drives on /cmd_vel; after a few metres it is killed (SIGKILL);
#   4. while it is gone the node must keep running, report `stale` and send only zero commands
#      (checked by a probe node listening to /cmd_vel and /pegnav/status);
#   5. the robot is restarted from its last state and the node must bring it to the goal with
#      no collision (the sim robot exits 0 only then).
# Master, nodes and the port are torn down at the end, also when a step fails (trap): every
# process runs in its own process group, which is terminated, then killed.
# Usage: ros_node_test.sh ROSLAUNCH SIM_ROBOT ROSMASTER CONFIG SHARE [odom|tf|map|map_extent]
#   SHARE: the build tree's share/ folder, which holds the ROS package folder pegnav/.
#   odom (default): the pose from /odom, the belief extent from the `extent` argument;
#   tf: the pose from the TF map -> base_link (use_tf);
#   map: the robot also publishes the map on /map (0.2 m cells), the node's prior knowledge
#        (resampled to the 0.1 m belief): the first decision already heads for the goal;
#   map_extent: as map, but without the `extent` argument: the belief takes the box and the
#        ~resolution cells (0.1 m). The first waypoint must be the goal too.
set -euo pipefail
roslaunch_exe=$1 sim_exe=$2 rosmaster_exe=$3
# roslaunch runs its nodes in ROS_HOME: every path it passes on must be absolute.
config=$(realpath "$4") share=$(realpath "$5") mode=${6:-odom}
use_tf=false extent_arg=() map_arg=()
case $mode in
  odom) ;;
  tf) use_tf=true ;;
  map|map_extent) map_arg=(_publish_map:=true) ;;
  *) echo "unknown mode '$mode' (odom, tf, map, map_extent)" >&2; exit 2 ;;
esac

work=$(mktemp -d "${TMPDIR:-/tmp}/pegnav-ros-test.XXXXXX")
groups=()
port=""

stop_all() {
  local g
  for g in "${groups[@]}"; do kill -TERM -- "-$g" 2>/dev/null || true; done
  for _ in $(seq 50); do  # up to 5 s for a clean exit, then SIGKILL
    local alive=0
    for g in "${groups[@]}"; do kill -0 -- "-$g" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for g in "${groups[@]}"; do kill -KILL -- "-$g" 2>/dev/null || true; done
  groups=()
}

port_open() {
  python3 - "$1" <<'EOF'
import socket, sys
s = socket.socket()
s.settimeout(0.2)
sys.exit(0 if s.connect_ex(("127.0.0.1", int(sys.argv[1]))) == 0 else 1)
EOF
}

on_exit() {
  local rc=$?
  stop_all
  if [ $rc -ne 0 ]; then
    for f in "$work"/*.log; do
      [ -f "$f" ] || continue
      echo "---- $(basename "$f") (last 30 lines)"
      tail -n 30 "$f"
    done
  fi
  rm -rf "$work"
  exit $rc
}
trap on_exit EXIT
trap 'exit 130' INT TERM

fail() { echo "FAIL: $*" >&2; exit 1; }

# Starts "$@" in its own process group (setsid), output in $work/<name>.log; sets $last_pid.
# `timeout` ends it after 110 s even if this script is killed without running its trap (ctest's
# own limit is 120 s).
start() {
  local name=$1; shift
  setsid timeout -k 5 110 "$@" >"$work/$name.log" 2>&1 &
  last_pid=$!
  groups+=("$last_pid")
}

# waits until "$@" succeeds, for at most $1 seconds
wait_for() {
  local limit=$1; shift
  local end=$((SECONDS + limit))
  until "$@"; do
    [ $SECONDS -lt $end ] || return 1
    sleep 0.1
  done
}

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
export ROS_HOME="$work/ros_home" ROS_LOG_DIR="$work/ros_log" ROS_PACKAGE_PATH="$share"
unset ROS_NAMESPACE
echo "master on port $port"

start master "$rosmaster_exe" --core -p "$port"
master_ready() {
  python3 -c "import xmlrpc.client as x, sys; sys.exit(x.ServerProxy('$ROS_MASTER_URI').getPid('/test')[0] != 1)" \
    2>/dev/null
}
wait_for 20 master_ready || fail "rosmaster did not come up on port $port"

# A medium map of 32 x 25.6 m whose goal is 17 m from the start.
map=(_difficulty:=medium _seed:=6 _width:=160 _height:=128)
task=$(timeout 20 "$sim_exe" "${map[@]}" _print_task:=true __name:=sim_task)
echo "task: $task"
read -r _ x0 y0 x1 y1 _ <<<"$task"

# The launch file's node is `required`: roslaunch ends when the node dies, so its pid tells.
[ "$mode" = map_extent ] || extent_arg=(extent:="$x0 $y0 $x1 $y1")
start node "$roslaunch_exe" pegnav pegnav.launch config:="$config" "${extent_arg[@]}" \
  use_tf:="$use_tf"
node_pid=$last_pid
node_up() { kill -0 "$node_pid" 2>/dev/null || fail "the node exited at start"; grep -q "navigator from" "$work/node.log"; }
wait_for 20 node_up || fail "the node did not start"
echo "node running (mode: $mode)"

state="$work/robot.state"
sim=("$sim_exe" "${map[@]}" "${map_arg[@]}" _rate:=50 _dt:=0.1 _state_file:="$state" _timeout:=60)

# Phase 1: the robot sends the goal and drives until it has covered 4 m, then dies.
start sim1 "${sim[@]}" _send_goal:=true
sim1=$last_pid
driven() {
  kill -0 "$sim1" 2>/dev/null || fail "the robot exited before it was killed: $(cat "$work/sim1.log")"
  [ -f "$state" ] && awk '{ exit !($6 >= 4.0) }' "$state"
}
wait_for 40 driven || fail "the robot did not drive 4 m"
{ kill -KILL -- "-$sim1"; wait "$sim1"; } 2>/dev/null || true
echo "robot killed at: $(cat "$state")"
sleep 1.0

# Phase 2: the node lives on, reports stale data and stops the robot.
kill -0 "$node_pid" 2>/dev/null || fail "the node died when the robot stopped"
timeout 20 "$sim_exe" _probe:=1.5 __name:=sim_probe >"$work/probe.log" 2>&1 ||
  fail "while the robot is gone: $(cat "$work/probe.log")"
cat "$work/probe.log"
grep -q "status stale: no scan for 0.50 s" "$work/node.log" || fail "the node did not report the stale scan"

# Phase 3: the robot comes back where it was; the node resumes and reaches the goal.
start sim2 "${sim[@]}" _send_goal:=false _resume:=true
sim2=$last_pid
if ! wait "$sim2"; then fail "the resumed robot did not reach the goal: $(cat "$work/sim2.log")"; fi
cat "$work/sim2.log"
grep -q "status reached" "$work/node.log" || fail "the node did not report reaching the goal"
grep -q "status driving" <(sed -n '/status stale: no scan/,$p' "$work/node.log") ||
  fail "the node did not resume driving after the stale data"
kill -0 "$node_pid" 2>/dev/null || fail "the node is not running at the end"
grep -qiE "terminate called|segmentation|aborted" "$work/node.log" && fail "the node crashed"

if [ "$mode" = map ] || [ "$mode" = map_extent ]; then  # with the whole map known, the first waypoint is the goal
  first=$(grep -m1 "status driving: to waypoint" "$work/node.log")
  [[ $first == *", the goal"* ]] || fail "with the /map prior the first waypoint was not the goal: $first"
else  # without it the goal, 17 m away, is beyond the 16 m LiDAR at the start
  first=$(grep -m1 "status driving: to waypoint" "$work/node.log")
  [[ $first != *", the goal"* ]] || fail "without a prior the first waypoint was the goal: $first"
fi

# Teardown, and the port is free again.
stop_all
port_closed() { ! port_open "$port"; }
wait_for 5 port_closed || fail "port $port still open after the teardown"
pgrep -f "$work" >/dev/null && fail "processes of this test are still running"
echo "ok: goal reached after a robot restart; master, nodes and port torn down"
