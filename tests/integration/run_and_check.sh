#!/usr/bin/env bash
# One integration test: the distributed run (real processes over DDS on localhost, on the
# given domain) must pass the record checker and equal the in-process reference run; its
# MCAP file must read back with the reference reader, equal its record and the in-process
# run's MCAP (plan.seconds aside).
#   run_and_check.sh <bin dir> <scenario> <domain> <work dir> [extra vantage run/sim flags...]
# VANTAGE_IT_SECURE=1 runs `vantage run --secure` (certificates in the work dir); the
# in-process run and the check take no such flag.
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; shift 4
rm -rf "$work"; mkdir -p "$work"
run_only=()
[ "${VANTAGE_IT_SECURE:-0}" = 1 ] && run_only=(--secure "$work/security")
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/dds" --quiet "${run_only[@]}" "$@" >"$work/run.log" 2>&1 || {
  cat "$work/run.log"; echo "FAIL: vantage run exited non-zero"; exit 1; }
"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet "$@" >"$work/sim.log" 2>&1 || {
  cat "$work/sim.log"; echo "FAIL: vantage sim exited non-zero"; exit 1; }
"$bin/vantage" check --scenario "$scenario" --record "$work/dds/run.jsonl" --compare "$work/sim/run.jsonl" "$@"
"$(dirname "$0")/mcap_check.sh" "$work/dds/run.mcap" "$work/dds/run.jsonl" "$work/sim/run.mcap"
test -s "$work/dds/plot.svg" || { echo "FAIL: no plot written"; exit 1; }
grep -q "lambda_min" "$work/run.log" || { cat "$work/run.log"; echo "FAIL: no summary printed"; exit 1; }
echo "PASS"
