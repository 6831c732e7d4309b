#!/usr/bin/env bash
# Planner failover timings (docs/protocol.md, "Planner failover"). Not a test: prints a
# Markdown table (min / median / max), per run:
#   detection  SIGKILL of the planner -> the world logs "planner lost at step k" (the
#              participant lease, 1 s, plus the world's reaction);
#   held line  SIGKILL -> record line k written (the step the robots held);
#   takeover   start of a new vantage_planner -> the world hands the planning back to it
#              (process start, discovery, the observation history, the catch-up).
# Times are taken by polling the log and the record every 5 ms, so they are ~5 ms coarse.
#
# Usage (from anywhere):
#   bench/failover_times.sh [BIN_DIR] [N]
#     BIN_DIR  directory holding the three processes (default: build/bin)
#     N        runs (default 5, at most 16); run i uses DDS domain 216+i (DOMAIN_BASE+i)
# The processes are started by hand (as tests/integration/planner_failover.sh does) on the
# lockstep scenario tests/integration/scenarios/default-failover.yaml, with the built-in
# localhost-only DDS profile. Work files go to a temporary directory (KEEP=1 keeps it).
# Real time: REALTIME=1 [STEP=0.1] [STEPS=300] [RESTART_AFTER=S] runs the processes with
# --realtime on that scenario with step_duration STEP and STEPS steps; the planner is killed at
# line 20 and, with RESTART_AFTER, started again S seconds after the kill (0: at once, before
# the world noticed; else no sooner than the held line) instead of once the held line is written.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-build/bin}"
n="${2:-5}"
scenario="$root/tests/integration/scenarios/default-failover.yaml"
realtime="${REALTIME:-0}"
base="${DOMAIN_BASE:-216}"
restart_after="${RESTART_AFTER:-}"
cd "$root"
unset VANTAGE_DDS_PROFILE
[[ -x "$bin/vantage_planner" ]] || { echo "failover_times.sh: $bin/vantage_planner not found" >&2; exit 2; }
if ! [[ "$n" =~ ^[0-9]+$ ]] || (( n < 1 || n > 16 )); then
  echo "failover_times.sh: N must be 1..16 (domains 216..231), got '$n'" >&2
  exit 2
fi
tmp="$(mktemp -d /tmp/vantage-failover-times.XXXXXX)"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
  [[ "${KEEP:-0}" == 1 ]] || rm -rf "$tmp"
}
trap cleanup EXIT
timing="lockstep"
flags=()
if [[ "$realtime" == 1 ]]; then
  step="${STEP:-0.1}"
  sed -e "s/^steps: *[0-9]*/steps: ${STEPS:-300}/" -e "s/^step_duration: *[0-9.]*/step_duration: $step/" \
    "$scenario" >"$tmp/scenario.yaml"
  scenario="$tmp/scenario.yaml"
  timing="real time, step $step s, ${STEPS:-300} steps"
  flags=(--realtime)
fi
[[ -n "$restart_after" ]] && timing="$timing, restarted $restart_after s after the kill"

now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }'; }
# until_found FILE REGEX: polls every 5 ms, 60 s at most.
until_found() {
  local deadline=$((SECONDS + 60))
  until grep -Eq "$2" "$1" 2>/dev/null; do
    [ "$SECONDS" -lt "$deadline" ] || { echo "failover_times.sh: no '$2' in $1" >&2; exit 1; }
    sleep 0.005
  done
}

detections=(); helds=(); takeovers=()
for ((i = 0; i < n; i++)); do
  w="$tmp/run-$i"; mkdir -p "$w"
  common=(--scenario "$scenario" --domain $((base + i)) "${flags[@]}")
  "$bin/vantage_world" "${common[@]}" --out "$w" >"$w/world.out" 2>"$w/world.log" & pids+=($!)
  "$bin/vantage_planner" "${common[@]}" >/dev/null 2>"$w/planner.log" & planner=$!
  for r in r1 r2; do "$bin/vantage_agent" "${common[@]}" --robot "$r" >/dev/null 2>"$w/agent-$r.log" & pids+=($!); done
  until [ "$( { wc -l <"$w/run.jsonl"; } 2>/dev/null || echo 0)" -ge 20 ]; do sleep 0.005; done
  kill -KILL "$planner"; wait "$planner" 2>/dev/null || true
  killed=$(now)
  restart() {
    started=$(now)
    "$bin/vantage_planner" "${common[@]}" >/dev/null 2>"$w/planner2.log" & pids+=($!)
  }
  # At once: before the world noticed. Later: S s after the kill, or once the held line is
  # written if that is later (the times before are polled meanwhile).
  at_once=$(awk -v s="${restart_after:-x}" 'BEGIN { print (s == "0" || s == "0.0") ? 1 : 0 }')
  [[ "$at_once" == 1 ]] && restart
  until_found "$w/world.log" "planner lost at step [0-9]+"
  detections+=("$(since "$killed")")
  lost_at=$(sed -n 's/.*planner lost at step \([0-9][0-9]*\).*/\1/p' "$w/world.log")
  until [ "$(wc -l <"$w/run.jsonl")" -gt "$lost_at" ]; do sleep 0.005; done
  helds+=("$(since "$killed")")
  if [[ "$at_once" != 1 ]]; then
    [[ -n "$restart_after" ]] &&
      sleep "$(awk -v s="$restart_after" -v e="$(since "$killed")" 'BEGIN { d = s - e; print (d > 0 ? d : 0) }')"
    restart
  fi
  until_found "$w/world.log" "it plans again from step"
  takeovers+=("$(since "$started")")
  for pid in "${pids[@]}"; do wait "$pid" || { echo "failover_times.sh: run $i: a process failed ($w)" >&2; exit 1; }; done
  pids=()
done

stats() {  # min median max of the arguments
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END {
    m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.3f | %.3f | %.3f", v[1], m, v[NR] }'
}
echo "Planner failover, $timing, default-failover.yaml: $n runs, DDS domains $base..$((base + n - 1)), localhost-only,"
echo "$(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg) at the end, bin $bin"
echo
echo "| from → to [s] | min | median | max | all runs |"
echo "|---|---:|---:|---:|---|"
echo "| planner SIGKILL → world logs the loss | $(stats "${detections[@]}") | ${detections[*]} |"
echo "| planner SIGKILL → held line written | $(stats "${helds[@]}") | ${helds[*]} |"
echo "| new planner started → it plans again | $(stats "${takeovers[@]}") | ${takeovers[*]} |"
