#!/usr/bin/env bash
# Run.PlannerAbsent: a centralised run whose planner never appears (it died before the world
# ever saw it, or was never started; docs/protocol.md, "Start-up"). The world, started by
# hand with --startup-timeout 2, and the agents only. Designed behaviour: once every robot
# has announced itself, step 0 waits for the planner up to the startup timeout, then the
# world logs "no planner appeared within the startup timeout of 2 s: the agents plan every
# step" and the agents plan (as after planner failover). Asserts:
#   * the world and every agent exit 0, and the record is complete;
#   * every plan of the record is the agents' (plan.by "agent" for every robot);
#   * `vantage check` accepts the record.
#
#   planner_absent.sh <bin dir> <scenario> <domain> <work dir> <robot ids...>
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; shift 4
robots=("$@")
rm -rf "$work"; mkdir -p "$work"
record="$work/dds/run.jsonl"
common=(--scenario "$scenario" --domain "$domain")
source "$(dirname "${BASH_SOURCE[0]}")/processes.sh"  # pid_of, alive, cleanup, fail, wait_exit

steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
"$bin/vantage_world" "${common[@]}" --startup-timeout 2 --out "$work/dds" >"$work/world.out" 2>"$work/world.log" &
pid_of[world]=$!
for r in "${robots[@]}"; do
  "$bin/vantage_agent" "${common[@]}" --robot "$r" >"$work/agent-$r.out" 2>"$work/agent-$r.log" &
  pid_of["agent $r"]=$!
done
wait_exit world 60
[ "$rc" -ne 124 ] || fail "the world did not finish within 60 s without a planner (hang?)"
[ "$rc" -eq 0 ] || fail "the world exited with $rc without a planner"
for r in "${robots[@]}"; do
  wait_exit "agent $r" 15
  [ "$rc" -eq 0 ] || fail "agent $r exited with $rc"
done
grep -F "no planner appeared within the startup timeout of 2 s: the agents plan every step" "$work/world.log" ||
  fail "the world did not say that no planner appeared"
n=$(wc -l <"$record")
[ "$n" -eq $((steps + 1)) ] || fail "the record has $n lines, expected $((steps + 1))"
not_agents=$(jq -r 'select(.plan != null) | select([(.plan.by // {})[]] | unique != ["agent"]) | .k' "$record" | wc -l)
[ "$not_agents" -eq 0 ] || fail "$not_agents plans of the record are not the agents'"
"$bin/vantage" check --scenario "$scenario" --record "$record" >"$work/check.log" 2>&1 || {
  cat "$work/check.log"; fail "vantage check fails on the record of the run without a planner"; }
"$(dirname "$0")/mcap_check.sh" "$(dirname "$record")/run.mcap" "$record" || fail "the run's MCAP file fails the reference reader"
cat "$work/check.log"
echo "PASS"
