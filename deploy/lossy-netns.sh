#!/usr/bin/env bash
# lossy-netns.sh: run a command in a network namespace of its own where a given share of
# the UDP packets is dropped at random (what a lossy radio link does to DDS).
#
#   deploy/lossy-netns.sh [--loss P] [--stats FILE] [--quiet] [--] COMMAND [ARGS...]
#
#   --loss P      percent of UDP packets dropped, an integer 0..100 (default 20). Every UDP
#                 packet sent inside the namespace (all of it goes over its loopback) passes
#                 the nftables input hook once and is dropped there with probability P/100,
#                 independently of every other packet. Dropped on input, not output, so the
#                 sender's sendto() succeeds as on a real lossy link (a drop on output
#                 fails the send with EPERM, which the sender would notice).
#   --stats FILE  also write "udp_packets=N" and "udp_dropped=D" lines to FILE.
#   --quiet       no summary line on stderr.
#
# As root: creates a fresh namespace (`ip netns add vantage-loss-<pid>-<random>`) with only
# `lo`, up; installs the nftables table `inet lossy` there; runs COMMAND inside it
# (`ip netns exec`, same user, same files, only the network is different); prints on stderr
#   lossy-netns: namespace vantage-loss-4242-1234: loss 20 %: dropped 3503 of 17390 UDP packets (20.1 %)
# and always removes the namespace again (also on Ctrl-C or an error): what is still
# running inside it is stopped first (TERM, then KILL after 2 s).
#
# Nothing can leave the machine from inside: the namespace has no interface but `lo`.
# Vantage's localhost profile is UDPv4 only (no shared memory transport), so the loss
# applies to every DDS message, discovery included.
#
# Exit status: that of COMMAND; 77 when a namespace with nftables cannot be made here (not
# root, `ip netns` or `nft` missing or not permitted): tests map 77 to "skipped"
# (CTest SKIP_RETURN_CODE); 2 for bad usage.
#
# Example:  deploy/lossy-netns.sh --loss 20 build/bin/vantage run --scenario scenarios/default.yaml --out out/lossy
set -euo pipefail

readonly kSkip=77
loss=20
stats=""
quiet=0

usage() {
  sed -n '2,31p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --loss)
      [[ $# -ge 2 ]] || usage
      loss="$2"; shift 2 ;;
    --stats)
      [[ $# -ge 2 ]] || usage
      stats="$2"; shift 2 ;;
    --quiet) quiet=1; shift ;;
    --) shift; break ;;
    -h|--help) usage ;;
    -*) echo "lossy-netns: unknown option '$1'" >&2; usage ;;
    *) break ;;
  esac
done
[[ $# -ge 1 ]] || usage
if ! [[ "$loss" =~ ^[0-9]+$ ]] || (( 10#$loss > 100 )); then
  echo "lossy-netns: --loss must be an integer percentage 0..100, got '$loss'" >&2
  exit 2
fi
loss=$((10#$loss))

skip() {
  echo "lossy-netns: SKIP: $*" >&2
  exit "$kSkip"
}

[[ "$(id -u)" -eq 0 ]] || skip "needs root to make a network namespace with nftables (running as uid $(id -u))"
command -v ip >/dev/null 2>&1 || skip "'ip' (iproute2) not found"
command -v nft >/dev/null 2>&1 || skip "'nft' (package nftables) not found"

ns="vantage-loss-$$-$RANDOM"
created=0

stop_namespace() {
  local status=$?
  trap - EXIT INT TERM
  if [[ "$created" -eq 1 ]]; then
    # Processes left inside (a command that forked and exited) are ours: stop them so that
    # nothing outlives the namespace's name.
    local pids
    pids=$(ip netns pids "$ns" 2>/dev/null || true)
    if [[ -n "$pids" ]]; then
      # shellcheck disable=SC2086
      kill -TERM $pids 2>/dev/null || true
      for _ in $(seq 20); do
        pids=$(ip netns pids "$ns" 2>/dev/null || true)
        [[ -z "$pids" ]] && break
        sleep 0.1
      done
      # shellcheck disable=SC2086
      [[ -z "$pids" ]] || kill -KILL $pids 2>/dev/null || true
    fi
    ip netns delete "$ns" 2>/dev/null || echo "lossy-netns: could not delete namespace $ns" >&2
  fi
  exit "$status"
}
trap stop_namespace EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

ip netns add "$ns" 2>/dev/null || skip "'ip netns add' is not permitted here"
created=1
ip -n "$ns" link set lo up 2>/dev/null || skip "cannot bring up lo in a new namespace"

# Two rules: count every UDP packet, then drop P % of them (numgen draws 0..99 per packet).
if ! ip netns exec "$ns" nft -f - 2>/dev/null <<EOF
table inet lossy {
  chain in {
    type filter hook input priority 0; policy accept;
    meta l4proto udp counter
    meta l4proto udp numgen random mod 100 < $loss counter drop
  }
}
EOF
then
  skip "nftables rules cannot be installed in a network namespace here"
fi

# Counter values of the two rules, in order: "<seen> <dropped>".
read_counters() {
  ip netns exec "$ns" nft list chain inet lossy in 2>/dev/null |
    sed -n 's/.*counter packets \([0-9]*\) bytes.*/\1/p' | tr '\n' ' '
}

status=0
ip netns exec "$ns" "$@" || status=$?

read -r seen dropped <<<"$(read_counters)" || true
seen=${seen:-0}; dropped=${dropped:-0}
if [[ -n "$stats" ]]; then
  printf 'udp_packets=%s\nudp_dropped=%s\n' "$seen" "$dropped" >"$stats"
fi
if [[ "$quiet" -eq 0 ]]; then
  share=$(awk -v d="$dropped" -v s="$seen" 'BEGIN { printf "%.1f", (s > 0 ? 100 * d / s : 0) }')
  echo "lossy-netns: namespace $ns: loss $loss %: dropped $dropped of $seen UDP packets ($share %)" >&2
fi
exit "$status"
