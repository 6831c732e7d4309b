#!/usr/bin/env bash
# Real time, centralised: the planner's joint plan of a step reaches one robot too late
# (VANTAGE_TEST_IGNORE_PLAN makes r2's agent drop it, as after its deadline), so r2 holds and
# the line holds only r1's part of the joint plan, which is no optimum of r1 alone. The record
# marks it (plan.partial, docs/record.md), `vantage check --realtime` accepts it without
# re-solving, and read as lockstep the same record is refused.
#   partial_plan.sh <bin dir> <scenario> <domain> <work dir> <step>
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; step="$5"
rm -rf "$work"; mkdir -p "$work"
VANTAGE_TEST_IGNORE_PLAN="r2:$step" "$bin/vantage" run --scenario "$scenario" --mode centralised --realtime \
  --domain "$domain" --out "$work/run" >"$work/run.log" 2>&1 \
  || { tail -30 "$work/run.log"; echo "FAIL: vantage run exited non-zero"; exit 1; }
grep -q "the planner's plan of step $step is dropped" "$work/run.log" \
  || { tail -30 "$work/run.log"; echo "FAIL: r2's agent did not drop the plan (the test proves nothing)"; exit 1; }
python3 - "$work/run/run.jsonl" "$step" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
step = int(sys.argv[2])
plan = lines[step].get("plan", {})
if plan.get("partial") != ["r1"] or "r2" in plan.get("controls", {}):
    sys.exit(f"FAIL: line {step} should hold r1's part of the planner's plan, marked partial: {plan}")
marked = [l["k"] for l in lines if "partial" in l.get("plan", {})]
if marked != [step]:
    sys.exit(f"FAIL: lines marked partial: {marked}, expected [{step}]")
PY
"$bin/vantage" check --realtime --mode centralised --scenario "$scenario" --record "$work/run/run.jsonl" | tee "$work/check.txt"
grep -q "part of a planner's plan for more robots than their line holds" "$work/check.txt" \
  || { echo "FAIL: the check did not count the partial plan"; exit 1; }
if "$bin/vantage" check --mode centralised --scenario "$scenario" --record "$work/run/run.jsonl" >"$work/lockstep.txt" 2>&1; then
  echo "FAIL: read as lockstep, a record with a partial planner plan was accepted"; exit 1
fi
grep -q "which lockstep never records" "$work/lockstep.txt" \
  || { cat "$work/lockstep.txt"; echo "FAIL: not refused for the partial plan"; exit 1; }
echo PASS
