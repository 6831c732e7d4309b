#!/usr/bin/env bash
# Ros2.CycloneRobot: a second vendor in a real-time run with ROS 2 robots (docs/ros2.md).
# vantage_ros2_sim (Fast DDS) plays r1; cyclone_ros2_robot (Cyclone DDS, C, types from
# idl/ros2 by idlc) plays r2 and subscribes r2's cmd_vel and the mission mirror (vantage
# run --ros2). Asserts: the run completes (exit 0) and vantage check --realtime accepts it;
# r2 is in every line and moved; the Cyclone robot got moving commands and its last one is a
# zero Twist; it received the mirror's poses of r2 (the last one the record's last pose of
# r2) and its markers.
#   cyclone_robot.sh <bin dir> <cyclone_ros2_robot> <scenario> <domain> <work dir>
set -euo pipefail
bin="$1"; robot="$2"; scenario="$3"; domain="$4"; work="$5"
rm -rf "$work"; mkdir -p "$work"
record="$work/ros2/run.jsonl"
source "$(dirname "${BASH_SOURCE[0]}")/../integration/processes.sh"  # pid_of, alive, cleanup, fail, wait_exit

cat >"$work/cyclone-localhost.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
XML
export CYCLONEDDS_URI="file://$work/cyclone-localhost.xml"

# r2 of the scenario: pose [0, 15, 0], range 20, fov pi; substeps of 0.1 s / 10.
CYCLONEDDS_URI="$CYCLONEDDS_URI" "$robot" "$domain" r2 0 15 0 0.01 20 3.141592653589793 t1:10:5 t2:18:12 \
  >"$work/cyclone.out" 2>"$work/cyclone.log" &
pid_of[cyclone]=$!
"$bin/vantage_ros2_sim" --scenario "$scenario" --domain "$domain" --robot r1 >"$work/sim.out" 2>"$work/sim.log" &
pid_of[sim]=$!
"$bin/vantage" run --realtime --ros2 --scenario "$scenario" --domain "$domain" --out "$work/ros2" >"$work/run.log" 2>&1 ||
  fail "vantage run --realtime --ros2 with a Cyclone DDS robot exited $?"
sleep 0.5  # the last mirror samples and the final zero Twist reach the Cyclone robot
kill -TERM "${pid_of[cyclone]}" "${pid_of[sim]}"
wait_exit cyclone 10; [ "$rc" -eq 0 ] || fail "cyclone_ros2_robot exited $rc"
wait_exit sim 10; [ "$rc" -eq 0 ] || fail "vantage_ros2_sim exited $rc"
cat "$work/cyclone.out"

"$bin/vantage" check --realtime --scenario "$scenario" --record "$record" || fail "vantage check --realtime refused the record"
steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
[ "$(jq -c 'select(any(.robots[]; .id == "r2"))' "$record" | wc -l)" -eq $((steps + 1)) ] || fail "r2 is not in every line"
read -r _ commands _ moving _ speed omega < <(sed -n 's/^commands/commands/p' "$work/cyclone.out")
[ "$moving" -gt 10 ] || fail "the Cyclone robot got $moving moving commands"
awk -v v="$speed" -v w="$omega" 'BEGIN { exit !(v == 0 && w == 0) }' || fail "its last command is $speed $omega, not zero"
read -r _ _ poses _ mx my _ markers < <(sed -n 's/^mirror/mirror/p' "$work/cyclone.out")
[ "$poses" -gt 10 ] && [ "$markers" -gt 10 ] || fail "the Cyclone robot got $poses mirror poses and $markers marker arrays"
last=$(tail -n1 "$record" | jq -r '.robots[] | select(.id == "r2") | "\(.pose[0]) \(.pose[1])"')
awk -v a="$mx $my" -v b="$last" 'BEGIN { split(a, p); split(b, q); exit !((p[1] - q[1])^2 + (p[2] - q[2])^2 < 1e-12) }' ||
  fail "the mirror's last pose of r2 ($mx $my) is not the record's ($last)"
moved=$(jq -s '[.[0], .[-1]] | map(.robots[] | select(.id == "r2") | .pose) |
        ((.[0][0] - .[1][0]) * (.[0][0] - .[1][0]) + (.[0][1] - .[1][1]) * (.[0][1] - .[1][1])) | sqrt' "$record")
awk -v m="$moved" 'BEGIN { exit !(m > 1.0) }' || fail "r2 moved only $moved m"
echo "r2 (Cyclone DDS) moved $moved m; $commands commands, $poses mirror poses, $markers marker arrays"
echo PASS
