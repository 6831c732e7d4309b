#!/usr/bin/env bash
# Real time, coordinated, steps too short for the negotiation (docs/protocol.md,
# "Coordinated"): the agents apply the best plan so far at the deadline, the record names
# them in plan.cut_short, and `vantage check --realtime` accepts it without replaying those
# negotiations; read as lockstep, the same record is refused (lockstep negotiations finish).
#   cut_short.sh <bin dir> <scenario> <domain> <work dir>
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"
# Steps of 20 ms also leave a few bearings of the last steps never fused (exit 1 without
# --allow-unfused, docs/failures.md): allowed here, this test is about the negotiation.
"$bin/vantage" run --scenario "$scenario" --mode coordinated --realtime --domain "$domain" --out "$work/run" --quiet \
  --allow-unfused 200 >"$work/run.log" 2>&1 || { tail -30 "$work/run.log"; echo "FAIL: vantage run exited non-zero"; exit 1; }
grep -q '"cut_short"' "$work/run/run.jsonl" || { echo "FAIL: no negotiation was cut short (the test proves nothing)"; exit 1; }
"$bin/vantage" check --realtime --mode coordinated --scenario "$scenario" --record "$work/run/run.jsonl" | tee "$work/check.txt"
grep -q "negotiations stopped at their deadline" "$work/check.txt" || { echo "FAIL: the check did not count them"; exit 1; }
if "$bin/vantage" check --mode coordinated --scenario "$scenario" --record "$work/run/run.jsonl" >"$work/lockstep.txt" 2>&1; then
  echo "FAIL: read as lockstep, a record with cut-short negotiations was accepted"; exit 1
fi
grep -q "which lockstep never does" "$work/lockstep.txt" || { cat "$work/lockstep.txt"; echo "FAIL: not refused for the cut-short negotiation"; exit 1; }
echo PASS
