#!/usr/bin/env bash
# A centralised run whose exact search is beyond its budget (docs/model.md §6, "Search size"),
# over DDS with a plan budget, then checked by `vantage check`, which cannot re-solve its plans:
#   1. `vantage run --mode centralised` without --plan-budget is refused (exit 2) up front;
#   2. with --plan-budget the run completes (every process, lockstep);
#   3. `vantage check` finishes, passes, and says for how many plans optimality was not
#      re-proven (every one: no step fits the budget);
#   4. a record with one plan's objective changed fails the check, and so does one with a
#      planned turn rate beyond its robot's bound.
#   budget_run_check.sh <bin dir> <scenario> <domain> <work dir> <plan budget [s]>
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; budget="$5"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
v="$bin/vantage"

rc=0
"$v" run --scenario "$scenario" --mode centralised --domain "$domain" --out "$work/refused" --quiet \
  >"$work/refused.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$work/refused.log"; fail "run without --plan-budget exited $rc, expected 2"; }
grep -Fq -- "--plan-budget SECONDS" "$work/refused.log" || { cat "$work/refused.log"; fail "the refusal names no --plan-budget"; }

"$v" run --scenario "$scenario" --mode centralised --plan-budget "$budget" --domain "$domain" --out "$work/dds" \
  --quiet >"$work/run.log" 2>&1 || { cat "$work/run.log"; fail "vantage run --plan-budget $budget exited non-zero"; }
grep -q "lambda_min" "$work/run.log" || { cat "$work/run.log"; fail "no summary printed"; }

steps=$(( $(wc -l <"$work/dds/run.jsonl") - 1 ))
"$v" check --scenario "$scenario" --mode centralised --record "$work/dds/run.jsonl" >"$work/check.log" 2>&1 || {
  cat "$work/check.log"; fail "vantage check of the budgeted run failed"; }
cat "$work/check.log"
grep -Fq "record OK" "$work/check.log" || fail "check did not say record OK"
grep -Fq "optimality NOT re-proven for $steps plans (steps 0-$((steps - 1)))" "$work/check.log" ||
  fail "check did not say that optimality was not re-proven for the $steps plans"

# Tampered copies: the 4th line's plan objective; the 4th line's last planned turn rate of r2.
sed -E '4s/"objective":[-0-9.e+]+/"objective":1234.5/' "$work/dds/run.jsonl" >"$work/objective.jsonl"
sed -E '4s/("r2":\[[^]]*,)[-0-9.e+]+\]/\19.5]/' "$work/dds/run.jsonl" >"$work/turn-rate.jsonl"
for tampered in objective turn-rate; do
  ! cmp -s "$work/dds/run.jsonl" "$work/$tampered.jsonl" || fail "the $tampered tampering changed nothing"
  rc=0
  "$v" check --scenario "$scenario" --mode centralised --record "$work/$tampered.jsonl" >"$work/$tampered.log" 2>&1 || rc=$?
  [ "$rc" -eq 1 ] || { cat "$work/$tampered.log"; fail "check of the $tampered-tampered record exited $rc, expected 1"; }
done
grep -Fq "k=3: plan objective 1234.5" "$work/objective.log" || { cat "$work/objective.log"; fail "objective tampering not named"; }
grep -Fq "k=3: a planned turn rate of 'r2' is beyond max_turn_rate" "$work/turn-rate.log" ||
  { cat "$work/turn-rate.log"; fail "turn-rate tampering not named"; }
echo PASS
