#!/usr/bin/env bash
# Run.Launcher*: a process of a `vantage run` dies (SIGKILL on its real pid) mid-run, and the
# run either completes with a record `vantage check` accepts, or fails with the documented
# exit code and a message naming what failed (docs/failures.md). Never exit 0 with a record
# cut short; never a process left behind.
#
#   launcher_loss.sh <bin dir> <scenario> <domain> <work dir> <victim> [extra vantage run flags...]
#
# With --realtime among the flags the record is checked with `vantage check --realtime`; with
# `--secure DIR` the certificates are made in DIR first (`vantage certs`, the flags' --mode).
#
# <victim>, and what must happen:
#   agent:<id>  the run goes on without the robot: exit 0, a complete record that
#               `vantage check` accepts, the robot in a prefix of the lines only, and the
#               summary names it with the step it was lost at (the one the world logged);
#               with --strict: exit 3, the message names the agent and --strict.
#   planner     the world decides: exit 0 and an accepted record with the summary naming the
#               planner's loss (planner failover), or exit 1 with the world's message that
#               the planner left.
#   world       exit 1, the message names the world and its signal.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; victim="$5"; shift 5
rm -rf "$work"; mkdir -p "$work"
run_id="launcher-loss-$domain-$$"
strict=0
[[ " $* " == *" --strict "* ]] && strict=1
check_flags=()  # a real-time record is checked as one (docs/record.md)
[[ " $* " == *" --realtime "* ]] && check_flags+=(--realtime)
flags=("$@")
for ((i = 0; i < ${#flags[@]}; i++)); do
  if [ "${flags[i]}" = --secure ]; then
    mode=()
    for ((j = 0; j + 1 < ${#flags[@]}; j++)); do [ "${flags[j]}" = --mode ] && mode=(--mode "${flags[j + 1]}"); done
    "$bin/vantage" certs --scenario "$scenario" "${mode[@]}" --dir "${flags[i + 1]}" >"$work/certs.log" 2>&1 ||
      { cat "$work/certs.log"; echo "FAIL: vantage certs"; exit 1; }
  fi
done
case "$victim" in
  agent:*) program=vantage_agent; tail="--robot ${victim#agent:}" ;;
  planner) program=vantage_planner; tail="" ;;
  world) program=vantage_world; tail="" ;;
  *) echo "launcher_loss.sh: bad victim '$victim'"; exit 2 ;;
esac
launcher=""
trap cleanup_launcher EXIT
record="$work/dds/run.jsonl"
steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")

"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/dds" --quiet "$@" \
  >"$work/run.log" 2>&1 &
launcher=$!
wait_lines "$record" 5 60 || fail "the run wrote fewer than 5 record lines in 60 s"
pid=$(run_pids "$run_id" "$program" "$tail")
[ -n "$pid" ] && [ "$(wc -w <<<"$pid")" -eq 1 ] || fail "no single $program process of run $run_id: '$pid'"
lines_at_kill=$(wc -l <"$record")
kill -KILL "$pid"
echo "killed $victim (pid $pid, SIGKILL) after $lines_at_kill of $((steps + 1)) record lines"

wait_pid "$launcher" 120
[ "$rc" -ne 124 ] || fail "vantage run did not end within 120 s of the kill"
launcher=""
echo "vantage run exited with $rc"
wait_gone "$run_id" 5 || fail "processes of the run left after vantage run ended: $(run_pids "$run_id" | tr '\n' ' ')"

check_record() {
  local n
  n=$(wc -l <"$record")
  [ "$n" -eq $((steps + 1)) ] || fail "exit 0 but the record has $n lines, expected $((steps + 1))"
  "$bin/vantage" check "${check_flags[@]}" --scenario "$scenario" --record "$record" >"$work/check.log" 2>&1 ||
    fail "exit 0 but vantage check refuses the record"
  "$(dirname "$0")/mcap_check.sh" "$(dirname "$record")/run.mcap" "$record" || fail "the run's MCAP file fails the reference reader"
  tail -n 1 "$work/check.log"
}

case "$victim" in
  agent:*)
    robot="${victim#agent:}"
    if [ "$strict" -eq 1 ]; then
      [ "$rc" -eq 3 ] || fail "--strict: vantage run exited with $rc after agent $robot was killed, expected 3"
      grep -Eq "^\[vantage\] error: run: agent $robot killed by signal 9 .*--strict fails the run" "$work/run.log" ||
        fail "--strict: the launcher did not name agent $robot and --strict"
      grep -q "lambda_min" "$work/run.log" && fail "--strict: a summary was printed for a failed run"
    else
      [ "$rc" -eq 0 ] || fail "vantage run exited with $rc after agent $robot was killed, expected 0"
      check_record
      presence=$(jq -r --arg id "$robot" 'if any(.robots[]; .id == $id) then 1 else 0 end' "$record" | tr -d '\n')
      [[ "$presence" =~ ^1+0+$ ]] || fail "$robot is not in a prefix of the record, then absent: $presence"
      logged=$(sed -n "s/.*robot '$robot' lost at step \([0-9][0-9]*\).*/\1/p" "$work/run.log" | head -n 1)
      [ -n "$logged" ] || fail "the world did not log the loss of $robot"
      summary=$(grep -E "^  robots lost: " "$work/run.log" || true)
      echo "summary: $summary"
      [[ "$summary" == "  robots lost: $robot at step $logged (its agent killed by signal 9"* ]] ||
        fail "the summary does not name $robot lost at step $logged (the world's) killed by signal 9"
      grep -Eq "^  samples: [0-9]+ bearings fused late, [0-9]+ rejected" "$work/run.log" ||
        fail "the summary has no samples line"
    fi
    ;;
  planner)
    if [ "$rc" -eq 0 ]; then
      check_record
      grep -q "^  planner lost: killed by signal 9" "$work/run.log" || fail "exit 0 but the summary does not name the planner's loss"
    else
      [ "$rc" -eq 1 ] || fail "vantage run exited with $rc after the planner was killed, expected 0 or 1"
      grep -Eq "^\[world\] error: the planner left at step [0-9]+" "$work/run.log" ||
        fail "the world did not say the planner left"
      grep -Eq "^\[vantage\] error: run: the world exited with 1 .*earlier: planner killed by signal 9" "$work/run.log" ||
        fail "the launcher did not name the world's failure after the planner's loss"
    fi
    ;;
  world)
    [ "$rc" -eq 1 ] || fail "vantage run exited with $rc after the world was killed, expected 1"
    grep -Eq "^\[vantage\] error: run: the world killed by signal 9" "$work/run.log" ||
      fail "the launcher did not say the world was killed"
    ;;
esac
grep -E "^\[vantage\] (warning|error): run:" "$work/run.log" || true
echo "PASS"
