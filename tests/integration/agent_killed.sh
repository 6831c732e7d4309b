#!/usr/bin/env bash
# Run.AgentKilled*: one agent process dies (SIGKILL) mid-run; the mission goes on without it.
#
# The processes are started by hand here, as on real robots (world, planner, one agent per
# robot; all on the given domain, built-in localhost-only profile), so that the test can
# pause the world or the planner to choose the moment of the kill; the same loss under
# `vantage run` is Run.LauncherAgentKilled (launcher_loss.sh). Once the world has written a few record lines, the victim agent
# gets SIGKILL. Designed behaviour (sim_world/src/world_node.cpp): its participant lease
# (1 s) expires, the world removes it from the live set, logs "robot 'X' lost at step k"
# and completes the mission with the others; the record lacks it from the step after.
#
# When the kill lands:
#   after-lines    right after the world has written a few lines (wherever the victim is
#                  in its step then: racy by nature, like a real crash);
#   between-steps  the world is paused (SIGSTOP, 0.3 s, well inside every lease) so that
#                  every agent finishes its step and waits for the next clock; the victim
#                  dies after applying its control (done) and before observing again;
#   mid-step       the planner is paused (SIGSTOP, 0.3 s) so that every agent has sent its
#                  observations of the step and waits for its plan; the victim dies after
#                  reporting its observations and before applying a control.
#
# Asserts:
#   * the world exits 0, and so do the planner and the surviving agents;
#   * the record is complete: T+1 lines, k = 0..T in order;
#   * the victim appears in an unbroken prefix of the record that covers every line
#     written before the kill, and in no later line; the survivors are in every line;
#     no plan for the victim after its last line;
#   * between-steps: the victim's last line has its turn rate; mid-step: it has none (it
#     never applied one), its pose being what it reported (a run where the pause did not
#     give that moment is repeated, at most 3 attempts: see below);
#   * the world logged the loss; `vantage check` passes on the record (it replays the
#     robots present in each line).
#
#   agent_killed.sh <bin dir> <scenario> <domain> <work dir> <after-lines|between-steps|mid-step>
#                   <victim robot> <robot ids...>
set -euo pipefail
all_args=("$@")
attempt="${VANTAGE_AGENT_KILLED_ATTEMPT:-1}"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; when="$5"; victim="$6"; shift 6
case "$when" in after-lines|between-steps|mid-step) ;; *) echo "agent_killed.sh: bad <when> '$when'"; exit 2;; esac
robots=("$@")
kill_after_lines=5
rm -rf "$work"; mkdir -p "$work"
record="$work/dds/run.jsonl"
common=(--scenario "$scenario" --domain "$domain")

source "$(dirname "${BASH_SOURCE[0]}")/processes.sh"  # pid_of, alive, cleanup, fail, wait_exit

steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
[ -n "$steps" ] || fail "no 'steps:' in $scenario"

start_mission "${robots[@]}"
[ -n "${pid_of["agent $victim"]:-}" ] || fail "victim '$victim' is not among the robots ${robots[*]}"

# Kill the victim once the world has written a few record lines.
wait_for_lines "$kill_after_lines"
paused=""
case "$when" in
  between-steps) paused=world ;;
  mid-step) paused=planner ;;
esac
if [ -n "$paused" ]; then
  kill -STOP "${pid_of[$paused]}"
  sleep 0.3
fi
lines_at_kill=$(wc -l <"$record")
kill -KILL "${pid_of["agent $victim"]}"
[ -z "$paused" ] || kill -CONT "${pid_of[$paused]}"
echo "killed agent $victim (SIGKILL, $when${paused:+, $paused paused 0.3 s}) after $lines_at_kill of $((steps + 1)) record lines"
wait_exit "agent $victim" 5
[ "$rc" -eq 137 ] || fail "the victim did not die of SIGKILL (status $rc)"

wait_exit world 120
[ "$rc" -ne 124 ] || fail "the world did not finish within 120 s of the kill (hang?)"
[ "$rc" -eq 0 ] || fail "the world exited with $rc after agent $victim was killed"
for name in planner "${robots[@]/#/agent }"; do
  [ "$name" = "agent $victim" ] && continue
  wait_exit "$name" 15
  [ "$rc" -ne 124 ] || fail "$name did not finish within 15 s of the world"
  [ "$rc" -eq 0 ] || fail "$name exited with $rc"
done

# The record: complete, in order.
n=$(wc -l <"$record")
[ "$n" -eq $((steps + 1)) ] || fail "the record has $n lines, expected $((steps + 1))"
ks=$(jq -c -s '[.[].k]' "$record")
expected=$(jq -c -n "[range(0; $steps + 1)]")
[ "$ks" = "$expected" ] || fail "record steps are not 0..$steps in order: $ks"

# Presence of each robot per line: "1" present, "0" absent.
presence() { jq -r --arg id "$1" 'if any(.robots[]; .id == $id) then 1 else 0 end' "$record" | tr -d '\n'; }
victim_presence=$(presence "$victim")
echo "presence of $victim per step: $victim_presence"
[[ "$victim_presence" =~ ^1+0+$ ]] || fail "$victim is not in exactly a prefix of the record, then absent: $victim_presence"
last_with_victim=$(($(expr "$victim_presence" : '1*') - 1))
# Every line written before the kill has the victim (it was alive then), and the step in
# progress at the kill may still have its report: absent from some later line on.
[ "$last_with_victim" -ge $((lines_at_kill - 1)) ] ||
  fail "$victim is missing from line $((last_with_victim + 1)), written before the kill ($lines_at_kill lines)"
[ "$last_with_victim" -lt "$steps" ] || fail "$victim is in every line: it was never dropped"
for r in "${robots[@]}"; do
  [ "$r" = "$victim" ] && continue
  p=$(presence "$r")
  [[ "$p" =~ ^1+$ ]] || fail "survivor $r is missing from some line: $p"
done
# No control for the victim after it was dropped; the planner plans for the survivors.
bad_plans=$(jq -r --arg id "$victim" --argjson after "$last_with_victim" \
  'select(.k > $after and .plan != null and (.plan.controls | has($id))) | .k' "$record" | tr '\n' ' ')
[ -z "$bad_plans" ] || fail "plans for $victim after it was dropped, at steps: $bad_plans"

grep -Eq "robot '$victim' lost at step [0-9]+" "$work/world.log" || fail "the world did not log the loss of $victim"
grep -E "robot '$victim' lost at step" "$work/world.log"
last_line=$(jq -c --arg id "$victim" --argjson k "$last_with_victim" \
  'select(.k == $k) | {omega: (.robots[] | select(.id == $id) | .omega), planned: ((.plan // {controls: {}}).controls | has($id))}' "$record")
echo "$victim last in the record at k = $last_with_victim: $last_line"
# The pause sets the moment up, but not always: a process stopped in the middle of sending
# a sample to several readers (or before repairing a lost packet) leaves some of them a
# step behind, e.g. the world stopped while its clock reached the victim but not another
# agent leaves the victim waiting mid-step. The record tells which moment it was; when it
# is not the one asked for, the whole run is repeated (at most 3 attempts). Everything
# above holds at any moment and is asserted on every attempt.
applied=$(jq -r '.omega != null' <<<"$last_line")
wanted=""
case "$when" in
  between-steps) [ "$applied" = true ] || wanted="a kill after the victim applied its control" ;;
  mid-step) [ "$applied" = false ] || wanted="a kill before the victim applied its control" ;;
esac
if [ -n "$wanted" ]; then
  [ "$attempt" -lt 3 ] || fail "$when: could not set up $wanted in 3 attempts"
  echo "$when: the pause did not give $wanted (the victim's last line: $last_line); attempt $((attempt + 1))"
  cleanup
  trap - EXIT
  VANTAGE_AGENT_KILLED_ATTEMPT=$((attempt + 1)) exec "$0" "${all_args[@]}"
fi

"$bin/vantage" check --scenario "$scenario" --record "$record" >"$work/check.log" 2>&1 || {
  cat "$work/check.log"; fail "vantage check fails on the record of the run with agent $victim killed"; }
"$(dirname "$0")/mcap_check.sh" "$(dirname "$record")/run.mcap" "$record" || fail "the run's MCAP file fails the reference reader"
cat "$work/check.log"
echo "PASS"
