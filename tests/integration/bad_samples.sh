#!/usr/bin/env bash
# Run.BadSamplesRejected: a hostile participant on the domain does not change the run.
#
# vantage_test_injector (localhost-only, like every Vantage process) starts first and keeps
# writing bad samples (NaN bearing, infinite pose, robot "intruder", target "t9", r1 at
# k = 100000, oversized ids, ...) on the observations, plan and done topics, transient-local,
# for the whole `vantage run`, in the run's partition (the same --run-id). Asserts:
#   * vantage run exits 0 and the injector was alive (publishing) until the run ended;
#   * the record passes the checker and equals the in-process `vantage sim` record bit for
#     bit (vantage check --compare), so no bad sample got into the filter;
#   * every process reports "N samples rejected during the run: <count per reason>" (N > 0)
#     and the log shows rejections of each kind by the Bus's validation, and the node
#     logic's step gate refusing r1's well-formed samples of k = 100000 in at least one
#     process;
#   * no peer was lost, no startup timeout, no disagreement on the fused state.
#
# The sample set (vantage_test_injector --samples): "normal" (every kind of bad sample;
# robot ids, the topics' key, of at most 100 characters), "long-keys" (robot ids of 256 and
# 5000 characters: longer than Fast DDS 2.9's generated key buffer holds), or "all".
#
#   bad_samples.sh <bin dir> <injector> <normal|long-keys|all> <scenario> <domain> <work dir>
#                  [extra run/sim flags...]
set -euo pipefail
bin="$1"; injector="$2"; samples="$3"; scenario="$4"; domain="$5"; work="$6"; shift 6
rm -rf "$work"; mkdir -p "$work"
# The injector writes in the run's partition (a run joins only its own: docs/protocol.md).
run_id="bad-samples-$domain-$$"

fail() {
  echo "---- vantage run log (first 60 and last 60 lines) ----"
  if [ -f "$work/run.log" ]; then head -n 60 "$work/run.log"; echo "..."; tail -n 60 "$work/run.log"; fi
  echo "---- injector log ----"; cat "$work/injector.log" 2>/dev/null || true
  echo "FAIL: $*"; exit 1
}

inj_pid=""
alive() {  # running and not a zombie (kill -0 succeeds on an unreaped child)
  local stat
  stat=$(cat /proc/"$1"/stat 2>/dev/null) || return 1
  stat=${stat##*) }
  [[ "${stat:0:1}" != Z ]]
}
cleanup() {
  if [ -n "$inj_pid" ] && alive "$inj_pid"; then
    kill -TERM "$inj_pid" 2>/dev/null || true
    wait "$inj_pid" 2>/dev/null || true
  fi
}
trap cleanup EXIT

"$injector" --domain "$domain" --run-id "$run_id" --samples "$samples" --duration 280 --period-ms 200 >"$work/injector.log" 2>&1 &
inj_pid=$!
# Up and writing before the run starts: the run's readers join late and must still get the
# injector's earlier samples (transient-local) besides the ones written during the run.
for _ in $(seq 100); do
  grep -q "writing bad samples" "$work/injector.log" 2>/dev/null && break
  alive "$inj_pid" || fail "the injector exited before the run"
  sleep 0.1
done
grep -q "writing bad samples" "$work/injector.log" || fail "the injector did not start within 10 s"
sleep 0.5

# Dynamic endpoint discovery: the injector is a plain DDS participant, which static discovery
# (vantage run's default) would never match (docs/protocol.md, "Endpoint discovery").
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/dds" --quiet \
  --discovery dynamic "$@" >"$work/run.log" 2>&1 ||
  fail "vantage run exited non-zero with the injector on the domain"
alive "$inj_pid" || fail "the injector was not running until the end of the run"
kill -TERM "$inj_pid"
inj_rc=0; wait "$inj_pid" || inj_rc=$?
inj_pid=""
[ "$inj_rc" -eq 0 ] || fail "the injector exited with $inj_rc"
grep -Eq "injector: [1-9][0-9]* samples written" "$work/injector.log" || fail "the injector wrote nothing"
! grep -q "failed" "$work/injector.log" || fail "some of the injector's writes failed"

"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet "$@" >"$work/sim.log" 2>&1 || {
  cat "$work/sim.log"; fail "vantage sim exited non-zero"; }
"$bin/vantage" check --scenario "$scenario" --record "$work/dds/run.jsonl" --compare "$work/sim/run.jsonl" "$@" \
  >"$work/check.log" 2>&1 || { cat "$work/check.log"; fail "the record differs from the in-process run or fails the checker"; }
"$(dirname "$0")/mcap_check.sh" "$(dirname "$work/dds/run.jsonl")/run.mcap" "$work/dds/run.jsonl" || fail "the run's MCAP file fails the reference reader"
cat "$work/check.log"

# Which processes ran: the world, the planner unless decentralised, one agent per robot.
processes=("world")
decentralised=0
if [[ " $* " == *" decentralised "* ]]; then decentralised=1
elif [[ " $* " != *" centralised "* ]] && grep -Eq "^[[:space:]]*mode:[[:space:]]*decentralised" "$scenario"; then decentralised=1
fi
[ "$decentralised" -eq 1 ] || processes+=("planner")
while IFS= read -r robot; do processes+=("agent $robot"); done < <(head -n 1 "$work/sim/run.jsonl" | jq -r '.robots[].id')
[ "${#processes[@]}" -ge 3 ] || fail "could not read the robot ids from the record"

# Every process saw and refused bad samples.
for p in "${processes[@]}"; do
  # "[world] warning: 175 samples rejected during the run: 49 bad id, ...": the process's
  # log line, which starts with the launcher's label.
  line=$(grep -E "^\[$p\] .*[0-9]+ samples rejected during the run" "$work/run.log" | tail -n 1 || true)
  [[ "$line" =~ ([0-9]+)\ samples\ rejected\ during ]] && [ "${BASH_REMATCH[1]}" -gt 0 ] ||
    fail "no '[$p] N samples rejected during the run' line with N > 0"
  echo "$line"
done

# Rejections of each kind (Bus validation lines; node gating lines).
expect() {
  grep -Fq -- "$1" "$work/run.log" || fail "no rejection line containing: $1"
}
if [ "$samples" != long-keys ]; then
  expect "rejected observations sample from r1: non-finite bearing to target 't1'"
  expect "rejected observations sample from r2: non-finite pose x"
  expect "rejected observations sample from intruder: unknown robot id 'intruder'"
  expect "rejected observations sample from r1: unknown target id 't9'"
  expect "robot id '$(printf 'x%.0s' $(seq 64))...' longer than 64 characters"
  expect "target id '$(printf 'X%.0s' $(seq 64))...' longer than 64 characters"
  expect "contains control characters"
  expect "empty target id"
  expect "negative step k = -4"
  expect "outside [-pi, pi]"
  expect "two bearings to target 't1'"
  expect "4097 bearings"
  expect "rejected plan sample from r1: non-finite omega[0]"
  expect "rejected plan sample from intruder: unknown robot id 'intruder'"
  expect "rejected done sample from r1: non-finite omega"
  expect "rejected done sample from intruder: unknown robot id 'intruder'"
  expect "rejected plan sample from r1: plan source 'held' (a held plan is never sent)"
  expect "rejected plan sample from r2: unknown plan source 7"
  expect "rejected done sample from r2: unknown plan source 9"
  expect "rejected done sample from r1: omega 0.3 is not the first of its controls (0)"
  expect "rejected done sample from r2: empty controls"
  # A well-formed sample of r1 at k = 100000 passes validation and is refused by the step
  # gate of the node logic. Which processes get to refuse one depends on when each matched
  # the injector (a process that matches it only after its mission ended drops the queue
  # unread): at least one must have.
  gated=$(grep -E "^\[[a-z0-9 ]+\] .*k=100000.*future step" "$work/run.log" | sed 's/^\[\([^]]*\)\].*/\1/' | sort -u | tr '\n' ',' || true)
  [ -n "$gated" ] || fail "no process refused r1's samples of step 100000 as from a future step"
  echo "refused samples of step 100000 as future: ${gated%,}"
fi
if [ "$samples" != normal ]; then
  expect "rejected observations sample from $(printf 'k%.0s' $(seq 64))...: robot id"
  expect "rejected observations sample from $(printf 'X%.0s' $(seq 64))...: robot id"
  expect "rejected plan sample from $(printf 'k%.0s' $(seq 64))...: robot id"
  expect "rejected done sample from $(printf 'X%.0s' $(seq 64))...: robot id"
fi

# Nothing of the injector's made it into a process as a robot or a peer worth acting on.
if grep -Eq "lost at step|startup timeout|disagree" "$work/run.log"; then
  fail "unexpected peer loss / startup timeout / disagreement during the run"
fi
echo "rejection lines in the run log: $(grep -c "rejected" "$work/run.log")"
echo "PASS"
