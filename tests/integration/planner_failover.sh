#!/usr/bin/env bash
# Run.PlannerKilled / Run.PlannerRestarted: the planner process dies (SIGKILL) mid-run; the
# mission goes on (docs/protocol.md, "Planner failover").
#
# The processes are started by hand (world, planner, one agent per robot; all on the given
# domain, built-in localhost-only profile), as on real robots. Once the world has written
# a few record lines, the planner gets SIGKILL. Designed behaviour: its participant lease
# (1 s) expires, the world logs "planner lost at step k", revises clock(k) (a robot still
# without its plan(k) keeps to the rest of its previous plan), and the agents plan
# themselves from step k+1 on the fused state each keeps.
#
#   kill     nothing else: the agents plan to the end.
#   restart  once the world has logged the loss, a new vantage_planner is started with the
#            same arguments: it rebuilds its filter from the observation history, offers
#            its fused state, and plans again from the step after the world found it equal
#            to the agents'.
#
# Asserts:
#   * every process still running exits 0 (the new planner too); the record is complete;
#   * the world logged the loss, and (restart) the takeover; its "planned by step" line
#     equals the record's plan.by, line by line: planner 0..k-1, held (or mixed, if the
#     planner died while sending its plans) at k, agents from k+1, (restart) planner again
#     from the takeover to the end;
#   * the lines before the kill are those of `vantage sim` (timings aside);
#   * `vantage check` accepts the record: poses, filter, and every plan as its maker would
#     make it (the planner's jointly optimal, the agents' optimal alone, held ones the
#     previous plan shifted), which proves the restarted planner's plans optimal on the
#     recorded state.
#
#   planner_failover.sh <bin dir> <scenario> <domain> <work dir> <kill|restart> <robot ids...>
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; what="$5"; shift 5
case "$what" in kill|restart) ;; *) echo "planner_failover.sh: bad mode '$what'"; exit 2;; esac
robots=("$@")
kill_after_lines=20
rm -rf "$work"; mkdir -p "$work"
record="$work/dds/run.jsonl"
common=(--scenario "$scenario" --domain "$domain")

source "$(dirname "${BASH_SOURCE[0]}")/processes.sh"  # pid_of, alive, cleanup, fail, wait_exit
# wait_for FILE PATTERN TIMEOUT_S: until the extended regex PATTERN is in FILE.
wait_for() {
  local deadline=$((SECONDS + $3))
  until grep -Eq "$2" "$1" 2>/dev/null; do
    [ "$SECONDS" -lt "$deadline" ] || return 1
    alive "${pid_of[world]}" || return 1
    sleep 0.01
  done
}

steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
[ -n "$steps" ] || fail "no 'steps:' in $scenario"

start_mission "${robots[@]}"

wait_for_lines "$kill_after_lines"
lines_at_kill=$(wc -l <"$record")
kill -KILL "${pid_of[planner]}"
echo "killed the planner (SIGKILL) after $lines_at_kill of $((steps + 1)) record lines"
wait_exit planner 5
[ "$rc" -eq 137 ] || fail "the planner did not die of SIGKILL (status $rc)"

if [ "$what" = restart ]; then
  wait_for "$work/world.log" "planner lost at step [0-9]+" 30 || fail "the world did not log the planner's loss"
  "$bin/vantage_planner" "${common[@]}" >"$work/planner2.out" 2>"$work/planner2.log" &
  pid_of[planner2]=$!
  echo "started a new planner after $(wc -l <"$record") record lines"
fi

wait_exit world 120
[ "$rc" -ne 124 ] || fail "the world did not finish within 120 s of the kill (hang?)"
[ "$rc" -eq 0 ] || fail "the world exited with $rc after the planner was killed"
survivors=("${robots[@]/#/agent }")
[ "$what" = restart ] && survivors+=(planner2)
for name in "${survivors[@]}"; do
  wait_exit "$name" 15
  [ "$rc" -ne 124 ] || fail "$name did not finish within 15 s of the world"
  [ "$rc" -eq 0 ] || fail "$name exited with $rc"
done

n=$(wc -l <"$record")
[ "$n" -eq $((steps + 1)) ] || fail "the record has $n lines, expected $((steps + 1))"

# Who planned each line, from the record: the plan.by values, "planner" without one.
by_line=$(jq -r 'select(.plan != null) | (.plan.by // {}) | [.[]] | unique |
  if length == 0 then "planner" elif length > 1 then "mixed" elif .[0] == "agent" then "agents" else .[0] end' \
  "$record" | tr '\n' ' ')
# As runs: "planner 0-19 held 20 agents 21-1499 ..." (the world's summary without commas).
runs=$(awk '{ for (i = 1; i <= NF; ++i) { if ($i != by) { if (by != "") printf "%s %s%s ", by, from, (i - 2 > from ? "-" (i - 2) : ""); by = $i; from = i - 1 } }
             printf "%s %s%s", by, from, (NF - 1 > from ? "-" (NF - 1) : "") }' <<<"$by_line")
echo "planned by step (record): $runs"
grep -E "planner lost at step [0-9]+" "$work/world.log" || fail "the world did not log the planner's loss"
summary=$(sed -n 's/.*planned by step: //p' "$work/world.log" | tr -d ',')
[ "$summary" = "$runs" ] || fail "the world's summary '$summary' is not the record's '$runs'"
lost_at=$(sed -n 's/.*planner lost at step \([0-9][0-9]*\).*/\1/p' "$work/world.log" | head -n 1)
[ "$lost_at" -ge $((lines_at_kill - 1)) ] || fail "the planner was lost at step $lost_at, before the kill"
case "$what" in
  kill) pattern="^planner 0-$((lost_at - 1)) (held|mixed) $lost_at agents $((lost_at + 1))-$((steps - 1))$" ;;
  restart)
    grep -E "the planner's fused state of step [0-9]+ equals the agents': it plans again from step [0-9]+" \
      "$work/world.log" || fail "the world did not hand the planning back to the new planner"
    back=$(sed -n "s/.*it plans again from step \([0-9][0-9]*\).*/\1/p" "$work/world.log" | head -n 1)
    grep -q "joined the run at step" "$work/planner2.log" || fail "the new planner did not log joining the run"
    pattern="^planner 0-$((lost_at - 1)) (held|mixed) $lost_at agents $((lost_at + 1))-$((back - 1)) planner $back-$((steps - 1))$" ;;
esac
[[ "$runs" =~ $pattern ]] || fail "who planned which steps: '$runs' does not match '$pattern'"

# Before the kill, the run is the in-process one.
"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet >"$work/sim.log" 2>&1 || {
  cat "$work/sim.log"; fail "vantage sim exited non-zero"; }
strip='del(.plan.seconds?)'
cmp -s <(head -n "$lost_at" "$record" | jq -c "$strip") <(head -n "$lost_at" "$work/sim/run.jsonl" | jq -c "$strip") ||
  fail "lines 0..$((lost_at - 1)) differ from the in-process run"

"$bin/vantage" check --scenario "$scenario" --record "$record" >"$work/check.log" 2>&1 || {
  cat "$work/check.log"; fail "vantage check fails on the record of the run with the planner killed"; }
"$(dirname "$0")/mcap_check.sh" "$(dirname "$record")/run.mcap" "$record" || fail "the run's MCAP file fails the reference reader"
cat "$work/check.log"
echo "PASS"
