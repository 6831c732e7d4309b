#!/usr/bin/env bash
# Security.ForgedPlans*: well-formed plans for r1, forged at every step by other
# participants during a whole `vantage run` (docs/protocol.md, "Security").
#
#   forged_plans.sh <bin dir> <forger> <scenario> <domain> <work dir> plain|secure [run flags...]
#
# plain:  one forger without certificates on an unsecured run, announcing itself as
#         "agent/r1" and leaving the domain at step 40. Both attacks must succeed (this is
#         issue 8, and shows the forger is effective): r1 applies the forged turn rate at
#         some steps, the world takes r1 for lost, the record differs from the in-process run.
# secure: `vantage run --secure` with two forgers: one without certificates (announcing
#         itself as "planner" and leaving mid-run), one holding
#         the valid identity of agent r2 (an insider of another role, which may not write
#         r1's plans) that announces itself as "agent/r1" and leaves at step 40. Asserts:
#         the run exits 0; r1 never applies the forged turn rate and is never taken for lost;
#         the record equals the clean secured run's and the plain run's (vantage check
#         --compare); the unauthenticated forger never saw the clock; the insider did (it is
#         authenticated) until it left, was not taken for agent/r1, and each of its writers
#         was refused by access control, except, in decentralised mode, the one on its own
#         plan topic, whose plans for r1 the world rejects as naming another robot than its
#         topic's.
set -euo pipefail
bin="$1"; forger="$2"; scenario="$3"; domain="$4"; work="$5"; kind="$6"; shift 6
rm -rf "$work"; mkdir -p "$work"
omega=0.3  # within r1's max_turn_rate 0.6, and none of its turn-rate options (-0.6, 0, 0.6)

pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
fail() {
  for f in "$work"/*.log; do echo "---- $f (last 40 lines)"; tail -n 40 "$f"; done
  echo "FAIL: $*"; exit 1
}
decentralised=0
[[ " $* " == *" decentralised "* ]] && decentralised=1

# One run id for every run of this test (they run one after the other): the forgers know it,
# as an attacker who listened to the network would.
run_id="forge-test-$domain"
start_forger() {  # label (of its log), forger flags...
  local name=$1; shift
  "$forger" --domain "$domain" --run-id "$run_id" --victim r1 --omega "$omega" --duration 280 "$@" >"$work/forger-$name.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do
    grep -q "forging plans" "$work/forger-$name.log" 2>/dev/null && return 0
    sleep 0.1
  done
  fail "forger $name did not start"
}
stop_forgers() {  # (a forger given --leave-at may have exited already)
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; wait "$p" || fail "a forger exited with $?"; done
  pids=()
}
forged_steps() {  # record -> the number of steps at which r1 applied the forged turn rate
  jq -s --argjson w "$omega" '[.[].robots[] | select(.id == "r1" and .omega == $w)] | length' "$1"
}

"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet "$@" >"$work/sim.log" 2>&1 || fail "vantage sim failed"

leave_at=40
if [ "$kind" = plain ]; then
  # (Named as one of the run's processes, it would only make that process refuse to start,
  # exit 6: a second process of one name and run is refused, docs/protocol.md "Runs".)
  start_forger outsider --name forger
  # Dynamic endpoint discovery, as any DDS participant can join it: static discovery (vantage
  # run's default) would not match this forger, but is no security (a forger can announce
  # the table's ids), which is what --secure is for.
  "$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/forged" --quiet \
    --discovery dynamic "$@" >"$work/run-forged.log" 2>&1 || true  # the forgery may well make the run fail
  stop_forgers
  grep -Eq "forger: [1-9][0-9]* forged plans written" "$work/forger-outsider.log" || fail "the forger wrote nothing"
  [ -s "$work/forged/run.jsonl" ] || fail "no record written"
  n=$(forged_steps "$work/forged/run.jsonl")
  echo "unsecured run: r1 applied the forged turn rate at $n steps"
  [ "$n" -gt 0 ] || fail "no forged plan was applied on an unsecured run: the forger is not effective"
  if "$bin/vantage" check --scenario "$scenario" --record "$work/forged/run.jsonl" --compare "$work/sim/run.jsonl" "$@" \
      >"$work/check.log" 2>&1; then
    fail "the forged run's record equals the in-process one"
  fi
  echo "PASS"
  exit 0
fi

# Certificates first, so that the insider can hold agent r2's identity from the start.
"$bin/vantage" certs --scenario "$scenario" --dir "$work/security" "$@" >"$work/certs.log" 2>&1 ||
  fail "vantage certs failed"
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/clean" --quiet --secure "$work/security" "$@" \
  >"$work/run-clean.log" 2>&1 || fail "the clean secured run failed"
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/plain" --quiet "$@" \
  >"$work/run-plain.log" 2>&1 || fail "the plain run failed"

start_forger outsider --name planner
outsider=${pids[0]}
start_forger insider --name agent/r1 --leave-at "$leave_at" --secure "$work/security" --identity agent.r2
sleep 0.5
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/forged" --quiet --secure "$work/security" "$@" \
  >"$work/run-forged.log" 2>&1 &
run_pid=$!
# The outsider, announcing itself as "planner", leaves in the middle of the mission (were it
# taken for the planner, a centralised world would fail the run).
for _ in $(seq 600); do
  [ "$(wc -l <"$work/forged/run.jsonl" 2>/dev/null || echo 0)" -ge 20 ] && break
  kill -0 "$run_pid" 2>/dev/null || break
  sleep 0.05
done
kill -TERM "$outsider" 2>/dev/null || true
wait "$run_pid" || fail "vantage run --secure failed with the forgers on the domain"
stop_forgers

n=$(forged_steps "$work/forged/run.jsonl")
echo "secured run: r1 applied the forged turn rate at $n steps"
[ "$n" -eq 0 ] || fail "r1 applied forged plans at $n steps"
for other in clean plain sim; do
  "$bin/vantage" check --scenario "$scenario" --record "$work/forged/run.jsonl" --compare "$work/$other/run.jsonl" "$@" \
    >"$work/check-$other.log" 2>&1 || { cat "$work/check-$other.log"; fail "the record differs from the $other run's"; }
  tail -n 1 "$work/check-$other.log"
done

# The outsider: never authenticated, so it saw nothing of the run.
grep -q "clock seen up to k = -1$" "$work/forger-outsider.log" || fail "the unauthenticated forger received the clock"
grep -Eq "forger: [1-9][0-9]* forged plans written" "$work/forger-outsider.log" || fail "the outsider wrote nothing"
# The insider: authenticated (it read the clock until it left), not taken for agent/r1,
# refused as a plan writer.
k=$(sed -n 's/.*clock seen up to k = \(-\{0,1\}[0-9]*\)$/\1/p' "$work/forger-insider.log")
[ -n "$k" ] && [ "$k" -ge "$leave_at" ] || fail "the insider (a valid identity) did not follow the clock to step $leave_at (k = $k)"
! grep -q "lost at step" "$work/run-forged.log" || fail "a robot was taken for lost"
grep -Fq "[world] warning: a participant announcing the name 'agent/r1@$run_id' is not authenticated as 'agent.r1'" \
  "$work/run-forged.log" || fail "the world did not notice the insider announcing itself as agent/r1"
# The outsider's announcements (without DDS Security) are dropped before Fast DDS sees them
# (docs/protocol.md, "Security"): no secured process even hears of it.
! grep -Fq "announcing the name 'planner@$run_id'" "$work/run-forged.log" ||
  fail "a secured process took in the announcement of the outsider (no DDS Security)"
grep -q "writer on vantage/plan: refused" "$work/forger-insider.log" || fail "the insider could write vantage/plan"
grep -q "writer on vantage/plan/r1: refused" "$work/forger-insider.log" || fail "the insider could write vantage/plan/r1"
# Its own plan topic is granted in both modes (decentralised planning, and planner failover
# when centralised); what it writes there naming r1 is rejected by every reader.
grep -q "writer on vantage/plan/r2: created" "$work/forger-insider.log" ||
  fail "agent r2's identity could not write its own plan topic"
grep -Eq "\[(world|agent r2)\] warning: rejected plan sample from r1: names 'r1' on vantage/plan/r2, the topic of 'r2'" \
  "$work/run-forged.log" || fail "r2's plans naming r1 were not rejected"
grep -E "writer on|reader on|forged plans written" "$work"/forger-*.log
echo "PASS"
