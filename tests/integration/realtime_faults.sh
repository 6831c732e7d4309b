#!/usr/bin/env bash
# Real time under faults: a `vantage run --realtime` inside a network namespace that drops a
# share of all UDP packets at random (deploy/lossy-netns.sh), optionally with one agent
# paused (SIGSTOP) for a few seconds mid-run and resumed (SIGCONT). Asserts behaviour, never
# time:
#   * vantage run exits 0 and `vantage check --realtime` accepts the record;
#   * bearings: the agents' exit lines say how many each took ("took N bearings"); at least
#     99 % of those of the robots never dropped are in the record, and the world's account
#     says none reached it without being fused ("0 never fused");
#   * with --stop ID: the world dropped ID ("lost at step D") and no bearing of ID is in a
#     record line after D (the world is the authority on liveness).
#
#   realtime_faults.sh <bin dir> <lossy-netns.sh> <loss %> <scenario> <work dir> [--stop ID SECONDS] [run flags...]
# Exits 77 (skipped) when no network namespace with nftables can be made here.
set -euo pipefail
bin="$1"; harness="$2"; loss="$3"; scenario="$4"; work="$5"; shift 5
stop_robot=""; stop_seconds=0
if [ "${1:-}" = "--stop" ]; then stop_robot="$2"; stop_seconds="$3"; shift 3; fi
run_flags="$*"  # e.g. --mode decentralised (words without spaces: exported to the inner shell)
rm -rf "$work"; mkdir -p "$work"
record="$work/dds/run.jsonl"

fail() {
  if [ -f "$work/run.log" ]; then
    echo "---- vantage run log (lines other than progress) ----"
    grep -v '^\[world\] k=' "$work/run.log" | head -n 60
  fi
  echo "FAIL: $*"; exit 1
}

# Inside the namespace: the run in the background (its pid in a file, so that the agent to
# pause can be found among its children), the pause, then the run's exit status.
inner() {
  # shellcheck disable=SC2086  # the run's flags, word by word
  "$bin/vantage" run --realtime --scenario "$scenario" --domain 0 --out "$work/dds" --log-level info $run_flags &
  local run=$!
  if [ -n "$stop_robot" ]; then
    local deadline=$((SECONDS + 60)) agent=""
    while [ "$SECONDS" -lt "$deadline" ] && [ "$(wc -l 2>/dev/null <"$record" || echo 0)" -lt 20 ]; do sleep 0.1; done
    agent=$(pgrep -P "$run" -f -- "--robot $stop_robot\$" || true)
    [ -n "$agent" ] || { echo "realtime_faults: no agent process for $stop_robot"; kill -TERM "$run"; wait "$run"; return 1; }
    kill -STOP "$agent"
    echo "realtime_faults: paused agent $stop_robot (pid $agent) for $stop_seconds s"
    sleep "$stop_seconds"
    kill -CONT "$agent"
  fi
  wait "$run"
}
export -f inner
export bin scenario work record stop_robot stop_seconds run_flags

status=0
"$harness" --loss "$loss" -- bash -c inner >"$work/run.log" 2>&1 || status=$?
if [ "$status" -eq 77 ]; then
  grep "SKIP" "$work/run.log" || true
  exit 77
fi
grep "^lossy-netns:\|bearings:\|took [0-9]* bearings\|lost at step" "$work/run.log" || true
[ "$status" -eq 0 ] || fail "vantage run --realtime exited $status at $loss % UDP loss"
# shellcheck disable=SC2086  # the run's flags, word by word
"$bin/vantage" check --realtime --scenario "$scenario" --record "$record" $run_flags ||
  fail "vantage check --realtime refuses the record at $loss % loss"
"$(dirname "$0")/mcap_check.sh" "$(dirname "$record")/run.mcap" "$record" || fail "the run's MCAP file fails the reference reader"

grep -q "bearings: .* 0 never fused" "$work/run.log" || fail "the world's account has bearings never fused"
dropped_at=""
if [ -n "$stop_robot" ]; then
  dropped_at=$(sed -n "s/.*robot '$stop_robot' lost at step \([0-9]*\).*/\1/p" "$work/run.log" | head -n 1)
  [ -n "$dropped_at" ] || fail "the world never dropped the paused robot $stop_robot"
  after=$(jq -r --arg id "$stop_robot" --argjson d "$dropped_at" \
    'select(.k > $d) | .observations[] | select(.robot == $id) | "k=\(.k // "?")"' "$record" | wc -l)
  [ "$after" -eq 0 ] || fail "$after bearings of $stop_robot are in record lines after it was dropped at step $dropped_at"
fi
# Bearings taken by the robots that stayed live (a paused robot's are compared only up to
# the step it was dropped: what it took after is not the mission's).
taken=0
for r in $(jq -r '.robots[].id' "$record" | sort -u); do
  [ "$r" = "$stop_robot" ] && continue
  n=$(sed -n "s/.*robot '$r' took \([0-9]*\) bearings.*/\1/p" "$work/run.log")
  [ -n "$n" ] || fail "agent $r did not report the bearings it took"
  taken=$((taken + n))
done
fused=$(jq -r --arg id "$stop_robot" '.observations[] | select(.robot != $id) | .robot' "$record" | wc -l)
echo "bearings of the live robots: taken $taken, fused $fused"
[ "$taken" -gt 0 ] || fail "no bearing was taken"
[ $((fused * 100)) -ge $((taken * 99)) ] || fail "only $fused of $taken bearings taken were fused (< 99 %)"
[ "$fused" -le "$taken" ] || fail "more bearings fused ($fused) than taken ($taken)"
echo PASS
