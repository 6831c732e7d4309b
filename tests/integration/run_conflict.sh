#!/usr/bin/env bash
# Run.SecondWorldRefused: processes of one run id never mix with another world, agent or
# run (docs/protocol.md, "Runs"; docs/failures.md). Processes started by hand on one domain:
#
#   1. run X (world, planner, agents) runs a long mission;
#   2. a second world with run id X starts on the same domain: it exits 6, saying another
#      'world' of run X is there; so does a second agent of a robot of run X;
#   3. run X goes on untouched: the refused processes coming and going is no loss of its
#      world (no agent exits 4) and no robot of it is dropped;
#   4. a world of another run id on the same domain is not refused, and no robot of run X
#      announces itself to it (partitions): after --startup-timeout 1 it exits 1 with "no
#      robot announced itself";
#   5. run X is then stopped with SIGTERM: every process exits 130, and every robot is in
#      every record line written.
#
#   run_conflict.sh <bin dir> <long scenario> <domain> <work dir> <robot ids...>
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; shift 4
robots=("$@")
rm -rf "$work"; mkdir -p "$work"
run_x="conflict-x-$domain-$$"
run_y="conflict-y-$domain-$$"
trap 'kill_run "$run_x"; kill_run "$run_y"' EXIT
record="$work/x/run.jsonl"
start() {  # start NAME PROGRAM ARGS...: background process logging to $work/NAME.log
  local name="$1" program="$2"; shift 2
  "$bin/$program" --scenario "$scenario" --domain "$domain" "$@" >"$work/$name.out" 2>"$work/$name.log" &
  pid_of[$name]=$!
}
declare -A pid_of=()
start world vantage_world --run-id "$run_x" --out "$work/x"
start planner vantage_planner --run-id "$run_x"
for r in "${robots[@]}"; do start "agent-$r" vantage_agent --run-id "$run_x" --robot "$r"; done
wait_lines "$record" 5 60 || fail "run $run_x wrote fewer than 5 record lines in 60 s"

# 2. Same run id, same names: refused.
start world2 vantage_world --run-id "$run_x" --out "$work/x2"
start agent2 vantage_agent --run-id "$run_x" --robot "${robots[0]}"
for name in world2 agent2; do
  wait_pid "${pid_of[$name]}" 20
  [ "$rc" -ne 124 ] || fail "the second $name of run $run_x is still running after 20 s"
  [ "$rc" -eq 6 ] || fail "the second $name of run $run_x exited with $rc, expected 6"
  echo "$name: $(grep -E "refusing to start" "$work/$name.log" || true)"
done
grep -Fq "another 'world' of run '$run_x' is already on DDS domain $domain: refusing to start" "$work/world2.log" ||
  fail "the second world did not say why it refused"
grep -Fq "another 'agent/${robots[0]}' of run '$run_x' is already on DDS domain $domain: refusing to start" \
  "$work/agent2.log" || fail "the second agent did not say why it refused"
[ ! -e "$work/x2/run.jsonl" ] || [ ! -s "$work/x2/run.jsonl" ] || fail "the refused world wrote a record"

# 3. Run X goes on: more lines, everybody alive.
lines=$(wc -l <"$record")
wait_lines "$record" $((lines + 20)) 60 || fail "run $run_x stopped writing its record after the refusals"
for name in world planner "${robots[@]/#/agent-}"; do
  alive "${pid_of[$name]}" || fail "$name of run $run_x ended after the second world was refused"
done

# 4. Another run on the same domain is not refused and sees none of run X's robots.
start world_y vantage_world --run-id "$run_y" --out "$work/y" --startup-timeout 1
wait_pid "${pid_of[world_y]}" 20
[ "$rc" -eq 1 ] || fail "the world of run $run_y exited with $rc, expected 1 (no robot of its own run)"
grep -Fq "no robot announced itself within the startup timeout" "$work/world_y.log" ||
  fail "the world of run $run_y did not say that no robot announced itself"
grep -q "refusing" "$work/world_y.log" && fail "the world of run $run_y was refused"

# 5. Stop run X; nobody saw a loss.
for name in world planner "${robots[@]/#/agent-}"; do kill -TERM "${pid_of[$name]}"; done
for name in world planner "${robots[@]/#/agent-}"; do
  wait_pid "${pid_of[$name]}" 20
  [ "$rc" -eq 130 ] || fail "$name of run $run_x exited with $rc after SIGTERM, expected 130"
done
! grep -q "lost" "$work"/world.log "$work"/planner.log "$work"/agent-*.log || fail "run $run_x logged a loss"
n=$(wc -l <"$record")
for r in "${robots[@]}"; do
  present=$(jq -r --arg id "$r" 'select(any(.robots[]; .id == $id)) | .k' "$record" | wc -l)
  [ "$present" -eq "$n" ] || fail "robot $r is in $present of the $n record lines of run $run_x"
done
echo "run $run_x: $n record lines, every robot in each"
echo "PASS"
