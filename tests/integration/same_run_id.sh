#!/usr/bin/env bash
# Run.SameRunIdAtOnce[RealTime]: two `vantage run --run-id X` started at the same instant on
# one domain (docs/protocol.md, "Runs"): exactly one of them goes on, and completes with a
# record `vantage check` accepts; the other refuses, exit 6, naming the other's process.
# Repeated <tries> times, each with a run id of its own.
#
#   same_run_id.sh <bin dir> <scenario> <domain> <work dir> <tries> [extra vantage run flags...]
#
# With --realtime among the flags the record is checked with `vantage check --realtime`.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; tries="$5"; shift 5
rm -rf "$work"; mkdir -p "$work"
check_flags=()
[[ " $* " == *" --realtime "* ]] && check_flags+=(--realtime)
run_id=""
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  [ -z "$run_id" ] || kill_run "$run_id"
}
trap cleanup EXIT
steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")

for try in $(seq 1 "$tries"); do
  run_id="same-id-$domain-$$-$try"
  pids=()
  for side in a b; do
    "$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/$try$side" \
      --quiet "$@" >"$work/$try$side.log" 2>&1 &
    pids+=("$!")
  done
  codes=()
  for p in "${pids[@]}"; do
    wait_pid "$p" 120
    [ "$rc" -ne 124 ] || fail "try $try: a vantage run of run id $run_id did not end within 120 s"
    codes+=("$rc")
  done
  pids=()
  echo "try $try: exit codes ${codes[*]}"
  case "${codes[*]}" in
    "0 6") won=a; refused=b ;;
    "6 0") won=b; refused=a ;;
    *) fail "try $try: expected one run to complete (0) and the other to refuse (6), got ${codes[*]}" ;;
  esac
  grep -Eq "another '[a-z/0-9]+' of run '$run_id' is already on DDS domain $domain: refusing to start" \
    "$work/$try$refused.log" || fail "try $try: the refused run did not say which process of the other it met"
  record="$work/$try$won/run.jsonl"
  n=$(wc -l <"$record")
  [ "$n" -eq $((steps + 1)) ] || fail "try $try: the run that went on wrote $n record lines, expected $((steps + 1))"
  "$bin/vantage" check "${check_flags[@]}" --scenario "$scenario" --record "$record" >"$work/check.log" 2>&1 ||
    fail "try $try: vantage check refuses the record of the run that went on"
  ! grep -q "robots lost: [^n]" "$work/$try$won.log" || fail "try $try: the run that went on lost a robot"
  wait_gone "$run_id" 5 || fail "try $try: processes of run $run_id left: $(run_pids "$run_id" | tr '\n' ' ')"
  run_id=""
done
echo "PASS"
