#!/usr/bin/env bash
# Cli.ExitCodes: every Vantage executable (the `vantage` command and the three processes)
# exits 2 on a command-line error, with one message naming the command, flag or value at
# fault, and 0 on --help / --version (vantage/app/command_line.hpp). Bad input found after
# parsing (an unknown robot, a missing scenario file) exits 2 too, as a log line of the
# process. Nothing here reaches DDS: every case fails before a participant is created.
#   cli_exit_codes.sh <bin dir> <scenario> <work dir>
set -uo pipefail
bin="$1"; scenario="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0

# expect <exit code> <text expected in stderr, or "" for none> <command...>
expect() {
  local want="$1" text="$2"; shift 2
  local rc=0
  "$@" >"$work/out" 2>"$work/err" </dev/null || rc=$?
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL: '$*' exited $rc, expected $want; stderr:"; cat "$work/err"; failures=$((failures + 1)); return
  fi
  if [ -n "$text" ] && ! grep -Fq -- "$text" "$work/err"; then
    echo "FAIL: '$*': stderr lacks: $text; it says:"; cat "$work/err"; failures=$((failures + 1)); return
  fi
  echo "ok: '$*' -> $rc${text:+ ($text)}"
}
# expect_stdout <text expected in stdout> <command...>: exit 0
expect_stdout() {
  local text="$1"; shift
  expect 0 "" "$@"
  grep -Fq -- "$text" "$work/out" || { echo "FAIL: '$*': stdout lacks: $text"; failures=$((failures + 1)); }
}

v="$bin/vantage"
# Unknown command, none at all.
expect 2 "vantage: unknown command 'frobnicate' (commands: plan, sim, run, check, export, compare, certs)" "$v" frobnicate
expect 2 "vantage: a command is required (commands: plan, sim, run, check, export, compare, certs)" "$v"
# Unknown flag: named, even when a required flag is missing too.
expect 2 "vantage sim: unknown flag '--frob'" "$v" sim --frob
expect 2 "vantage: unknown flag '--frob'" "$v" --frob
expect 2 "vantage run: unexpected argument 'extra'" "$v" run --scenario "$scenario" extra
# Bad values.
expect 2 "vantage run: --domain: Value 300 not in range 0 to 232" "$v" run --scenario "$scenario" --domain 300
expect 2 "vantage run: --run-id: a run id must not be empty" "$v" run --scenario "$scenario" --run-id ''
expect 2 "vantage run: --run-id: a run id has at most 48 characters, got 49" "$v" run --scenario "$scenario" --run-id "$(printf 'r%.0s' $(seq 49))"
expect 2 "vantage sim: --log-level: loud not in {trace,debug,info,warn,error,off}" "$v" sim --scenario "$scenario" --log-level loud
expect 2 "vantage plan: Could not convert: --options = two" "$v" plan --scenario "$scenario" --options two
# Missing required flag or value.
expect 2 "vantage sim: --scenario is required" "$v" sim
expect 2 "vantage check: --record is required" "$v" check --scenario "$scenario"
expect 2 "vantage export: --mcap is required" "$v" export --scenario "$scenario" --record /nonexistent.jsonl
expect 2 "export: /nonexistent.jsonl: cannot open run record" "$v" export --scenario "$scenario" --record /nonexistent.jsonl --mcap /tmp/never.mcap
expect 2 "--view: 'x' is not a port" "$v" run --scenario "$scenario" --view x
expect 2 "vantage plan: --scenario: 1 required TEXT missing" "$v" plan --scenario
# Help and version.
expect_stdout "--scenario" "$v" sim --help
expect_stdout "Subcommands:" "$v" --help
expect_stdout "vantage 0.1.0" "$v" --version
# Bad input after parsing: a log line of the command, exit 2.
expect 2 "[vantage] error:" "$v" sim --scenario "$work/no-such-scenario.yaml"
expect 2 "--mode: expected centralised, decentralised or coordinated, got 'sideways'" "$v" sim --scenario "$scenario" --mode sideways
# An exact centralised search beyond its budget (docs/model.md §6, "Search size") is refused
# before it starts when no time budget is given, naming the ways out; with one, or planned
# per robot, the same scenario plans.
large="$(dirname "$0")/scenarios/sixteen-robots-short.yaml"
too_large="exact centralised search of 'sixteen-robots-short' has 3^(3*16)"
ways_out="--deadline SECONDS (vantage plan) or --plan-budget SECONDS (vantage run, vantage_planner), or a budget of search nodes per plan, --node-budget NODES; or plan robot by robot: mode: coordinated (--mode coordinated)"
expect 2 "$too_large" "$v" plan --scenario "$large" --mode centralised
expect 2 "$ways_out" "$v" plan --scenario "$large" --mode centralised
expect 2 "$too_large" "$v" run --scenario "$large" --mode centralised --out "$work/large-run"
expect 2 "$ways_out" "$v" run --scenario "$large" --mode centralised --out "$work/large-run"
test ! -e "$work/large-run" || { echo "FAIL: the refused run wrote $work/large-run"; failures=$((failures + 1)); }
expect 2 "$too_large" "$v" sim --scenario "$large" --mode centralised --out "$work/large-sim"
expect_stdout '"mode":"centralised"' "$v" plan --scenario "$large" --mode centralised --deadline 0.05
expect_stdout '"mode":"decentralised"' "$v" plan --scenario "$large"
# More processes than the built-in profile's 32 participant ids per domain: refused up front.
{ sed -n '1,/^robots:/p' "$large"
  for i in $(seq 32); do echo "  - {id: r$i, pose: [$((i * 10)).0, -40.0, 0.0], speed: 1.0, max_turn_rate: 0.6, sensor: {fov: 3.14, range: 20.0, bearing_sigma: 0.05}}"; done
  sed -n '/^targets:/,$p' "$large"; } >"$work/crowd.yaml"
expect 2 "run: 32 robots make 33 processes (the world, an agent per robot), but the built-in localhost profile finds at most 32 per DDS domain" \
  "$v" run --scenario "$work/crowd.yaml" --out "$work/crowd-run"
# Endpoint discovery: static or dynamic, on vantage run and on every process.
expect 2 "--discovery: bogus not in {static,dynamic}" "$v" run --scenario "$scenario" --discovery bogus --out "$work/bogus-discovery"
# A sensor so precise that the filter would lose its precision (docs/scenario.md, bounds):
# refused before anything starts, naming the file, line and key (it used to start, and every
# process died at step 1 on a non-finite estimate).
sed 's/bearing_sigma: [0-9.e-]*/bearing_sigma: 1e-12/' "$scenario" >"$work/sharp.yaml"
sharp_line=$(grep -n -m1 'bearing_sigma: 1e-12' "$work/sharp.yaml" | cut -d: -f1)
sharp="$work/sharp.yaml:$sharp_line: robots[0].sensor.bearing_sigma: must be >= 1.97e-06"
expect 2 "$sharp" "$v" run --scenario "$work/sharp.yaml" --out "$work/sharp-run"
expect 2 "$sharp" "$v" sim --scenario "$work/sharp.yaml" --out "$work/sharp-sim"
# Small problems are never refused.
expect_stdout '"status":"optimal"' "$v" plan --scenario "$scenario"

if [ -x "$bin/vantage_world" ]; then
  for p in vantage_world vantage_planner vantage_agent; do
    expect 2 "$p: unknown flag '--frob'" "$bin/$p" --frob
    expect 2 "$p: --domain: Value 999 not in range 0 to 232" "$bin/$p" --scenario "$scenario" --domain 999
    expect 2 "$p: --log-level: loud not in {trace,debug,info,warn,error,off}" "$bin/$p" --scenario "$scenario" --log-level loud
    expect 2 "$p: --run-id: a run id may only hold letters, digits, '.', '_' and '-'" "$bin/$p" --scenario "$scenario" --run-id 'a@b'
    expect 2 "$p: --startup-timeout: must be > 0 and at most 86400 seconds, got 0" "$bin/$p" --scenario "$scenario" --startup-timeout 0
    expect 2 "$p: --discovery-window: expected a number of seconds, got 'soon'" "$bin/$p" --scenario "$scenario" --discovery-window soon
    expect 2 "$p: --discovery: x not in {static,dynamic}" "$bin/$p" --scenario "$scenario" --discovery x
    expect 2 "$p: --start-key: expected <ns since the epoch>.<pid>, got 'early'" "$bin/$p" --scenario "$scenario" --start-key early
    robot_flag=(); [ "$p" != vantage_agent ] || robot_flag=(--robot r1)
    expect 2 "$sharp" "$bin/$p" --scenario "$work/sharp.yaml" "${robot_flag[@]}"
    expect_stdout "--log-level" "$bin/$p" --help
    expect_stdout "--run-id" "$bin/$p" --help
  done
  expect_stdout "--strict" "$bin/vantage_world" --help
  expect 2 "vantage_world: --scenario is required" "$bin/vantage_world"
  expect 2 "vantage_agent: --robot is required" "$bin/vantage_agent" --scenario "$scenario"
  expect 2 "[agent r9] error: --robot: no robot 'r9' in $scenario" "$bin/vantage_agent" --scenario "$scenario" --robot r9
  expect 2 "[planner] error: --method: expected eets or eets+sqp, got 'best'" "$bin/vantage_planner" --scenario "$scenario" --method best
  expect 2 "[planner] error: the $too_large" "$bin/vantage_planner" --scenario "$large" --mode centralised
  # --secure: the missing file of the process's identity is named (before any participant).
  expect 2 "[agent r1] error: DDS Security: identity CA certificate '$work/no-certs/ca.pem' does not exist" \
    "$bin/vantage_agent" --scenario "$scenario" --robot r1 --secure "$work/no-certs"
  mkdir -p "$work/half-certs" && touch "$work/half-certs/ca.pem" "$work/half-certs/world.pem"
  expect 2 "[world] error: DDS Security: private key '$work/half-certs/world.key' does not exist" \
    "$bin/vantage_world" --scenario "$scenario" --out "$work/world-out" --secure "$work/half-certs"
fi

# vantage certs: bad input refused before openssl runs.
expect 2 "--mode: expected centralised, decentralised or coordinated, got 'sideways'" "$v" certs --scenario "$scenario" --mode sideways
sed 's/- id: r1$/- id: "r 1"/' "$scenario" >"$work/spaced-id.yaml"
expect 2 "robot id 'r 1': secure runs need ids of 1-64 characters" "$v" certs --scenario "$work/spaced-id.yaml" --dir "$work/certs"
expect 2 "robot id 'r 1': secure runs need ids of 1-64 characters" "$v" run --scenario "$work/spaced-id.yaml" --secure "$work/certs"
expect_stdout "agent.r2: $work/certs/ca.pem" "$v" certs --scenario "$scenario" --dir "$work/certs" --list

if [ "$failures" -ne 0 ]; then echo "FAIL: $failures cases"; exit 1; fi
echo PASS
