#!/usr/bin/env bash
# Ros2.*: what an agent driving a ROS 2 robot does on each fault (docs/ros2.md, "Faults"),
# with real processes started by hand in real time (world, planner, one agent per robot, all
# --realtime; every robot io: ros2) and vantage_ros2_sim playing the robots.
#   sigterm         agent r1 gets SIGTERM mid-run: it exits 130, its last cmd_vel is zero
#                   (the simulator's last command of r1), the world drops r1 and completes;
#   world-lost      the world is killed (SIGKILL) mid-run: every agent exits 4 (world lost)
#                   and the last cmd_vel of each robot is zero;
#   odometry-stops  r1's odometry and bearings stop mid-run (the simulator's --mute on
#                   SIGUSR1): agent r1 stops (stale for more than two steps, exit 1), its
#                   last cmd_vel is zero, the world drops r1 and completes;
#   bad-odometry    a flood of bad odometry of r1 mid-run (NaN, jumps, future stamps): each
#                   kind is rejected, counted and logged once; the mission completes with r1
#                   in every line and vantage check --realtime accepts it;
#   no-odometry     agent r1 alone, no robot: it exits 1 naming rt/r1/odom after its startup
#                   timeout;
#   robot-io-flag   the scenario's robots simulated, agent r1 started with --robot-io ros2
#                   --ros-namespace /fleet/r1 (the simulator plays it there): the world
#                   learns it from r1's description, the record marks r1's poses measured
#                   and not r2's, and vantage check --realtime accepts it;
#   lockstep        without --realtime every process (and vantage run) refuses, exit 2.
#   ros2_faults.sh <bin dir> <scenario> <domain> <work dir> <case>
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; case="$5"
rm -rf "$work"; mkdir -p "$work"
record="$work/dds/run.jsonl"
common=(--scenario "$scenario" --domain "$domain" --realtime)
source "$(dirname "${BASH_SOURCE[0]}")/processes.sh"  # pid_of, alive, cleanup, fail, wait_exit, start_mission

last_command_zero() {  # the simulator's last command of robot $1 is a zero Twist
  grep -q "robot '$1': [0-9]* commands received, the last: linear.x 0.000000, angular.z 0.000000" "$work/sim.log" ||
    fail "the last cmd_vel of $1 is not zero: $(grep "robot '$1'" "$work/sim.log" | tail -n1)"
}

finish_run() {  # the world completes (exit 0) and names the loss of $1 if given; the simulator stops
  wait_exit world 60
  [ "$rc" -eq 0 ] || fail "the world exited $rc"
  [ -z "${1:-}" ] || grep -q "robot '$1' lost at step" "$work/world.log" || fail "the world did not drop $1"
  for name in planner "agent r2"; do
    wait_exit "$name" 15; [ "$rc" -eq 0 ] || fail "$name exited $rc"
  done
  kill -TERM "${pid_of[sim]}"; wait_exit sim 10; [ "$rc" -eq 0 ] || fail "vantage_ros2_sim exited $rc"
  "$bin/vantage" check --realtime --scenario "$scenario" --record "$record" || fail "vantage check --realtime refused the record"
}

case "$case" in
  sigterm|world-lost|odometry-stops|bad-odometry)
    faults=()
    [ "$case" = odometry-stops ] && faults=(--mute r1)
    [ "$case" = bad-odometry ] && faults=(--flood r1)
    "$bin/vantage_ros2_sim" --scenario "$scenario" --domain "$domain" "${faults[@]}" >"$work/sim.out" 2>"$work/sim.log" &
    pid_of[sim]=$!
    start_mission r1 r2
    wait_for_lines 8
    case "$case" in
      sigterm)
        kill -TERM "${pid_of["agent r1"]}"
        wait_exit "agent r1" 10
        [ "$rc" -eq 130 ] || fail "agent r1 exited $rc after SIGTERM, not 130"
        grep -q "ROS 2 robot 'r1' stopped: zero Twist on rt/r1/cmd_vel" "$work/agent-r1.log" || fail "agent r1 did not stop its robot"
        finish_run r1
        last_command_zero r1 ;;
      world-lost)
        kill -KILL "${pid_of[world]}"
        wait_exit world 5
        for r in r1 r2; do
          wait_exit "agent $r" 10
          [ "$rc" -eq 4 ] || fail "agent $r exited $rc after the world was killed, not 4"
        done
        wait_exit planner 10
        kill -TERM "${pid_of[sim]}"; wait_exit sim 10; [ "$rc" -eq 0 ] || fail "vantage_ros2_sim exited $rc"
        last_command_zero r1
        last_command_zero r2 ;;
      odometry-stops)
        kill -USR1 "${pid_of[sim]}"
        wait_exit "agent r1" 10
        [ "$rc" -eq 1 ] || fail "agent r1 exited $rc when its odometry stopped, not 1"
        grep -q "odometry on rt/r1/odom stale for more than two steps" "$work/agent-r1.log" || fail "agent r1 did not say its odometry was stale"
        finish_run r1
        last_command_zero r1 ;;
      bad-odometry)
        kill -USR1 "${pid_of[sim]}"
        wait_exit "agent r1" 60
        [ "$rc" -eq 0 ] || fail "agent r1 exited $rc during a flood of bad odometry"
        finish_run
        for why in "a position or orientation is not finite" "the pose jumps" "in the future"; do
          n=$(grep -c "rejected a sample of rt/r1/odom: .*$why" "$work/agent-r1.log" || true)
          [ "$n" -eq 1 ] || fail "agent r1 logged '$why' $n times, not once"
        done
        rejected=$(sed -n 's/.* \([0-9][0-9]*\) samples\{0,1\} rejected.*/\1/p' "$work/agent-r1.log" | tail -n1)
        [ -n "$rejected" ] && [ "$rejected" -ge 10 ] || fail "agent r1 counted ${rejected:-no} rejected samples: $(grep -i reject "$work/agent-r1.log" | tail -n2)"
        steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
        [ "$(jq -c 'select(any(.robots[]; .id == "r1"))' "$record" | wc -l)" -eq $((steps + 1)) ] || fail "r1 is not in every line"
        echo "agent r1 rejected $rejected bad odometry samples" ;;
    esac ;;
  robot-io-flag)
    sed 's/io: ros2, //' "$scenario" >"$work/simulated.yaml"
    sed 's/id: r1, io: ros2,/id: r1, io: ros2, ros_namespace: \/fleet\/r1,/' "$scenario" >"$work/sim-fleet.yaml"
    common=(--scenario "$work/simulated.yaml" --domain "$domain" --realtime)
    "$bin/vantage_ros2_sim" --scenario "$work/sim-fleet.yaml" --domain "$domain" --robot r1 >"$work/sim.out" 2>"$work/sim.log" &
    pid_of[sim]=$!
    "$bin/vantage_world" "${common[@]}" --out "$work/dds" >"$work/world.out" 2>"$work/world.log" &
    pid_of[world]=$!
    "$bin/vantage_planner" "${common[@]}" >"$work/planner.out" 2>"$work/planner.log" &
    pid_of[planner]=$!
    "$bin/vantage_agent" "${common[@]}" --robot r1 --robot-io ros2 --ros-namespace /fleet/r1 \
      >"$work/agent-r1.out" 2>"$work/agent-r1.log" &
    pid_of["agent r1"]=$!
    "$bin/vantage_agent" "${common[@]}" --robot r2 >"$work/agent-r2.out" 2>"$work/agent-r2.log" &
    pid_of["agent r2"]=$!
    scenario="$work/simulated.yaml"
    wait_exit "agent r1" 60; [ "$rc" -eq 0 ] || fail "agent r1 exited $rc"
    finish_run
    grep -q "ROS 2 robot 'r1': odometry on rt/fleet/r1/odom" "$work/agent-r1.log" || fail "agent r1 did not use /fleet/r1"
    [ "$(jq -c 'select(any(.robots[]; .id == "r1" and .measured == true))' "$record" | wc -l)" -eq "$(wc -l <"$record")" ] ||
      fail "r1's poses are not all marked measured"
    [ "$(jq -c 'select(any(.robots[]; .id == "r2" and .measured == true))' "$record" | wc -l)" -eq 0 ] ||
      fail "r2's (simulated) poses are marked measured" ;;
  no-odometry)
    set +e
    "$bin/vantage_agent" "${common[@]}" --robot r1 --startup-timeout 2 >"$work/agent-r1.out" 2>"$work/agent-r1.log"
    rc=$?; set -e
    [ "$rc" -eq 1 ] || fail "agent r1 without odometry exited $rc, not 1"
    grep -q "no odometry of robot 'r1' on DDS topic rt/r1/odom (ROS 2 topic /r1/odom) within the startup timeout of 2 s" \
      "$work/agent-r1.log" || fail "agent r1 did not name its odometry topic" ;;
  lockstep)
    for argv in "vantage_world --scenario $scenario --domain $domain --out $work/dds" \
                "vantage_planner --scenario $scenario --domain $domain" \
                "vantage_agent --scenario $scenario --domain $domain --robot r1" \
                "vantage run --scenario $scenario --domain $domain --out $work/run"; do
      set +e; $bin/$argv >"$work/out.log" 2>&1; rc=$?; set -e
      [ "$rc" -eq 2 ] || { cat "$work/out.log"; fail "'$argv' without --realtime exited $rc, not 2"; }
      grep -q "is a ROS 2 robot (io: ros2), which runs in real time only" "$work/out.log" || { cat "$work/out.log"; fail "'$argv' did not say why"; }
    done ;;
  *) echo "ros2_faults.sh: unknown case '$case'"; exit 2 ;;
esac
echo PASS
