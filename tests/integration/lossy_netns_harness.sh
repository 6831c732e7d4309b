#!/usr/bin/env bash
# LossHarness.DropsUdpAndCleansUp: deploy/lossy-netns.sh itself.
#
#   lossy_netns_harness.sh <lossy-netns.sh> <work dir>
#
# Sends 2000 UDP datagrams to 127.0.0.1 inside a namespace with 30 % loss and asserts:
#   * the command sees only the loopback interface (nothing can leave the machine);
#   * both counters are right: 2000 UDP packets seen, some but not all dropped (with 2000
#     independent draws at 30 %, fewer than 400 or more than 800 drops has a probability
#     below 1e-20: the bounds cannot fail by chance);
#   * the command's exit status is passed on, and the namespace is gone afterwards, also
#     when the command fails.
# Exits 77 (skipped) when no network namespace with nftables can be made here.
set -euo pipefail
harness="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

status=0
"$harness" --loss 30 --stats "$work/udp.stats" -- bash -c '
  ip -o link show | cut -d: -f2 | tr -d " " >"$1/links"
  for _ in $(seq 2000); do echo x >/dev/udp/127.0.0.1/9; done
  exit 3' lossy "$work" 2>"$work/harness.log" || status=$?
cat "$work/harness.log"
if [ "$status" -eq 77 ]; then exit 77; fi
[ "$status" -eq 3 ] || fail "the command's exit status 3 came back as $status"
[ "$(cat "$work/links")" = "lo" ] || fail "the namespace has interfaces besides lo: $(tr '\n' ' ' <"$work/links")"
# shellcheck disable=SC1091
source "$work/udp.stats"
[ "$udp_packets" -eq 2000 ] || fail "counted $udp_packets UDP packets, sent 2000"
[ "$udp_dropped" -ge 400 ] && [ "$udp_dropped" -le 800 ] ||
  fail "dropped $udp_dropped of 2000 at 30 % loss"
ns=$(sed -n 's/^lossy-netns: namespace \([^ ]*\):.*/\1/p' "$work/harness.log")
[ -n "$ns" ] || fail "the harness did not name its namespace"
if ip netns list | grep -qw "$ns"; then fail "namespace $ns still exists after the run"; fi

# Bad usage is refused before anything is made.
bad=0
"$harness" --loss 101 true 2>/dev/null || bad=$?
[ "$bad" -eq 2 ] || fail "--loss 101 gave exit $bad, expected 2"
echo "PASS"
