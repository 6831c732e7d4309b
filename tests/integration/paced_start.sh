#!/usr/bin/env bash
# A secured `vantage run` starts its processes one at a time (docs/protocol.md, "Security"):
# each process after the world starts only once the one before it has reported that it
# authenticated every process started before that one (--report-peers-fd), and the run then
# completes with every robot and a record `vantage check` accepts.
#   paced_start.sh <bin dir> <scenario> <domain> <work dir> [extra vantage run flags...]
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; shift 4
rm -rf "$work"; mkdir -p "$work"
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/run" --secure "$work/security" \
  --log-level debug "$@" >"$work/run.log" 2>&1 || { tail -50 "$work/run.log"; echo "FAIL: vantage run exited non-zero"; exit 1; }
check_flags=()
for flag in "$@"; do case "$flag" in --realtime|--mode|centralised|decentralised|coordinated) check_flags+=("$flag");; esac; done
"$bin/vantage" check --scenario "$scenario" --record "$work/run/run.jsonl" "${check_flags[@]}" || {
  echo "FAIL: vantage check rejects the record"; exit 1; }
grep -q "robots lost: none" "$work/run.log" || { tail -30 "$work/run.log"; echo "FAIL: a robot was lost"; exit 1; }
# The launcher's debug lines, in order: "run: started <label> (pid N)" and "run: <label> has
# N peers". Every start but the first must follow a report of the process started just
# before it with at least as many peers as processes were started before that one.
awk '
  /\[vantage\] debug: run: started / {
    label = $0; sub(/.*run: started /, "", label); sub(/ \(pid.*/, "", label)
    if (started > 0 && !(ready[last])) { printf "FAIL: %s started before %s had authenticated the %d before it\n", label, last, started - 1; bad = 1 }
    index_of[label] = started; last = label; started++
    next
  }
  /\[vantage\] debug: run: .* has [0-9]+ peers/ {
    label = $0; sub(/.*debug: run: /, "", label); sub(/ has [0-9]+ peers.*/, "", label)
    n = $0; sub(/.* has /, "", n); sub(/ peers.*/, "", n)
    if ((label in index_of) && n + 0 >= index_of[label]) ready[label] = 1
  }
  END {
    if (started < 2) { print "FAIL: fewer than two processes started"; bad = 1 }
    if (!bad) printf "paced start: %d processes, each after the one before it had authenticated its predecessors\n", started
    exit bad
  }' "$work/run.log"
echo "PASS"
