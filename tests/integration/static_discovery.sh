#!/usr/bin/env bash
# Run.StaticDiscovery: static endpoint discovery (VANTAGE_DDS_DISCOVERY=static,
# docs/protocol.md "Endpoint discovery") with real processes over DDS on localhost:
#
#   0. a bad VANTAGE_DDS_DISCOVERY is refused at once (exit 2, naming the variable);
#   1. a lockstep `vantage run` with static discovery and one with dynamic discovery write
#      the same record (`vantage check --compare`), and the static one did use static EDP
#      (its processes say so at debug level);
#   2. a run that mixes the two (world and planner static, agent r1 dynamic) fails at once
#      and says why: agent r1 and the world exit 1, each naming the other participant and
#      "endpoint discovery", long before any startup timeout (60 s here);
#   3. a process whose static endpoint table is not the run's (per-robot topics, an agent of
#      robot r3 from another scenario joins a run of r1 and r2) exits 1 saying it has
#      "another static endpoint table" than the world; the run itself is warned and goes on
#      to a record `vantage check` accepts.
#
#   static_discovery.sh <bin dir> <scenario with r1, r2> <scenario with r1, r2, r3> <domain> <work dir>
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; other_scenario="$3"; domain="$4"; work="$5"
rm -rf "$work"; mkdir -p "$work"
unset VANTAGE_DDS_PROFILE VANTAGE_TOPIC_LAYOUT
run_mixed="static-mixed-$domain-$$"
run_table="static-table-$domain-$$"
trap 'kill_run "$run_mixed"; kill_run "$run_table"' EXIT

# 0. A bad value is refused before anything starts (exit 2, naming the variable).
status=0
VANTAGE_DDS_DISCOVERY=statik "$bin/vantage_world" --scenario "$scenario" --domain "$domain" --out "$work/bad" \
  >"$work/bad.out" 2>"$work/bad.log" || status=$?
[ "$status" -eq 2 ] || fail "VANTAGE_DDS_DISCOVERY=statik: vantage_world exited $status, expected 2"
grep -Fq "VANTAGE_DDS_DISCOVERY: expected static or dynamic, got 'statik'" "$work/bad.log" ||
  fail "VANTAGE_DDS_DISCOVERY=statik: no message naming the variable"

# 1. Same record either way.
VANTAGE_DDS_DISCOVERY=dynamic "$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/dynamic" \
  >"$work/dynamic.log" 2>&1 || fail "the dynamic-discovery run exited $?"
VANTAGE_DDS_DISCOVERY=static "$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/static" \
  --log-level debug >"$work/static.log" 2>&1 || fail "the static-discovery run exited $?"
for name in world planner "agent r1" "agent r2"; do
  grep -Eq "^\[$name\] .*static endpoint discovery \(table [0-9a-f]{16}\)" "$work/static.log" ||
    fail "[$name] of the static run does not say it uses static endpoint discovery"
done
if grep -q "static endpoint discovery" "$work/dynamic.log"; then fail "the dynamic run used static discovery"; fi
"$bin/vantage" check --scenario "$scenario" --record "$work/static/run.jsonl" --compare "$work/dynamic/run.jsonl" ||
  fail "the static-discovery record differs from the dynamic one"

declare -A pid_of=()
start() {  # start NAME DISCOVERY SCENARIO PROGRAM ARGS...: background process logging to $work/NAME.log
  local name="$1" discovery="$2" file="$3" program="$4"; shift 4
  VANTAGE_DDS_DISCOVERY="$discovery" "$bin/$program" --scenario "$file" --domain "$domain" "$@" \
    >"$work/$name.out" 2>"$work/$name.log" &
  pid_of[$name]=$!
}
expect_exit() {  # expect_exit NAME CODE SECONDS MESSAGE: NAME ends with CODE within SECONDS and logs MESSAGE
  wait_pid "${pid_of[$1]}" "$3"
  [ "$rc" -ne 124 ] || fail "$1 still runs after $3 s"
  [ "$rc" -eq "$2" ] || fail "$1 exited $rc, expected $2"
  grep -Fq -- "$4" "$work/$1.log" || fail "$1 did not say: $4"
  echo "$1: exit $rc: $(grep -F -- "$4" "$work/$1.log" | head -n1)"
}

# 2. Mixed endpoint discovery: refused on both sides, at once.
start mixed-world static "$scenario" vantage_world --run-id "$run_mixed" --out "$work/mixed" --startup-timeout 60
start mixed-planner static "$scenario" vantage_planner --run-id "$run_mixed" --startup-timeout 60
start mixed-r1 dynamic "$scenario" vantage_agent --run-id "$run_mixed" --robot r1 --startup-timeout 60
# (whichever of world and planner agent r1 meets first)
expect_exit mixed-r1 1 20 "of run '$run_mixed' uses static endpoint discovery, 'agent/r1@$run_mixed' dynamic"
expect_exit mixed-world 1 20 "participant 'agent/r1' of run '$run_mixed' uses dynamic endpoint discovery, 'world@$run_mixed' static"
kill_run "$run_mixed"

# 3. Another table (per-robot topics: robot r3 has topics of its own that the run's table
#    lacks): the stray agent stops, the run goes on without it.
export VANTAGE_TOPIC_LAYOUT=per-robot
start table-world static "$scenario" vantage_world --run-id "$run_table" --out "$work/table" --startup-timeout 60
start table-planner static "$scenario" vantage_planner --run-id "$run_table"
start table-r3 static "$other_scenario" vantage_agent --run-id "$run_table" --robot r3
expect_exit table-r3 1 20 "participant 'world' of run '$run_table' has another static endpoint table than 'agent/r3@$run_table'"
start table-r1 static "$scenario" vantage_agent --run-id "$run_table" --robot r1
start table-r2 static "$scenario" vantage_agent --run-id "$run_table" --robot r2
for name in table-world table-planner table-r1 table-r2; do
  wait_pid "${pid_of[$name]}" 120
  [ "$rc" -eq 0 ] || fail "$name of the run exited $rc (124: still running after 120 s)"
done
grep -Fq "participant 'agent/r3' of run '$run_table' has another static endpoint table" "$work/table-world.log" ||
  fail "the world did not warn about the stray agent r3"
"$bin/vantage" check --scenario "$scenario" --record "$work/table/run.jsonl" --compare "$work/dynamic/run.jsonl" ||
  fail "the run with a stray agent wrote another record than the plain run"
echo "PASS"
