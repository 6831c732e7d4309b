#!/usr/bin/env bash
# Run.TwoRunsOneDomain / Run.TwoRunsFreeDomains: two `vantage run`s at the same time never
# mix (docs/protocol.md, "Runs").
#
#   two_runs.sh <bin dir> <scenario> <work dir> one-domain <domain> <victim robot>
#       runs A and B on the same domain with their own run ids; B's agent of <victim> gets
#       SIGKILL mid-run. A must not notice: it exits 0 and its record equals the in-process
#       run bit for bit (so every robot of A is in every line). B exits 0 without the victim
#       (`vantage check` accepts its record; the summary names the robot).
#   two_runs.sh <bin dir> <scenario> <work dir> free-domains
#       runs A and B without --domain: each picks a free domain, they differ, and both
#       records equal the in-process run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; work="$3"; mode="$4"; shift 4
rm -rf "$work"; mkdir -p "$work"
run_a="two-runs-a-$$"
run_b="two-runs-b-$$"
trap 'kill_run "$run_a"; kill_run "$run_b"' EXIT
domain_flags=()
case "$mode" in
  one-domain) domain="$1"; victim="$2"; domain_flags=(--domain "$domain") ;;
  free-domains) ;;
  *) echo "two_runs.sh: bad mode '$mode'"; exit 2 ;;
esac

"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet >"$work/sim.log" 2>&1 || fail "vantage sim failed"
declare -A pid_of=()
for run in a b; do
  id_var="run_$run"
  "$bin/vantage" run --scenario "$scenario" "${domain_flags[@]}" --run-id "${!id_var}" --out "$work/$run" --quiet \
    >"$work/run-$run.log" 2>&1 &
  pid_of[$run]=$!
done
if [ "$mode" = one-domain ]; then
  wait_lines "$work/b/run.jsonl" 5 60 || fail "run B wrote fewer than 5 record lines in 60 s"
  pid=$(run_pids "$run_b" vantage_agent "--robot $victim")
  [ -n "$pid" ] && [ "$(wc -w <<<"$pid")" -eq 1 ] || fail "no single agent $victim of run B: '$pid'"
  kill -KILL "$pid"
  echo "killed agent $victim of run B (pid $pid) after $(wc -l <"$work/b/run.jsonl") lines of B"
fi
for run in a b; do
  wait_pid "${pid_of[$run]}" 120
  [ "$rc" -eq 0 ] || fail "run $run exited with $rc"
  head -n 1 "$work/run-$run.log"
done

if [ "$mode" = free-domains ]; then
  da=$(sed -n 's/.*DDS domain \([0-9][0-9]*\) (free).*/\1/p' "$work/run-a.log")
  db=$(sed -n 's/.*DDS domain \([0-9][0-9]*\) (free).*/\1/p' "$work/run-b.log")
  [ -n "$da" ] && [ -n "$db" ] || fail "a run did not print the free domain it chose"
  [ "$da" != "$db" ] || fail "both runs chose domain $da"
  compare=(a b)
else
  compare=(a)
  "$bin/vantage" check --scenario "$scenario" --record "$work/b/run.jsonl" >"$work/check-b.log" 2>&1 ||
    fail "vantage check refuses run B's record"
  grep -q "^  robots lost: $victim at step [0-9]* (its agent killed by signal 9" "$work/run-b.log" ||
    fail "run B's summary does not name $victim"
  grep -q "^  robots lost: none" "$work/run-a.log" || fail "run A's summary reports a lost robot"
fi
for run in "${compare[@]}"; do
  "$bin/vantage" check --scenario "$scenario" --record "$work/$run/run.jsonl" --compare "$work/sim/run.jsonl" \
    >"$work/check-$run.log" 2>&1 || fail "run $run's record fails the checker or differs from the in-process run"
  tail -n 1 "$work/check-$run.log"
done
echo "PASS"
