#!/usr/bin/env bash
# View.McapFaults: the MCAP checks can fail, and `vantage export` refuses what it must
# (docs/view.md, docs/failures.md). No DDS: `vantage sim` writes the reference files.
#   - the reference reader accepts sim's run.mcap and finds it equal to run.jsonl;
#   - it rejects the file with one byte of a chunk changed (chunk CRC), with a byte of the
#     footer's summary CRC changed, cut short (a run that died), and the file against a
#     record one value of which differs;
#   - `vantage export` of sim's record writes the very same file as sim; of a record
#     `vantage check` rejects it exits 2 naming the line; of an unreadable record 2 naming
#     the file; to a full disk (/dev/full) 5 naming the file.
#   mcap_faults.sh <bin dir> <scenario> <work dir>
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$1"; scenario="$2"; work="$3"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
rm -rf "$work"; mkdir -p "$work"
"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --quiet >"$work/sim.log" 2>&1 || { cat "$work/sim.log"; fail "vantage sim"; }
mcap="$work/sim/run.mcap"; record="$work/sim/run.jsonl"
"$here/mcap_check.sh" "$mcap" "$record" || fail "the reference reader rejects a good file"

must_reject() {  # <file> <record> <what the reader must find> <description>
  local out rc=0
  out=$("$here/mcap_check.sh" "$1" "$2" 2>&1) || rc=$?
  echo "$out"
  [ "$rc" -ne 0 ] || fail "the reader accepted $4"
  grep -Eq "$3" <<<"$out" || fail "the reader did not say '$3' of $4"
}
size=$(stat -c %s "$mcap")
cp "$mcap" "$work/chunk.mcap"
printf '\x7f' | dd of="$work/chunk.mcap" bs=1 seek=$((size / 2)) conv=notrunc status=none
must_reject "$work/chunk.mcap" "$record" "chunk CRC" "a changed byte in a chunk"
cp "$mcap" "$work/summary.mcap"
# The footer's summary CRC (before the closing magic): the summary no longer matches it.
printf '\x7f' | dd of="$work/summary.mcap" bs=1 seek=$((size - 8 - 4)) conv=notrunc status=none
must_reject "$work/summary.mcap" "$record" "summary CRC" "a summary that does not match its CRC"
head -c $((size * 2 / 3)) "$mcap" >"$work/cut.mcap"
must_reject "$work/cut.mcap" "$record" "truncated|end of the file|magic" "a file cut short"
# One estimate of line 5 differs from the file's: the values are compared, not only read.
awk 'NR == 6 { sub(/"estimate":\[/, "\"estimate\":[1" ) } { print }' "$record" >"$work/other.jsonl"
cmp -s "$record" "$work/other.jsonl" && fail "could not change the record"
must_reject "$mcap" "$work/other.jsonl" "line k=5: estimate" "a record that differs from the file"

"$bin/vantage" export --scenario "$scenario" --record "$record" --mcap "$work/export.mcap" || fail "export of a good record"
cmp "$mcap" "$work/export.mcap" || fail "vantage export wrote another file than vantage sim"

expect_exit 2 "export: .*other.jsonl is not a record .vantage check. accepts.*k=5" "$work/reject.log" \
  "$bin/vantage" export --scenario "$scenario" --record "$work/other.jsonl" --mcap "$work/bad.mcap"
[ ! -e "$work/bad.mcap" ] || fail "export of a rejected record left a file"
printf '{"k":0,"robots":[' >"$work/broken.jsonl"
expect_exit 2 "export: .*broken.jsonl:1" "$work/broken.log" \
  "$bin/vantage" export --scenario "$scenario" --record "$work/broken.jsonl" --mcap "$work/bad.mcap"
if [ -w /dev/full ]; then
  expect_exit 5 "cannot write /dev/full: No space left on device" "$work/full.log" \
    "$bin/vantage" export --scenario "$scenario" --record "$record" --mcap /dev/full
else
  echo "(no /dev/full here: the full-disk case is left to Run.McapDiskFull)"
fi
echo PASS
