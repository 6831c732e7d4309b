#!/usr/bin/env bash
# Security.Impostor*: a participant WITHOUT certificates that copies a secured run's process
# (its name, its GUID prefix and announced properties, all sent in the clear) must change
# nothing (docs/protocol.md, "Security"; tests/integration/impostor.cpp).
#
#   impostor.sh <bin dir> <impostor> <scenario> <domain> <work dir> [run flags...]
#
# Cases, one secured `vantage run` each (one after the other, on one domain):
#   world-before   the world's name and identity prefix bytes, on the domain before the run
#                  starts (it made the world refuse to start, exit 6);
#   world-full-before  the world's whole GUID prefix and properties, taken by an impostor on
#                  the domain before the run, as soon as the world announces itself (before the
#                  others start: the paced start): Fast DDS created its record of the world's GUID
#                  from the impostor's announcement and never authenticated the real one, so an
#                  agent never saw the world (exit 7 after the startup timeout);
#   world, planner, agent-r1   the victim's whole GUID prefix and properties, copied once
#                  the mission began; the impostor leaves mid-run (its disposal of the GUID made every
#                  process drop the victim: planner and agents exited 4 "the world was lost").
# Each asserts: the run exits 0 with every line, `vantage check` accepts the record, nobody
# refused to start, exited 4 or lost a robot or the planner.
set -euo pipefail
bin="$1"; impostor="$2"; scenario="$3"; domain="$4"; work="$5"; shift 5
rm -rf "$work"; mkdir -p "$work"
check_flags=()
[[ " $* " == *" --realtime "* ]] && check_flags+=(--realtime)
steps=$(sed -n 's/^steps: *\([0-9]*\).*/\1/p' "$scenario")

imp_pid=""
cleanup() { [ -n "$imp_pid" ] && kill -TERM "$imp_pid" 2>/dev/null || true; }
trap cleanup EXIT
fail() {
  for f in "$work"/*.log; do echo "---- $f (last 30 lines)"; tail -n 30 "$f"; done
  echo "FAIL: $*"; exit 1
}

"$bin/vantage" certs --scenario "$scenario" --dir "$work/security" >"$work/certs.log" 2>&1 || fail "vantage certs failed"

run_case() {  # case name identity copy when (before: on the domain before the run; during)
  local case=$1 name=$2 identity=$3 copy=$4 when=$5 run_id="impostor-$1-$domain"
  shift 5
  local out="$work/$case" log="$work/run-$case.log" ilog="$work/impostor-$case.log"
  local run_pid
  launch_impostor() {
    "$impostor" --domain "$domain" --run-id "$run_id" --name "$name" --identity "$identity" --copy "$copy" \
      --duration 200 >"$ilog" 2>&1 &
    imp_pid=$!
  }
  impostor_in_place() {
    for _ in $(seq 400); do grep -q "impostor: participant" "$ilog" && return 0; sleep 0.05; done
    fail "$case: the impostor did not take the victim's place"
  }
  start_impostor() { launch_impostor; impostor_in_place; }
  lines_at_least() {  # n: wait for the record to have n lines (or the run to end)
    for _ in $(seq 1200); do
      [ "$(wc -l <"$out/run.jsonl" 2>/dev/null || echo 0)" -ge "$1" ] && return 0
      kill -0 "$run_pid" 2>/dev/null || return 0
      sleep 0.05
    done
  }
  if [ "$when" = before ]; then  # on the domain before the run
    # Copying the whole GUID it waits for the victim's first announcement and takes it at once.
    if [ "$copy" = identity ]; then start_impostor; else launch_impostor; fi
  fi
  "$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$out" --quiet \
    --secure "$work/security" "$@" >"$log" 2>&1 &
  run_pid=$!
  if [ "$when" = during ]; then  # the victim's GUID, once the mission began
    lines_at_least 1
    start_impostor
  fi
  impostor_in_place
  # Its announcements reach everyone (two announcement periods), then it leaves mid-run (a
  # disposal of the GUID it uses).
  sleep 0.5
  lines_at_least $((steps / 3))
  kill -0 "$run_pid" 2>/dev/null || fail "$case: the run ended before the impostor left"
  grep -q "impostor: participant" "$ilog" || fail "$case: the impostor never took the victim's place"
  kill -TERM "$imp_pid" 2>/dev/null || true
  wait "$imp_pid" || fail "$case: the impostor failed"
  imp_pid=""
  local rc=0
  wait "$run_pid" || rc=$?
  [ "$rc" -eq 0 ] || fail "$case: vantage run --secure exited $rc with the impostor"
  local lines; lines=$(wc -l <"$out/run.jsonl")
  [ "$lines" -eq $((steps + 1)) ] || fail "$case: $lines record lines, expected $((steps + 1))"
  ! grep -q "refusing to start" "$log" || fail "$case: a process refused to start"
  ! grep -q "exited with 4\|the world was lost" "$log" || fail "$case: a process took the world for lost"
  ! grep -q "lost at step" "$log" || fail "$case: a robot or the planner was taken for lost"
  "$bin/vantage" check --scenario "$scenario" --record "$out/run.jsonl" "${check_flags[@]}" >"$work/check-$case.log" 2>&1 ||
    fail "$case: vantage check rejected the record"
  echo "$case: $(head -n 1 "$ilog" | cut -c1-120)"
  echo "$case: exit 0, $lines lines, $(tail -n 1 "$work/check-$case.log")"
}

cases="${IMPOSTOR_CASES:-world-before world planner agent-r1}"  # Security.ImpostorFullGuidAtStart*: world-full-before
for c in $cases; do
  case "$c" in
    world-before) run_case world-before world world identity before "$@" ;;
    world-full-before) run_case world-full-before world world full before "$@" ;;
    world) run_case world world world full during "$@" ;;
    planner) run_case planner planner planner full during "$@" ;;
    agent-r1) run_case agent-r1 agent/r1 agent.r1 full during "$@" ;;
    *) fail "unknown case '$c'" ;;
  esac
done
echo "PASS"
