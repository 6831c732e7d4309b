#!/usr/bin/env bash
# Bounded memory (docs/protocol.md, "QoS"; docs/failures.md): a long `vantage run`
# whose processes' resident memory (VmRSS of /proc/<pid>/status) is sampled every 0.1 s.
# Prints a table of each process's RSS when the record reached each mark (a line count)
# and at its last sample, and the growth per step from the first mark to that last sample.
# With MAX_GROWTH_KIB (the test Run.MemoryBounded) it fails when the world, the planner or an
# agent grew by more than that many KiB from the first mark to its end, or when the run did
# not complete with a record `vantage check` accepts. bench/memory_growth.sh runs it long.
#
# Usage: memory_growth.sh BIN_DIR SCENARIO STEPS DOMAIN WORK MARKS [MAX_GROWTH_KIB [STEP_DURATION]]
#   SCENARIO is copied with `steps: STEPS`; MARKS is a comma-separated list of line counts,
#   e.g. 100,2000 (the first is the baseline of the growth). With STEP_DURATION the run is
#   --realtime with that step_duration (lockstep otherwise).
set -euo pipefail

bin="$1" scenario="$2" steps="$3" domain="$4" work="$5" marks="$6" max_growth_kib="${7:-}" step_duration="${8:-}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
source "$here/process_helpers.sh"
unset VANTAGE_DDS_PROFILE
rm -rf "$work"
mkdir -p "$work"
run_id="memory-$$-$RANDOM"
sed "s/^steps:.*/steps: $steps/" "$scenario" >"$work/scenario.yaml"
timing=() timing_name=lockstep
if [ -n "$step_duration" ]; then
  sed -i "s/^step_duration:.*/step_duration: $step_duration/" "$work/scenario.yaml"
  timing=(--realtime) timing_name="real-time (step $step_duration s)"
fi
IFS=, read -r -a mark_list <<<"$marks"
first_mark="${mark_list[0]}"

"$bin/vantage" run --scenario "$work/scenario.yaml" --out "$work/out" --domain "$domain" --run-id "$run_id" \
  "${timing[@]}" >"$work/run.log" 2>&1 &
launcher=$!
trap 'kill_run "$run_id"; kill -KILL "$launcher" 2>/dev/null || true' EXIT

# name PID: world, planner or "agent <robot>".
name_of() {
  local cmd
  cmd=$(tr '\0' ' ' <"/proc/$1/cmdline" 2>/dev/null) || return 1
  case "$cmd" in
    *vantage_world*) echo world ;;
    *vantage_planner*) echo planner ;;
    *vantage_agent*) echo "agent $(sed -E 's/.*--robot ([^ ]+).*/\1/' <<<"$cmd")" ;;
    *) return 1 ;;
  esac
}
rss_kib() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status" 2>/dev/null; }

declare -A at_mark last last_line
names=()
next=0
record="$work/out/run.jsonl"
while alive "$launcher"; do
  lines=$(wc -l 2>/dev/null <"$record" || echo 0)
  take_mark=""
  if ((next < ${#mark_list[@]})) && ((lines >= mark_list[next])); then take_mark="${mark_list[next]}"; next=$((next + 1)); fi
  for pid in $(run_pids "$run_id"); do
    n=$(name_of "$pid") || continue
    r=$(rss_kib "$pid") || continue
    [ -n "$r" ] || continue
    [[ -v last["$n"] ]] || names+=("$n")
    last["$n"]=$r
    last_line["$n"]=$lines
    [ -z "$take_mark" ] || at_mark["$n@$take_mark"]=$r
  done
  sleep 0.1
done
rc=0
wait "$launcher" || rc=$?
trap - EXIT

uptime_load=$(cut -d' ' -f1-3 /proc/loadavg)
echo "memory: $steps-step $timing_name run, load average $uptime_load (RSS in MiB; growth from line $first_mark to the last sample)"
header="| process |"
rule="|---|"
for m in "${mark_list[@]}"; do header+=" line $m |"; rule+="---|"; done
echo "$header last sample (line) | growth KiB/step |"
echo "$rule---|---|"
too_much=()
for n in "${names[@]}"; do
  row="| $n |"
  for m in "${mark_list[@]}"; do
    if [[ -v at_mark["$n@$m"] ]]; then row+=" $(awk -v k="${at_mark[$n@$m]}" 'BEGIN { printf "%.1f", k / 1024 }') |"
    else row+=" – |"; fi
  done
  growth="–"
  if [[ -v at_mark["$n@$first_mark"] ]] && ((last_line[$n] > first_mark)); then
    delta=$((last[$n] - at_mark[$n@$first_mark]))
    growth=$(awk -v d="$delta" -v s=$((last_line[$n] - first_mark)) 'BEGIN { printf "%.3f", d / s }')
    if [ -n "$max_growth_kib" ] && ((delta > max_growth_kib)); then too_much+=("$n grew by $delta KiB"); fi
  elif [ -n "$max_growth_kib" ]; then
    too_much+=("$n was not sampled at line $first_mark and later")
  fi
  echo "$row $(awk -v k="${last[$n]}" 'BEGIN { printf "%.1f", k / 1024 }') (${last_line[$n]}) | $growth |"
done

[ -n "$max_growth_kib" ] || exit "$rc"
[ "$rc" -eq 0 ] || fail "vantage run exited $rc"
[ "$(wc -l <"$record")" -eq $((steps + 1)) ] || fail "the record has $(wc -l <"$record") lines, not $((steps + 1))"
"$bin/vantage" check --scenario "$work/scenario.yaml" --record "$record" "${timing[@]}" >"$work/check.log" 2>&1 || fail "vantage check rejects the record"
((${#names[@]} >= 3)) || fail "only ${#names[@]} processes were sampled"
((${#too_much[@]} == 0)) || fail "memory grew with the mission beyond $max_growth_kib KiB: ${too_much[*]}"
echo "every process stayed within $max_growth_kib KiB of its size at line $first_mark"
