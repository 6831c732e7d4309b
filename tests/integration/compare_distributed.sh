#!/usr/bin/env bash
# Compare.Distributed: `vantage compare --distributed 2` reruns the first 2 trials, every
# method (5), with `vantage run` (real processes over DDS on localhost, domains D .. D+9) and
# requires each record to equal the in-process one; the records also pass `vantage check`.
#   compare_distributed.sh <bin dir> <first domain> <work dir> [more vantage compare flags]
set -euo pipefail
bin="$1"; domain="$2"; work="$3"; shift 3
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$bin/vantage" compare --trials 3 --steps 8 --seed 5 --jobs 2 --distributed 2 --domain-base "$domain" \
  --out "$work/out" --quiet "$@" >"$work/compare.log" 2>&1 || { cat "$work/compare.log"; fail "vantage compare exited non-zero"; }
cat "$work/compare.log"
grep -q "over DDS: 10 of 10 records identical" "$work/compare.log" || fail "not every DDS record equals the in-process one"
grep -q "exact properties: held in every trial" "$work/compare.log" || fail "an exact property was violated"
for dir in "$work"/out/distributed/*/; do
  "$bin/vantage" check --scenario "$dir/scenario.yaml" --record "$dir/run.jsonl" >"$dir/check.log" 2>&1 ||
    { cat "$dir/check.log"; fail "vantage check refused $dir/run.jsonl"; }
done
# The plot trial (0) wrote its in-process records: the check command's own comparison agrees.
"$bin/vantage" check --scenario "$work/out/distributed/000-eets3/scenario.yaml" \
  --record "$work/out/distributed/000-eets3/run.jsonl" --compare "$work/out/runs/000/eets3/run.jsonl" |
  grep -q "records identical" || fail "vantage check --compare disagrees with vantage compare"
echo "PASS"
