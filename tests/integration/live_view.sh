#!/usr/bin/env bash
# View.Live / View.LiveRealTime: `vantage run --view` serves the run over the Foxglove
# WebSocket protocol (docs/view.md, "Live view"). Two clients of @foxglove/ws-protocol
# (tests/js/live_client.mjs) connect before the mission starts (--view-wait 2): one reads
# everything and must receive the same messages, in the same order, as the run's MCAP file;
# the other stops reading after its first message. The run must complete as ever (exit 0,
# a record `vantage check` accepts, an MCAP equal to it) and the world must count the stuck
# client's dropped messages (its queue is bounded: --view-queue 64 KiB).
#   live_view.sh <bin dir> <scenario> <domain> <port> <work dir> [extra vantage run flags...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
js="$here/../js"
bin="$1"; scenario="$2"; domain="$3"; port="$4"; work="$5"; shift 5
fail() { echo "FAIL: $*"; exit 1; }
[ -d "$js/node_modules/@foxglove/ws-protocol" ] || fail "$js/node_modules is missing: run deploy/setup.sh"
rm -rf "$work"; mkdir -p "$work"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
node "$js/live_client.mjs" --url "ws://127.0.0.1:$port" --out "$work/reader.jsonl" >"$work/reader.log" 2>&1 &
reader=$!; pids+=("$reader")
node "$js/live_client.mjs" --url "ws://127.0.0.1:$port" --out "$work/stuck.jsonl" --stall >"$work/stuck.log" 2>&1 &
pids+=("$!")
rc=0
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/dds" --quiet --view "$port" --view-wait 2 \
  --view-queue 65536 "$@" >"$work/run.log" 2>&1 || rc=$?
grep -v "^k=" "$work/run.log" | grep "view" || true
[ "$rc" -eq 0 ] || { cat "$work/run.log"; fail "vantage run --view exited with $rc"; }
wait "$reader" || { cat "$work/reader.log"; fail "the reading client failed"; }
cat "$work/reader.log" "$work/stuck.log"
check_flags=()
for a in "$@"; do [ "$a" = --realtime ] && check_flags+=(--realtime); done
"$bin/vantage" check --scenario "$scenario" --record "$work/dds/run.jsonl" "${check_flags[@]}" || fail "vantage check"
"$here/mcap_check.sh" "$work/dds/run.mcap" "$work/dds/run.jsonl"
node "$js/compare_live.mjs" --mcap "$work/dds/run.mcap" --received "$work/reader.jsonl" ||
  fail "the reading client did not receive the file's messages"
grep -Eq "^\[world\] info: view: live at ws://127\.0\.0\.1:$port" "$work/run.log" || fail "no URL printed"
grep -Eq "^\[world\] warning: view: client 127\.0\.0\.1:[0-9]+: [0-9]+ messages sent, [1-9][0-9]* dropped \(it did not keep up\)" \
  "$work/run.log" || fail "no drops counted for the client that stopped reading"
grep -Eq "^\[world\] info: view: client 127\.0\.0\.1:[0-9]+: [1-9][0-9]* messages sent, 0 dropped$" "$work/run.log" ||
  fail "the reading client is not counted with 0 drops"
echo PASS
