#!/usr/bin/env bash
# Run.RecordDiskFull / Run.PlotDiskFull / Run.McapDiskFull[RealTime]: an output that cannot
# be written stops the run at once, naming the file; it is never silently cut
# (docs/failures.md).
#
# `vantage run --out DIR` with DIR on a tiny tmpfs (mounted here, so root only: skipped with
# a message otherwise):
#   record  20 KiB, --no-mcap: run.jsonl fills it after a few dozen lines. The world exits 5
#           at that line, every process stops, and vantage run exits 5 with a message naming
#           run.jsonl and "No space left on device".
#   plot    room for the record (measured on an in-process run of the same scenario) and
#           one page more: run.jsonl is complete, plot.svg does not fit. vantage run exits 5
#           naming plot.svg (--no-mcap, as above).
#   mcap    room for the record and half of run.mcap (docs/view.md): the MCAP fills it in
#           mid-run; vantage run exits 5 naming run.mcap and the line, and run.jsonl holds
#           the lines up to that one.
#
#   output_full.sh <bin dir> <scenario> <domain> <work dir> <record|plot|mcap> [--realtime]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; what="$5"; shift 5
case "$what" in record|plot|mcap) ;; *) echo "output_full.sh: bad <what> '$what'"; exit 2 ;; esac
run_flags=("$@")
[ "$what" = mcap ] || run_flags+=(--no-mcap)
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: mounting a small tmpfs needs root"
  exit 0
fi
rm -rf "$work"; mkdir -p "$work/full"
run_id="output-full-$domain-$$"
mounted=0
cleanup() {
  kill_run "$run_id"
  [ "$mounted" -eq 0 ] || umount "$work/full" 2>/dev/null || umount -l "$work/full" || true
}
trap cleanup EXIT

page=4096
if [ "$what" = record ]; then
  size=$((5 * page))
  file=run.jsonl
elif [ "$what" = mcap ]; then
  "$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet >"$work/sim.log" 2>&1 || fail "vantage sim failed"
  bytes=$(stat -c %s "$work/sim/run.jsonl")
  mcap_bytes=$(stat -c %s "$work/sim/run.mcap")
  size=$(((bytes + 2048 + mcap_bytes / 2 + page - 1) / page * page))
  file=run.mcap
else
  "$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet >"$work/sim.log" 2>&1 || fail "vantage sim failed"
  bytes=$(stat -c %s "$work/sim/run.jsonl")
  plot_bytes=$(stat -c %s "$work/sim/plot.svg")
  # The distributed record differs only in its timings' digits: 2 KiB of slack, then one
  # free page, less than the plot needs.
  size=$(((bytes + 2048 + page - 1) / page * page + page))
  [ "$plot_bytes" -gt $((2 * page)) ] || fail "the plot ($plot_bytes bytes) is too small for this test"
  file=plot.svg
fi
mount -t tmpfs -o size=$size tmpfs "$work/full"
mounted=1
echo "tmpfs of $size bytes at $work/full"

rc=0
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/full/out" --quiet \
  "${run_flags[@]}" >"$work/run.log" 2>&1 || rc=$?
echo "vantage run exited with $rc"
[ "$rc" -eq 5 ] || fail "vantage run exited with $rc, expected 5 (the output could not be written)"
wait_gone "$run_id" 5 || fail "processes of the run left: $(run_pids "$run_id" | tr '\n' ' ')"
grep -Eq "^\[world\] error: cannot write $work/full/out/$file: No space left on device" "$work/run.log" ||
  fail "the world did not name $file and the full disk"
grep -Eq "^\[vantage\] error: run: the world exited with 5 \(the output could not be written\)" "$work/run.log" ||
  fail "the launcher did not say the world could not write its output"
grep -q "lambda_min" "$work/run.log" && fail "a summary was printed for a run whose output failed"
grep -E "^\[(world|vantage)\] error" "$work/run.log"
if [ "$what" = record ]; then
  lines=$(wc -l <"$work/full/out/run.jsonl" || echo 0)
  steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
  [ "$lines" -lt "$steps" ] || fail "the record has $lines lines: the disk did not fill up"
  grep -q "at line k=$lines)" "$work/run.log" || fail "the message does not name the line whose write failed (k=$lines)"
elif [ "$what" = mcap ]; then
  # Line k goes to run.jsonl, then its chunk to run.mcap: the record holds line k too.
  lines=$(wc -l <"$work/full/out/run.jsonl" || echo 0)
  steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
  [ "$lines" -gt 1 ] && [ "$lines" -le "$steps" ] || fail "the record has $lines lines: the MCAP did not fill up mid-run"
  grep -q "at line k=$((lines - 1)))" "$work/run.log" ||
    fail "the message does not name the line whose chunk failed (k=$((lines - 1)))"
else
  [ "$(wc -l <"$work/full/out/run.jsonl")" -eq "$(wc -l <"$work/sim/run.jsonl")" ] ||
    fail "the record is not complete although it fitted"
fi
echo "PASS"
