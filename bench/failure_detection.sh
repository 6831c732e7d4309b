#!/usr/bin/env bash
# Detection times of the faults of docs/failures.md: how long after a fault Vantage notices
# it and acts. Not a test (the fault tests, tests/integration/faults.cmake, assert what
# happens, never how fast); prints a Markdown table (min / median / max milliseconds).
#
# Usage (from anywhere):
#   bench/failure_detection.sh [--json FILE] [BIN_DIR] [N]
#     --json FILE  also write the results as one JSON object: {"runs": N, "cores": C,
#                  "faults": [{"name": .., "fault": .., "until": .., "ms": [...], "min": ..,
#                  "median": .., "max": ..}, ...]}
#     BIN_DIR  directory holding vantage and the three processes (default: build/bin)
#     N        repetitions per fault (default 5); repetition i uses DDS domain 216 + i mod 8
#
# Each repetition starts the processes of a long mission (tests/integration/scenarios/
# default-long.yaml) with a run id of its own, waits for a few record lines, causes the
# fault and polls (every 5 ms) for the reaction:
#   agent killed       SIGKILL to agent r2           -> the world logs "robot 'r2' lost"
#   agent stalled      SIGSTOP to agent r2           -> the same
#   planner killed     SIGKILL to the planner        -> the world logs "planner lost" (failover)
#   world killed       SIGKILL to the world          -> the planner and both agents have exited (4)
#   world stalled      SIGSTOP to the world          -> the planner and both agents have exited (4)
#   world killed (run) SIGKILL to the world of a `vantage run` -> vantage run has exited (1)
#   second world       a world of the same run id started while one runs -> it has exited (6),
#                      from its start (process start, discovery, the check)
# REALTIME=1: every process with --realtime and the mission's step 0.1 s (real time is the
# field: detection must not depend on the timing mode).
# SECURE=1: every process with --secure (DDS Security, certificates made by `vantage certs`
# for the mission in the work directory). FAULTS="agent-killed planner-killed ...": only those.
# DOMAIN_BASE=B DOMAINS=D: repetition i uses DDS domain B + i mod D instead (216, 8).
# Every process uses the built-in localhost-only profile: nothing leaves the machine.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=../tests/integration/process_helpers.sh
. "$root/tests/integration/process_helpers.sh"
json=""
if [[ "${1:-}" == --json ]]; then
  [[ -n "${2:-}" ]] || { echo "failure_detection.sh: --json needs a file" >&2; exit 2; }
  json="$(realpath -m -- "$2")"
  shift 2
fi
bin="$(realpath -m -- "${1:-$root/build/bin}")"
n="${2:-5}"
scenario="$root/tests/integration/scenarios/default-long.yaml"
domain_base="${DOMAIN_BASE:-216}"
domains="${DOMAINS:-8}"
unset VANTAGE_DDS_PROFILE
[[ -x "$bin/vantage" ]] || { echo "failure_detection.sh: $bin/vantage not found (build first)" >&2; exit 2; }
[[ "$n" =~ ^[0-9]+$ ]] && ((n >= 1)) || { echo "failure_detection.sh: N must be >= 1, got '$n'" >&2; exit 2; }

work="$(mktemp -d /tmp/vantage-failure-detection.XXXXXX)"
timing=(); mode_name=lockstep
if [[ "${REALTIME:-0}" == 1 ]]; then
  sed 's/^step_duration:.*/step_duration: 0.1/' "$scenario" >"$work/scenario.yaml"
  scenario="$work/scenario.yaml"; timing=(--realtime); mode_name="real time, step 0.1 s"
fi
if [[ "${SECURE:-0}" == 1 ]]; then
  "$bin/vantage" certs --scenario "$scenario" --dir "$work/security" >"$work/certs.log" 2>&1 ||
    { cat "$work/certs.log" >&2; echo "failure_detection.sh: vantage certs failed" >&2; exit 1; }
  timing+=(--secure "$work/security"); mode_name="$mode_name, --secure"
fi
current_run=""
cleanup() {
  local p
  for p in "${pid_of[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
  [ -z "$current_run" ] || kill_run "$current_run"
  [[ "${KEEP:-0}" == 1 ]] || rm -rf "$work"
}
trap cleanup EXIT

declare -A pid_of=()
# start_run ID DOMAIN: world, planner, agents r1 r2 of run ID, by hand; waits for 5 lines.
start_run() {
  local id="$1" domain="$2" dir="$work/$1"
  mkdir -p "$dir"
  current_run="$id"
  local common=(--scenario "$scenario" --domain "$domain" --run-id "$id" "${timing[@]}")
  "$bin/vantage_world" "${common[@]}" --out "$dir" >"$dir/world.out" 2>"$dir/world.log" &
  pid_of[world]=$!
  "$bin/vantage_planner" "${common[@]}" >"$dir/planner.out" 2>"$dir/planner.log" &
  pid_of[planner]=$!
  for r in r1 r2; do
    "$bin/vantage_agent" "${common[@]}" --robot "$r" >"$dir/agent-$r.out" 2>"$dir/agent-$r.log" &
    pid_of[agent-$r]=$!
  done
  wait_lines "$dir/run.jsonl" 5 60 || { echo "failure_detection.sh: run $id did not start" >&2; exit 1; }
}
# end_run: whatever is left of the current run, SIGKILLed and reaped.
end_run() {
  local p
  for p in "${pid_of[@]}"; do kill -CONT "$p" 2>/dev/null || true; kill -KILL "$p" 2>/dev/null || true; done
  for p in "${pid_of[@]}"; do wait "$p" 2>/dev/null || true; done
  pid_of=()
  current_run=""
}
# until_exited PIDS...: polls until every one has ended.
until_exited() {
  local p left=1
  while [ "$left" -eq 1 ]; do
    left=0
    for p in "$@"; do alive "$p" && left=1; done
    [ "$left" -eq 0 ] || sleep 0.005
  done
}
until_logged() {  # until_logged FILE TEXT
  until grep -Fq -- "$2" "$1" 2>/dev/null; do sleep 0.005; done
}

# One measurement: sets $ms.
measure() {
  local fault="$1" i="$2" domain=$((domain_base + $2 % domains)) id="detect-$1-$2-$$" t0
  case "$fault" in
    agent-killed)
      start_run "$id" "$domain"; t0=$(now_ms)
      kill -KILL "${pid_of[agent-r2]}"
      until_logged "$work/$id/world.log" "robot 'r2' lost" ;;
    agent-stalled)
      start_run "$id" "$domain"; t0=$(now_ms)
      kill -STOP "${pid_of[agent-r2]}"
      until_logged "$work/$id/world.log" "robot 'r2' lost" ;;
    planner-killed)
      start_run "$id" "$domain"; t0=$(now_ms)
      kill -KILL "${pid_of[planner]}"
      until_logged "$work/$id/world.log" "planner lost at step" ;;
    world-killed)
      start_run "$id" "$domain"; t0=$(now_ms)
      kill -KILL "${pid_of[world]}"
      until_exited "${pid_of[planner]}" "${pid_of[agent-r1]}" "${pid_of[agent-r2]}" ;;
    world-stalled)
      start_run "$id" "$domain"; t0=$(now_ms)
      kill -STOP "${pid_of[world]}"
      until_exited "${pid_of[planner]}" "${pid_of[agent-r1]}" "${pid_of[agent-r2]}" ;;
    world-killed-run)
      mkdir -p "$work/$id"; current_run="$id"
      "$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$id" --out "$work/$id" --quiet "${timing[@]}" \
        >"$work/$id/run.log" 2>&1 &
      pid_of[launcher]=$!
      wait_lines "$work/$id/run.jsonl" 5 60 || { echo "failure_detection.sh: run $id did not start" >&2; exit 1; }
      t0=$(now_ms)
      kill -KILL "$(run_pids "$id" vantage_world)"
      until_exited "${pid_of[launcher]}" ;;
    second-world)
      start_run "$id" "$domain"; t0=$(now_ms)
      "$bin/vantage_world" --scenario "$scenario" --domain "$domain" --run-id "$id" --out "$work/$id/2" "${timing[@]}" \
        >/dev/null 2>"$work/$id/world2.log" &
      pid_of[world2]=$!
      until_exited "${pid_of[world2]}"
      grep -q "refusing to start" "$work/$id/world2.log" || { echo "failure_detection.sh: world 2 was not refused" >&2; exit 1; } ;;
  esac
  ms=$(($(now_ms) - t0))
  end_run
}

faults=("agent-killed|agent SIGKILL|the world drops the robot"
        "agent-stalled|agent SIGSTOP (hung, cut off)|the world drops the robot"
        "planner-killed|planner SIGKILL|the world logs the planner lost"
        "world-killed|world SIGKILL|planner and agents have exited (4)"
        "world-stalled|world SIGSTOP (hung, cut off)|planner and agents have exited (4)"
        "world-killed-run|world SIGKILL under vantage run|vantage run has exited (1)"
        "second-world|second world of a run id started|it has exited (6), from its start")
echo "Fault detection times, $mode_name ($n repetitions each, DDS domains $domain_base..$((domain_base + domains - 1)), localhost-only, $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg) at the start, bin $bin)"
echo
printf '| %-34s | %-40s | %3s | %8s | %8s | %8s |\n' "fault" "until" "n" "min [ms]" "median" "max"
printf '|%s|%s|%s|%s|%s|%s|\n' "------------------------------------" "------------------------------------------" "----:" "---------:" "---------:" "---------:"
entries=()
for f in "${faults[@]}"; do
  IFS='|' read -r name fault until <<<"$f"
  [[ -z "${FAULTS:-}" || " $FAULTS " == *" $name "* ]] || continue
  times=()
  for ((i = 0; i < n; i++)); do
    # The shell's notices of the processes it killed ("Killed ...") go to a log, not here.
    measure "$name" "$i" 2>>"$work/shell.log" || { cat "$work/shell.log" >&2; exit 1; }
    times+=("$ms")
  done
  read -r min median max < <(printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {print a[1], a[int((NR+1)/2)], a[NR]}')
  printf '| %-34s | %-40s | %3d | %8d | %8d | %8d |\n' "$fault" "$until" "$n" "$min" "$median" "$max"
  entries+=("{\"name\": \"$name\", \"fault\": \"$fault\", \"until\": \"$until\", \"ms\": [$(IFS=,; echo "${times[*]}")], \"min\": $min, \"median\": $median, \"max\": $max}")
done
echo
echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ -n "$json" ]; then
  mkdir -p "$(dirname "$json")"
  { echo "{\"runs\": $n, \"cores\": $(nproc), \"faults\": ["; (IFS=,; echo "${entries[*]}"); echo "]}"; } >"$json"
  echo "wrote $json"
fi
