#!/usr/bin/env bash
# View.PortInUse: a live-view port that is taken is a clear error at start (exit 2), never a
# run without its view: `vantage run --view` refuses before any process starts, and so does
# `vantage_world --view` by itself, and `vantage_view --view` before it joins any run
# (docs/view.md); `vantage_view --secure` is refused the same way (a secured run publishes no
# view feed).
#   view_port_in_use.sh <bin dir> <scenario> <domain> <port> <work dir>
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; port="$4"; work="$5"
rm -rf "$work"; mkdir -p "$work"
node -e "require('net').createServer().listen($port, '127.0.0.1', () => console.log('listening'))" >"$work/holder.log" 2>&1 &
holder=$!
trap 'kill $holder 2>/dev/null || true' EXIT
for _ in $(seq 100); do grep -q listening "$work/holder.log" && break; sleep 0.05; done
grep -q listening "$work/holder.log" || fail "could not hold port $port"
expect_exit 2 "the live view cannot listen on 127\.0\.0\.1:$port: Address already in use" "$work/run.log" \
  "$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/run" --quiet --view "$port"
[ ! -e "$work/run/run.jsonl" ] || fail "a run started without its view"
expect_exit 2 "view: cannot listen on 127\.0\.0\.1:$port: .*in use" "$work/world.log" \
  "$bin/vantage_world" --scenario "$scenario" --domain "$domain" --out "$work/world" --view "$port"
expect_exit 2 "not an IPv4 address" "$work/address.log" \
  "$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/run" --quiet --view "$port" --view-address nowhere
expect_exit 2 "error: view: the live view cannot listen on 127\.0\.0\.1:$port: Address already in use" "$work/view.log" \
  "$bin/vantage_view" --domain "$domain" --run-id port-in-use --view "$port"
expect_exit 2 "error: view: --secure is not supported: a run under --secure publishes no view feed" "$work/view-secure.log" \
  "$bin/vantage_view" --domain "$domain" --run-id port-in-use --view 0 --secure "$work"
echo PASS
