#!/usr/bin/env bash
# Ros2.Mission: a real-time mission with every agent driving a ROS 2 robot (io: ros2) played
# by vantage_ros2_sim over plain DDS (rt/<ns>/odom, bearings, cmd_vel; docs/ros2.md):
#   * vantage run --realtime completes (exit 0), every robot in every line, its poses marked
#     measured; vantage check --realtime accepts the record (and refuses it without the
#     marks: the poses are odometry, not the motion model's);
#   * every robot moved (it followed its cmd_vel) and received commands;
#   * its final lambda_min is within 15 % of the same scenario with simulated bodies (both
#     printed; why they are not equal: docs/ros2.md, vantage_ros2_sim).
#   ros2_mission.sh <bin dir> <scenario> <domain> <work dir>
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"
record="$work/ros2/run.jsonl"
source "$(dirname "${BASH_SOURCE[0]}")/processes.sh"  # pid_of, alive, cleanup, fail, wait_exit

"$bin/vantage_ros2_sim" --scenario "$scenario" --domain "$domain" >"$work/sim.out" 2>"$work/sim.log" &
pid_of[sim]=$!
"$bin/vantage" run --realtime --scenario "$scenario" --domain "$domain" --out "$work/ros2" >"$work/run.log" 2>&1 ||
  { cp "$work/run.log" "$work/run-failed.log"; fail "vantage run --realtime with ROS 2 robots exited $?"; }
kill -TERM "${pid_of[sim]}"; wait_exit sim 10
[ "$rc" -eq 0 ] || fail "vantage_ros2_sim exited $rc"

"$bin/vantage" check --realtime --scenario "$scenario" --record "$record" >"$work/check.log" 2>&1 ||
  { cat "$work/check.log"; fail "vantage check --realtime refused the record"; }
cat "$work/check.log"
# The poses are odometry, not the motion model's: without the mark the same record fails.
sed 's/,"measured":true//g' "$record" >"$work/unmarked.jsonl"
if "$bin/vantage" check --realtime --scenario "$scenario" --record "$work/unmarked.jsonl" >"$work/unmarked.log" 2>&1; then
  fail "vantage check accepted the record with its measured marks removed: the poses followed the motion model exactly"
fi
grep -q "does not follow the motion model" "$work/unmarked.log" || fail "the unmarked record failed for another reason"
steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
[ "$(wc -l <"$record")" -eq $((steps + 1)) ] || fail "the record has $(wc -l <"$record") lines, not $((steps + 1))"
unmeasured=$(jq -c '[.robots[] | select(.measured != true)] | length' "$record" | sort -u)
[ "$unmeasured" = 0 ] || fail "a robot pose of the record is not marked measured"
grep -q "ROS 2 endpoints: participant 'vantage-ros2/agent/r1'.*dynamic endpoint discovery" "$work/run.log" ||
  fail "the agent did not say which discovery its ROS 2 endpoints use"
for r in $(jq -r '.robots[].id' <(head -n1 "$record")); do
  moved=$(jq -s --arg r "$r" '[.[0], .[-1]] | map(.robots[] | select(.id == $r) | .pose) |
          ((.[0][0] - .[1][0]) * (.[0][0] - .[1][0]) + (.[0][1] - .[1][1]) * (.[0][1] - .[1][1])) | sqrt' "$record")
  awk -v m="$moved" 'BEGIN { exit !(m > 1.0) }' || fail "robot $r moved only $moved m"
  grep -q "robot '$r': [1-9][0-9]* commands received" "$work/sim.log" || fail "the simulator got no command for $r"
done

# The same scenario with simulated bodies.
sed 's/io: ros2, //' "$scenario" >"$work/simulated.yaml"
"$bin/vantage" run --realtime --scenario "$work/simulated.yaml" --domain "$domain" --out "$work/simulated" --quiet \
  >"$work/simulated.log" 2>&1 || fail "vantage run --realtime with simulated bodies exited $?"
lambda_min() {  # the smallest information eigenvalue over the targets of the last line
  tail -n1 "$1" | jq '[.targets[].information | ((.[0] + .[2]) / 2 - ((((.[0] - .[2]) / 2) | . * .) + .[1] * .[1] | sqrt))] | min'
}
ros=$(lambda_min "$record"); sim=$(lambda_min "$work/simulated/run.jsonl")
echo "final lambda_min: ROS 2 robots $ros, simulated bodies $sim"
awk -v a="$ros" -v b="$sim" 'BEGIN { d = (a - b) / b; if (d < 0) d = -d; printf "relative difference %.2f %%\n", 100 * d; exit !(d <= 0.15) }' ||
  fail "final lambda_min of the ROS 2 run is not within 15 % of the simulated one"
echo PASS
