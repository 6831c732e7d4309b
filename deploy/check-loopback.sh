#!/bin/sh
# check-loopback.sh: run a command where its network traffic cannot leave the machine, or
# check that it does not.
#
#   deploy/check-loopback.sh COMMAND [ARGS...]
#       Runs COMMAND in a fresh network namespace that has only the loopback interface
#       (`unshare -n`, brought up with `ip link set lo up`). Whatever the command does, no
#       packet can reach another host. Needs root, or unprivileged user namespaces (then
#       `unshare -r -n` is used). The command's exit status is returned.
#       Example:  deploy/check-loopback.sh ctest --test-dir build -L integration
#
#   deploy/check-loopback.sh --count-offhost COMMAND [ARGS...]
#       Runs COMMAND in the normal network namespace while tcpdump counts the RTPS (DDS)
#       packets on every interface except loopback. Prints the count and fails (exit 1) if
#       it is not 0, or with the command's status if that failed. Needs root and tcpdump.
#       RTPS of other programs on this machine is counted too (the capture cannot tell
#       processes apart): run it on a quiet machine.
#       Example:  deploy/check-loopback.sh --count-offhost build/tests/integration/test_dds_bus
set -eu

usage() {
  sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

[ $# -ge 1 ] || usage

if [ "$1" = "--count-offhost" ]; then
  shift
  [ $# -ge 1 ] || usage
  command -v tcpdump >/dev/null 2>&1 || { echo "check-loopback.sh: tcpdump not found" >&2; exit 2; }
  capture=$(mktemp)
  trap 'rm -f "$capture"' EXIT
  # RTPS packets start with the magic "RTPS" (0x52545053) right after the UDP header.
  # `-i any` sees every interface; loopback traffic (127.0.0.0/8) is excluded by the filter.
  tcpdump -i any -n -l -q 'udp and not net 127.0.0.0/8 and udp[8:4] = 0x52545053' \
    >"$capture" 2>/dev/null &
  tcpdump_pid=$!
  sleep 1  # let tcpdump open the capture
  status=0
  "$@" || status=$?
  sleep 2  # late announcements
  kill "$tcpdump_pid" 2>/dev/null || true
  wait "$tcpdump_pid" 2>/dev/null || true
  count=$(grep -c . "$capture" || true)
  echo "check-loopback.sh: $count RTPS packet(s) off loopback while running: $*"
  if [ "$count" -ne 0 ]; then
    head -20 "$capture" >&2
    exit 1
  fi
  exit "$status"
fi

if [ "$(id -u)" -eq 0 ]; then
  exec unshare -n -- sh -c 'ip link set lo up && exec "$@"' check-loopback "$@"
else
  exec unshare -r -n -- sh -c 'ip link set lo up && exec "$@"' check-loopback "$@"
fi
