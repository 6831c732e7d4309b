#!/usr/bin/env bash
# Run.WorldKilled / Run.WorldStalled / Run.NoWorld: the planner and the agents never wait
# forever for a world (docs/failures.md). The processes are started by hand, as on real
# robots, with a run id of the test's own.
#
#   world_lost.sh <bin dir> <scenario> <domain> <work dir> <killed|stalled|absent> <robot ids...>
#
#   killed   world, planner and agents run a long mission; the world gets SIGKILL mid-run:
#            the planner and every agent exit 4 with "the world was lost";
#   stalled  the same with SIGSTOP (the world's process hangs, its lease runs out): the
#            same exit 4 and message;
#   absent   a planner and an agent are started with no world: each exits 7 after its
#            --startup-timeout (1 s here) with "no world of run '<id>' on DDS domain <d>";
#   stalled-at-start  the world waits for the last robot; meanwhile it gets SIGSTOP for
#            2.5 s (its lease runs out, as under the load of a large secured start-up), then
#            SIGCONT, then the last agent starts: the others waited for the world to be seen
#            again ("before the mission began"), and the mission runs to its end, exit 0.
# The bounds below (20 s) only keep a hang from blocking the suite; the detection times
# are measured by bench/failure_detection.sh.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; mode="$5"; shift 5
robots=("$@")
case "$mode" in killed|stalled|absent|stalled-at-start) ;; *) echo "world_lost.sh: bad mode '$mode'"; exit 2 ;; esac
rm -rf "$work"; mkdir -p "$work"
run_id="world-lost-$domain-$$"
common=(--scenario "$scenario" --domain "$domain" --run-id "$run_id")
declare -A pid_of=()
cleanup() {
  for p in "${pid_of[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
  kill_run "$run_id"
}
trap cleanup EXIT
[ "${#robots[@]}" -gt 0 ] || fail "no robot ids given"

if [ "$mode" != absent ]; then
  "$bin/vantage_world" "${common[@]}" --out "$work/dds" >"$work/world.out" 2>"$work/world.log" &
  pid_of[world]=$!
fi
others=()
if [ "$mode" = stalled-at-start ]; then
  "$bin/vantage_planner" "${common[@]}" >"$work/planner.out" 2>"$work/planner.log" &
  pid_of[planner]=$!; others+=(planner)
  last="${robots[-1]}"
  for r in "${robots[@]}"; do
    [ "$r" = "$last" ] && break
    "$bin/vantage_agent" "${common[@]}" --robot "$r" >"$work/agent-$r.out" 2>"$work/agent-$r.log" &
    pid_of["agent-$r"]=$!; others+=("agent-$r")
  done
  sleep 2  # the planner and the agents have seen the world, which waits for the last robot
  kill -STOP "${pid_of[world]}"
  sleep 2.5
  kill -CONT "${pid_of[world]}"
  echo "world stopped for 2.5 s before the mission began"
  "$bin/vantage_agent" "${common[@]}" --robot "$last" >"$work/agent-$last.out" 2>"$work/agent-$last.log" &
  pid_of["agent-$last"]=$!; others+=("agent-$last")
  for name in world "${others[@]}"; do
    wait_pid "${pid_of[$name]}" 60
    [ "$rc" -ne 124 ] || fail "$name still running 60 s after the world was stopped and resumed"
    [ "$rc" -eq 0 ] || fail "$name exited with $rc, expected 0 (the world was only stalled before the mission)"
  done
  for name in planner "agent-${robots[0]}"; do
    grep -Fq "before the mission began" "$work/$name.log" || fail "$name did not say it waited for the world"
    grep -Fq "is seen again" "$work/$name.log" || fail "$name did not say the world was seen again"
    echo "$name: $(grep -F "before the mission began" "$work/$name.log" | head -n 1)"
  done
  steps=$(grep -E '^steps:' "$scenario" | head -n 1 | awk '{print $2}')
  lines=$(wc -l <"$work/dds/run.jsonl")
  [ "$lines" -eq $((steps + 1)) ] || fail "the record has $lines lines, expected $((steps + 1))"
  "$bin/vantage" check --scenario "$scenario" --record "$work/dds/run.jsonl" >"$work/check.log" 2>&1 ||
    fail "vantage check refuses the record: $(tail -n 3 "$work/check.log")"
  echo "PASS"
  exit 0
fi
"$bin/vantage_planner" "${common[@]}" --startup-timeout 1 >"$work/planner.out" 2>"$work/planner.log" &
pid_of[planner]=$!; others+=(planner)
for r in "${robots[@]}"; do
  "$bin/vantage_agent" "${common[@]}" --startup-timeout 1 --robot "$r" >"$work/agent-$r.out" 2>"$work/agent-$r.log" &
  pid_of["agent-$r"]=$!; others+=("agent-$r")
  [ "$mode" = absent ] && break  # one agent is enough to show it
done

expected=4
message="the world was lost"
if [ "$mode" = absent ]; then
  expected=7
  message="no world of run '$run_id' on DDS domain $domain within the startup timeout of 1 s"
else
  wait_lines "$work/dds/run.jsonl" 5 60 || fail "the world wrote fewer than 5 record lines in 60 s"
  if [ "$mode" = killed ]; then kill -KILL "${pid_of[world]}"; else kill -STOP "${pid_of[world]}"; fi
  echo "world $mode (pid ${pid_of[world]}) after $(wc -l <"$work/dds/run.jsonl") record lines"
fi

for name in "${others[@]}"; do
  wait_pid "${pid_of[$name]}" 20
  [ "$rc" -ne 124 ] || fail "$name still running 20 s after the world was $mode"
  [ "$rc" -eq "$expected" ] || fail "$name exited with $rc, expected $expected"
  grep -Fq "$message" "$work/$name.log" || fail "$name did not say: $message"
  echo "$name exited with $rc: $(grep -F "$message" "$work/$name.log" | head -n 1)"
done
echo "PASS"
