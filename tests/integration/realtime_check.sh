#!/usr/bin/env bash
# A real-time run (steps paced by the wall clock) of real processes over DDS: it must take
# about steps * step_duration, write a complete record that replays (poses, filter with
# late bearings at the step they were fused, every plan optimal for the robots it covers),
# an MCAP file the reference reader accepts and that equals the record, and a plot.
#   realtime_check.sh <bin dir> <scenario> <domain> <work dir> [extra flags...]
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; shift 4
rm -rf "$work"; mkdir -p "$work"
start=$(date +%s.%N)
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/dds" --quiet --realtime "$@" >"$work/run.log" 2>&1 || {
  cat "$work/run.log"; echo "FAIL: vantage run --realtime exited non-zero"; exit 1; }
end=$(date +%s.%N)
"$bin/vantage" check --realtime --scenario "$scenario" --record "$work/dds/run.jsonl" "$@"
# 30 steps of 0.1 s: paced by the clock, so at least 2.9 s (lockstep would take ~0.1 s).
awk -v a="$start" -v b="$end" 'BEGIN { d = b - a; printf "wall time %.2f s\n", d; exit !(d >= 2.9) }' || {
  echo "FAIL: a real-time run finished faster than its steps"; exit 1; }
"$(dirname "$0")/mcap_check.sh" "$work/dds/run.mcap" "$work/dds/run.jsonl"
test -s "$work/dds/plot.svg"
echo PASS
