#!/usr/bin/env bash
# Whole-run wall time of `vantage run` (every process started, discovery, the mission over
# DDS, shutdown, record and plot written), for centralised EETS, decentralised EETS and
# centralised EETS+SQP; then centralised and decentralised EETS with DDS Security (`vantage
# run --secure`, certificates made beforehand, so the runs time make-certs.sh's check that
# they are up to date, not their making), and centralised EETS with the per-robot topics of
# the secured runs but no security (VANTAGE_TOPIC_LAYOUT=per-robot: what those topics cost
# on their own). Not a test; prints a Markdown table (min / median / max seconds).
#
# Usage (from anywhere):
#   bench/dds_run_times.sh [--json FILE] [BIN_DIR] [N]
#   bench/dds_run_times.sh --list-rows   # the configuration names, one a line; runs nothing
#                                        # (bench/make_tables.py --check-rows)
#     --json FILE  also write the results to FILE as one JSON object (bench/make_tables.py
#                  reads it): {"scenario": S, "runs": N, "cores": C, "configurations":
#                  [{"name": "centralised", "environment": "", "flags": "", "seconds":
#                  [...], "min": .., "median": .., "max": ..}, ...]}
#     BIN_DIR  directory holding vantage and the three processes (default: build/bin)
#     N        runs per configuration (default 5, at most 16); run i uses DDS domain 200+i
#   SCENARIO=scenarios/three-robots.yaml bench/dds_run_times.sh build/bin 3
# Every run uses the built-in localhost-only DDS profile (no --dds-profile; VANTAGE_DDS_PROFILE
# is unset here), so nothing leaves the machine. Records go to a temporary directory, removed
# at the end (KEEP=1 keeps it).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# name|environment|flags (TMP: the temporary directory of the run)
configs=("centralised||" "decentralised||--mode decentralised" "eets+sqp||--method eets+sqp"
         "centralised-secure||--secure TMP/security-centralised"
         "decentralised-secure||--mode decentralised --secure TMP/security-decentralised"
         "centralised-per-robot|VANTAGE_TOPIC_LAYOUT=per-robot|")
if [[ "${1:-}" == --list-rows ]]; then
  for cfg in "${configs[@]}"; do echo "${cfg%%|*}"; done
  exit 0
fi
json=""
if [[ "${1:-}" == --json ]]; then
  [[ -n "${2:-}" ]] || { echo "dds_run_times.sh: --json needs a file" >&2; exit 2; }
  json="$(realpath -m -- "$2")"
  shift 2
fi
bin="${1:-build/bin}"
n="${2:-5}"
scenario="${SCENARIO:-scenarios/default.yaml}"
cd "$root"
unset VANTAGE_DDS_PROFILE
if [[ ! -x "$bin/vantage" ]]; then
  echo "dds_run_times.sh: $bin/vantage not found (build first, or pass the bin dir)" >&2
  exit 2
fi
if ! [[ "$n" =~ ^[0-9]+$ ]] || (( n < 1 || n > 16 )); then
  echo "dds_run_times.sh: N must be 1..16 (domains 200..215), got '$n'" >&2
  exit 2
fi

tmp="$(mktemp -d /tmp/vantage-run-times.XXXXXX)"
if [[ "${KEEP:-0}" != 1 ]]; then trap 'rm -rf "$tmp"' EXIT; fi

for mode in centralised decentralised; do
  "$bin/vantage" certs --scenario "$scenario" --mode "$mode" --dir "$tmp/security-$mode" >"$tmp/certs-$mode.log" 2>&1 || {
    echo "dds_run_times.sh: vantage certs failed:" >&2; cat "$tmp/certs-$mode.log" >&2; exit 1; }
done
entries=()

echo "vantage run --scenario $scenario --quiet: whole-run wall time including process start"
echo "($n runs each, DDS domains 200..$((200 + n - 1)), localhost-only, $(nproc) cores, bin $bin)"
echo
printf '| %-21s | %3s | %8s | %8s | %8s | %s |\n' "configuration" "n" "min [s]" "median" "max" "all runs [s]"
printf '|%s|%s|%s|%s|%s|%s|\n' "-----------------------" "----:" "---------:" "---------:" "---------:" "---"
for cfg in "${configs[@]}"; do
  IFS='|' read -r name environment flags <<<"$cfg"
  read -r -a extra <<<"${flags//TMP/$tmp}"
  read -r -a env_vars <<<"$environment"
  times=()
  for ((i = 0; i < n; i++)); do
    out="$tmp/$name-$i"
    start=$(date +%s.%N)
    if ! env "${env_vars[@]}" "$bin/vantage" run --scenario "$scenario" --quiet --domain $((200 + i)) --out "$out" \
        "${extra[@]}" >"$tmp/$name-$i.log" 2>&1; then
      echo "dds_run_times.sh: run $i of $name failed:" >&2
      cat "$tmp/$name-$i.log" >&2
      exit 1
    fi
    end=$(date +%s.%N)
    times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')")
  done
  sorted=$(printf '%s\n' "${times[@]}" | sort -g)
  min=$(head -n1 <<<"$sorted")
  max=$(tail -n1 <<<"$sorted")
  median=$(awk '{ v[NR] = $1 } END { if (NR % 2) printf "%.3f", v[(NR + 1) / 2]; else printf "%.3f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }' <<<"$sorted")
  printf '| %-21s | %3d | %8s | %8s | %8s | %s |\n' "$name" "$n" "$min" "$median" "$max" "${times[*]}"
  # Names, flags and numbers only (no quotes or backslashes), so printf writes valid JSON.
  entries+=("$(printf '{"name": "%s", "environment": "%s", "flags": "%s", "seconds": [%s], "min": %s, "median": %s, "max": %s}' \
    "$name" "$environment" "${extra[*]/#$tmp/TMP}" "$(IFS=,; echo "${times[*]}")" "$min" "$median" "$max")")
done
if [[ -n "$json" ]]; then
  printf '{"scenario": "%s", "runs": %d, "cores": %d, "configurations": [%s]}\n' "$scenario" "$n" "$(nproc)" \
    "$(IFS=,; echo "${entries[*]}")" >"$json"
  echo
  echo "wrote $json"
fi
