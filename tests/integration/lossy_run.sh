#!/usr/bin/env bash
# Run.LockstepUnderLoss: a lockstep `vantage run` in a network namespace that drops a share
# of all UDP packets at random (deploy/lossy-netns.sh) writes the record of a loss-free run,
# bit for bit (timings aside). Asserts identity, never time.
#
#   lossy_run.sh <bin dir> <lossy-netns.sh> <loss %> <scenario> <work dir> [extra run/sim flags...]
#
# Asserts:
#   * packets really were dropped (the namespace's nftables counters: dropped > 0), so the
#     DDS traffic goes over UDP (the localhost profile has no shared-memory transport) and
#     the reliable protocol had to repair;
#   * vantage run exits 0 and its record passes the checker and equals the in-process
#     reference (`vantage sim`, no DDS) bit for bit: `vantage check --compare`;
#   * no robot or planner was lost on the way (a lost peer would change the record too, but
#     the log names the reason).
# Exits 77 (skipped) when no network namespace with nftables can be made here (not root,
# no nftables): CTest SKIP_RETURN_CODE.
set -euo pipefail
bin="$1"; harness="$2"; loss="$3"; scenario="$4"; work="$5"; shift 5
rm -rf "$work"; mkdir -p "$work"

fail() {
  if [ -f "$work/run.log" ]; then
    echo "---- vantage run log (first 40 and last 40 lines) ----"
    head -n 40 "$work/run.log"; echo "..."; tail -n 40 "$work/run.log"
  fi
  echo "FAIL: $*"; exit 1
}

"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet "$@" >"$work/sim.log" 2>&1 || {
  cat "$work/sim.log"; fail "vantage sim exited non-zero"; }

status=0
"$harness" --loss "$loss" --stats "$work/udp.stats" -- \
  "$bin/vantage" run --scenario "$scenario" --domain 0 --out "$work/dds" --quiet "$@" >"$work/run.log" 2>&1 ||
  status=$?
if [ "$status" -eq 77 ]; then
  grep "SKIP" "$work/run.log" || true
  exit 77
fi
grep "^lossy-netns:" "$work/run.log" || true
[ -f "$work/udp.stats" ] || fail "the loss harness wrote no packet counters"
# shellcheck disable=SC1091
source "$work/udp.stats"
echo "UDP packets: $udp_packets, dropped: $udp_dropped"
[ "$status" -eq 0 ] || fail "vantage run exited $status at $loss % UDP loss"
[ "${udp_dropped:-0}" -gt 0 ] || fail "no UDP packet was dropped: the loss did not apply to the DDS traffic"
if grep -Eq "lost at step|left at step|startup timeout" "$work/run.log"; then
  fail "a peer was lost or timed out during the run"
fi
"$bin/vantage" check --scenario "$scenario" --record "$work/dds/run.jsonl" --compare "$work/sim/run.jsonl" "$@" ||
  fail "the record at $loss % loss differs from the in-process run or fails the checker"
echo "PASS"
