#!/usr/bin/env bash
# MultiHost.*: the processes of a run on separate "hosts": each in a network namespace of
# its own with a private /dev/shm (so no shared memory between them), joined by veth pairs
# to a bridge in one more namespace: a real IPv4 network (10.77.0.0/24) on this machine,
# with the shipped multi-host profile (deploy/profiles/udp-multihost.xml: UDPv4 and
# multicast discovery). Nothing can leave the machine: the namespaces have no route out and
# the bridge has no uplink (the script checks both). Secured, every host holds only the
# files of its own identity (what deploy/README.md says to copy to each machine).
#
#   multihost_netns.sh <bin dir> <scenario> <domain> <work dir> centralised|decentralised plain|secure
#
# Asserts: every process exits 0; data crossed the bridge from every host; with tcpdump
# installed, the topic names are seen on the wire unsecured and never secured (encrypted
# discovery); the record passes `vantage check` and equals the in-process run (lockstep is
# reproducible across hosts too).
# Needs root and network namespaces: exits 77 (CTest SKIP_RETURN_CODE) with a message when
# the machine does not allow them.
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; mode="$5"; kind="$6"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
profile="$root/deploy/profiles/udp-multihost.xml"
rm -rf "$work"; mkdir -p "$work"
bin="$(cd "$bin" && pwd)"; scenario="$(realpath "$scenario")"; work="$(realpath "$work")"

skip() { echo "SKIP: $*"; exit 77; }
fail() {
  for f in "$work"/*.log; do echo "---- $f (last 30 lines)"; tail -n 30 "$f"; done
  echo "FAIL: $*"; exit 1
}
[ "$(id -u)" -eq 0 ] || skip "network namespaces need root"
command -v ip >/dev/null || skip "no ip command (iproute2)"
command -v unshare >/dev/null || skip "no unshare (util-linux)"

tag="vt$$"  # unique per test process: namespaces and interface names
switch="$tag-sw"
namespaces=()
cleanup() {
  for ns in "${namespaces[@]}"; do
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null || true
  done
}
trap cleanup EXIT

ip netns add "$switch" 2>/dev/null || skip "this machine forbids network namespaces (ip netns add failed)"
# `ip netns exec` remounts / (make-rslave): it fails where / is no mount point (a chroot).
ip netns exec "$switch" true 2>/dev/null ||
  { ip netns del "$switch"; skip "ip netns exec does not work here (a chroot whose / is not a mount point?)"; }
namespaces+=("$switch")
ip -n "$switch" link set lo up
ip -n "$switch" link add br0 type bridge mcast_snooping 0 || skip "no bridge support in this kernel"
ip -n "$switch" link set br0 up

# The in-process reference run (also where the robot ids come from).
"$bin/vantage" sim --scenario "$scenario" --mode "$mode" --out "$work/sim" --quiet >"$work/sim.log" 2>&1 ||
  fail "vantage sim failed"
mapfile -t robots < <(head -n 1 "$work/sim/run.jsonl" | jq -r '.robots[].id')
[ "${#robots[@]}" -ge 1 ] || fail "could not read the robot ids of $scenario"
hosts=(world)
[ "$mode" = centralised ] && hosts+=(planner)
for r in "${robots[@]}"; do hosts+=("$r"); done

i=0
for h in "${hosts[@]}"; do
  i=$((i + 1))
  ns="$tag-$h"
  ip netns add "$ns"
  namespaces+=("$ns")
  ip link add "$tag-a$i" type veth peer name "$tag-b$i"
  ip link set "$tag-a$i" netns "$ns"
  ip link set "$tag-b$i" netns "$switch"
  ip -n "$switch" link set "$tag-b$i" master br0 up
  ip -n "$ns" link set "$tag-a$i" name eth0
  ip -n "$ns" addr add "10.77.0.$i/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set lo up
  # Multicast discovery goes to the bridge; there is no other route (no default route).
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
  if ip -n "$ns" route show default | grep -q .; then fail "host $h has a default route"; fi
done
if ip -n "$switch" -o link show | grep -Ev ": (lo|br0|$tag-b[0-9]+)@?" | grep -q .; then
  fail "the bridge namespace has an interface other than the hosts' ports"
fi

# Secured: each host gets only its own identity's files (and the CA certificate and governance).
if [ "$kind" = secure ]; then
  "$bin/vantage" certs --scenario "$scenario" --mode "$mode" --dir "$work/ca" >"$work/certs.log" 2>&1 ||
    fail "vantage certs failed"
  for h in "${hosts[@]}"; do
    case "$h" in world|planner) id="$h" ;; *) id="agent.$h" ;; esac
    mkdir -p "$work/hosts/$h/security"
    cp "$work/ca/ca.pem" "$work/ca/governance.p7s" "$work/ca/$id.pem" "$work/ca/$id.key" \
      "$work/ca/$id.permissions.p7s" "$work/hosts/$h/security/"
  done
fi

# What crosses the bridge, to look at afterwards (tcpdump, where installed).
capture=""
if command -v tcpdump >/dev/null; then
  ip netns exec "$switch" tcpdump -i br0 -U -w "$work/bridge.pcap" udp >"$work/tcpdump.log" 2>&1 &
  capture=$!
  for _ in $(seq 50); do grep -q "listening on" "$work/tcpdump.log" 2>/dev/null && break; sleep 0.1; done
fi

# Runs a process on host $1: its own network namespace and a private /dev/shm.
on_host() {
  local h=$1; shift
  ip netns exec "$tag-$h" unshare --mount --propagation private \
    sh -c 'mount -t tmpfs vantage-shm /dev/shm && exec "$@"' host-"$h" "$@"
}
common=(--scenario "$scenario" --domain "$domain" --mode "$mode" --dds-profile "$profile")
pids=()
for h in "${hosts[@]}"; do
  flags=("${common[@]}")
  [ "$kind" = secure ] && flags+=(--secure "$work/hosts/$h/security")
  case "$h" in
    world) on_host world "$bin/vantage_world" "${flags[@]}" --out "$work/record" >"$work/world.log" 2>&1 & ;;
    planner) on_host planner "$bin/vantage_planner" "${flags[@]}" >"$work/planner.log" 2>&1 & ;;
    *) on_host "$h" "$bin/vantage_agent" "${flags[@]}" --robot "$h" >"$work/agent-$h.log" 2>&1 & ;;
  esac
  pids+=($!)
done
rc=0
for idx in "${!pids[@]}"; do
  wait "${pids[$idx]}" || { echo "process on host ${hosts[$idx]} exited with $?"; rc=1; }
done
[ "$rc" -eq 0 ] || fail "a process failed"
if [ -n "$capture" ]; then kill -INT "$capture"; wait "$capture" || true; fi

# The data went over the network: every host sent packets into the bridge.
i=0
for h in "${hosts[@]}"; do
  i=$((i + 1))
  sent=$(ip -n "$switch" -s -j link show "$tag-b$i" | jq '.[0].stats64.rx.packets')
  echo "host $h (10.77.0.$i) sent $sent packets over the bridge"
  [ "$sent" -gt 100 ] || fail "host $h sent only $sent packets: did the run go over the network?"
done

# Topic names travel in the endpoint discovery as CDR strings ("vantage/plan\0"): in the
# clear unsecured, encrypted secured (governance: discovery protection ENCRYPT). (The
# signed permissions documents, which name topics too, are public and cross in the clear
# during authentication; they are XML, not CDR strings.)
if [ -n "$capture" ]; then
  names=$({ grep -aoP 'vantage/[a-z_]+(/[A-Za-z0-9._-]+)?\x00' "$work/bridge.pcap" || true; } | wc -l)
  echo "topic names seen in the clear on the bridge: $names"
  if [ "$kind" = secure ]; then
    [ "$names" -eq 0 ] || fail "topic names crossed the network in the clear on a secured run"
  else
    [ "$names" -gt 0 ] || fail "the capture does not show the unsecured run's discovery"
  fi
fi

"$bin/vantage" check --scenario "$scenario" --mode "$mode" --record "$work/record/run.jsonl" >"$work/check.log" 2>&1 ||
  { cat "$work/check.log"; fail "vantage check refused the record"; }
tail -n 1 "$work/check.log"
"$bin/vantage" check --scenario "$scenario" --mode "$mode" --record "$work/record/run.jsonl" \
  --compare "$work/sim/run.jsonl" >"$work/compare.log" 2>&1 || { cat "$work/compare.log"; fail "the record differs from the in-process run"; }
tail -n 1 "$work/compare.log"
echo "PASS"
