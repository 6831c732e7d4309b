#!/usr/bin/env bash
# Run.WorldKilled / Run.WorldStalled / Run.NoWorld: the planner and the agents never wait
# forever for a world (docs/failures.md). The processes are started by hand, as on real
# robots, with a run id of the test's own.
#
#   world_lost.sh <bin dir> <scenario> <domain> <work dir> <killed|stalled|absent> <robot ids...>
#
#   killed   world, planner and agents run a long mission; the world gets SIGKILL mid-run:
#            the planner and every agent exit 4 with "the world was lost";
#   stalled  the same with SIGSTOP (the world's process hangs, its lease runs out): the
#            same exit 4 and message;
#   absent   a planner and an agent are started with no world: each exits 7 after its
#            --startup-timeout (1 s here) with "no world of run '<id>' on DDS domain <d>".
# The bounds below (20 s) only keep a hang from blocking the suite; the detection times
# are measured by bench/failure_detection.sh.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; mode="$5"; shift 5
robots=("$@")
case "$mode" in killed|stalled|absent) ;; *) echo "world_lost.sh: bad mode '$mode'"; exit 2 ;; esac
rm -rf "$work"; mkdir -p "$work"
run_id="world-lost-$domain-$$"
common=(--scenario "$scenario" --domain "$domain" --run-id "$run_id")
declare -A pid_of=()
cleanup() {
  for p in "${pid_of[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
  kill_run "$run_id"
}
trap cleanup EXIT
[ "${#robots[@]}" -gt 0 ] || fail "no robot ids given"

if [ "$mode" != absent ]; then
  "$bin/vantage_world" "${common[@]}" --out "$work/dds" >"$work/world.out" 2>"$work/world.log" &
  pid_of[world]=$!
fi
others=()
"$bin/vantage_planner" "${common[@]}" --startup-timeout 1 >"$work/planner.out" 2>"$work/planner.log" &
pid_of[planner]=$!; others+=(planner)
for r in "${robots[@]}"; do
  "$bin/vantage_agent" "${common[@]}" --startup-timeout 1 --robot "$r" >"$work/agent-$r.out" 2>"$work/agent-$r.log" &
  pid_of["agent-$r"]=$!; others+=("agent-$r")
  [ "$mode" = absent ] && break  # one agent is enough to show it
done

expected=4
message="the world was lost"
if [ "$mode" = absent ]; then
  expected=7
  message="no world of run '$run_id' on DDS domain $domain within the startup timeout of 1 s"
else
  wait_lines "$work/dds/run.jsonl" 5 60 || fail "the world wrote fewer than 5 record lines in 60 s"
  if [ "$mode" = killed ]; then kill -KILL "${pid_of[world]}"; else kill -STOP "${pid_of[world]}"; fi
  echo "world $mode (pid ${pid_of[world]}) after $(wc -l <"$work/dds/run.jsonl") record lines"
fi

for name in "${others[@]}"; do
  wait_pid "${pid_of[$name]}" 20
  [ "$rc" -ne 124 ] || fail "$name still running 20 s after the world was $mode"
  [ "$rc" -eq "$expected" ] || fail "$name exited with $rc, expected $expected"
  grep -Fq "$message" "$work/$name.log" || fail "$name did not say: $message"
  echo "$name exited with $rc: $(grep -F "$message" "$work/$name.log" | head -n 1)"
done
echo "PASS"
