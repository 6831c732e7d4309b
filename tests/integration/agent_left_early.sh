#!/usr/bin/env bash
# Run.AgentLeftBeforeStepZero[RealTime]: an agent that announced its robot and leaves before
# step 0 is no robot of the mission (docs/failures.md, "A robot never announces itself").
# Processes started by hand, as on real robots: a world with a short startup timeout, the
# planner, the agents of r1 and r2 of a three-robot scenario (r3 never starts). r1's agent is
# killed once the world has its description; the world says so, starts without r1 and r3
# after its startup timeout and completes the mission with r2: exit 0, every line without r1,
# a record `vantage check` accepts. Then the same with no robot left (r2 not started): the
# world fails at the startup timeout (exit 1) instead of waiting out the step timeout at step 0.
#
#   agent_left_early.sh <bin dir> <scenario> <domain> <work dir> [--realtime]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1" scenario="$2" domain="$3" work="$4" timing="${5:-}"
rm -rf "$work"
mkdir -p "$work"
sed 's/^steps:.*/steps: 6/; s/^step_duration:.*/step_duration: 0.1/' "$scenario" >"$work/scenario.yaml"
flags=()
check_flags=()
[ "$timing" = --realtime ] && flags=(--realtime) && check_flags=(--realtime)
run_id="left-early-$domain-$$"
trap 'kill_run "$run_id"' EXIT

# one_try NAME ROBOTS...: starts the world, planner and the agents of ROBOTS; kills r1's agent
# once the world has its description; waits for the world. Sets world_rc.
one_try() {
  local name="$1"
  shift
  local dir="$work/$name"
  mkdir -p "$dir"
  local common=(--scenario "$work/scenario.yaml" --domain "$domain" --run-id "$run_id-$name" "${flags[@]}")
  "$bin/vantage_world" "${common[@]}" --out "$dir/dds" --startup-timeout 4 >"$dir/world.out" 2>"$dir/world.log" &
  local world=$!
  "$bin/vantage_planner" "${common[@]}" >"$dir/planner.out" 2>"$dir/planner.log" &
  local robot agent_r1=""
  for robot in "$@"; do
    "$bin/vantage_agent" "${common[@]}" --robot "$robot" >"$dir/agent-$robot.out" 2>"$dir/agent-$robot.log" &
    [ "$robot" = r1 ] && agent_r1=$!
  done
  sleep 2  # discovery: the world has r1's description (transient-local) well before this
  kill -KILL "$agent_r1"
  wait_pid "$world" 40
  world_rc=$rc
  [ "$world_rc" -ne 124 ] || fail "$name: the world still runs 40 s after the start"
  grep -Fq "the agent of 'r1' left before step 0" "$dir/world.log" ||
    fail "$name: the world did not say r1's agent left before step 0 ($(tail -n 3 "$dir/world.log"))"
  kill_run "$run_id-$name"
}

one_try one-left r1 r2
[ "$world_rc" -eq 0 ] || fail "one-left: the world exited $world_rc, expected 0 (r2 completes the mission)"
record="$work/one-left/dds/run.jsonl"
lines=$(wc -l <"$record")
[ "$lines" -eq 7 ] || fail "one-left: $lines record lines, expected 7"
if grep -q '"id":"r1"' "$record"; then fail "one-left: r1 is in the record although it left before step 0"; fi
"$bin/vantage" check --scenario "$work/scenario.yaml" --record "$record" "${check_flags[@]}" >"$work/check.log" 2>&1 ||
  fail "one-left: vantage check rejects the record: $(tail -n 3 "$work/check.log")"
echo "one left: r1's agent left before step 0, r2 completed the mission, exit 0, the record checked"

one_try none-left r1
[ "$world_rc" -eq 1 ] || fail "none-left: the world exited $world_rc, expected 1"
grep -Fq "no robot announced itself within the startup timeout" "$work/none-left/world.log" ||
  fail "none-left: the world did not name the startup timeout"
echo "none left: the world failed at its startup timeout (exit 1), not at the step timeout"
