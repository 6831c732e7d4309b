#!/usr/bin/env bash
# Whole-run wall time of a lockstep (or, with REALTIME=1, real-time) `vantage run` under UDP
# packet loss. Not a test; prints a Markdown table: per loss rate, wall time min / median /
# max over R runs, the slowdown of the median against 0 % loss, whether each record is
# identical to the loss-free reference (`vantage sim`, the same node logic in one process;
# real time: whether `vantage check --realtime` accepts it), the share of the bearings the
# agents took that are in the record, and the UDP packets dropped.
#
# Usage (from anywhere; as root: every run gets a network namespace of its own, see
# deploy/lossy-netns.sh):
#   bench/loss_runs.sh [BIN_DIR] [R] [LOSS...]
#     BIN_DIR  directory holding vantage and the three processes (default: build/bin)
#     R        runs per loss rate (default 5, at most 50)
#     LOSS     loss rates in percent (default: 0 5 20 50)
#   SCENARIO=scenarios/three-robots.yaml bench/loss_runs.sh build/bin 3 0 20
#   REALTIME=1 runs `vantage run --realtime` (steps paced by the wall clock, step_duration each)
#   VANTAGE_DDS_DISCOVERY=static runs every process with static endpoint discovery
#     (docs/protocol.md, "Endpoint discovery"); unset or dynamic: Fast DDS's SEDP
#   RUN_TIMEOUT=120 (seconds a run may take before it is stopped and counted as "timeout")
#   KEEP=1 keeps the records and logs (the directory is printed).
#
# Columns: "to step 0" is the median time from the start until the world's step 0 line
# (process start and discovery); "ok" counts runs that exited 0; "identical" those whose
# record equals the reference bit for bit (timings aside: `vantage check --compare`; real
# time: "checked", those `vantage check --realtime` accepts); "fused" is the median share of
# the bearings the agents took (their "took N bearings" exit lines) that the record holds;
# "dropped" is the median share of UDP packets dropped (the nftables counters of each
# run's namespace) and the median count. Runs that fail or differ are explained under the
# table (the run log's reason: a peer lost, a startup timeout, ...).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-build/bin}"
runs="${2:-5}"
shift $(( $# >= 2 ? 2 : $# ))
losses=("$@")
[[ ${#losses[@]} -gt 0 ]] || losses=(0 5 20 50)
scenario="${SCENARIO:-scenarios/default.yaml}"
run_timeout="${RUN_TIMEOUT:-120}"
realtime="${REALTIME:-0}"
run_flags=(); mode_name="lockstep"; same_name="identical"
if [[ "$realtime" == 1 ]]; then run_flags=(--realtime); mode_name="real time"; same_name="checked"; fi
discovery="${VANTAGE_DDS_DISCOVERY:-dynamic}"
[[ "$discovery" == static || "$discovery" == dynamic ]] ||
  { echo "loss_runs.sh: VANTAGE_DDS_DISCOVERY must be static or dynamic, got '$discovery'" >&2; exit 2; }
export VANTAGE_DDS_DISCOVERY="$discovery"  # inherited by vantage run and every process it starts
harness="$root/deploy/lossy-netns.sh"
cd "$root"
unset VANTAGE_DDS_PROFILE  # the built-in localhost-only profile, as `vantage run` uses by default

die() { echo "loss_runs.sh: $*" >&2; exit 2; }
[[ -x "$bin/vantage" ]] || die "$bin/vantage not found (build first, or pass the bin dir)"
[[ "$runs" =~ ^[0-9]+$ ]] && (( runs >= 1 && runs <= 50 )) || die "R must be 1..50, got '$runs'"
for loss in "${losses[@]}"; do
  [[ "$loss" =~ ^[0-9]+$ ]] && (( loss <= 100 )) || die "a loss rate must be an integer 0..100, got '$loss'"
done
probe=0
"$harness" --quiet true || probe=$?
if [[ "$probe" -eq 77 ]]; then
  die "cannot make network namespaces here (see the SKIP line above); run as root with nftables"
fi
[[ "$probe" -eq 0 ]] || die "deploy/lossy-netns.sh does not work here (exit $probe)"

tmp="$(mktemp -d /tmp/vantage-loss-runs.XXXXXX)"
if [[ "${KEEP:-0}" == 1 ]]; then echo "keeping records and logs in $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi

"$bin/vantage" sim --scenario "$scenario" --out "$tmp/reference" --quiet >"$tmp/reference.log" 2>&1 ||
  { cat "$tmp/reference.log" >&2; die "vantage sim (the reference run) failed"; }

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
seconds() { awk -v t="$1" 'BEGIN { printf "%.2f", t }'; }

echo "vantage run --scenario $scenario ($mode_name, $discovery endpoint discovery) under random UDP loss, each run in its own network namespace"
echo "($runs runs per loss rate, $(nproc) cores, bin $bin; reference: vantage sim)"
echo
printf '| %6s | %7s | %7s | %7s | %9s | %8s | %5s | %9s | %7s | %-18s |\n' \
  "loss %" "min [s]" "median" "max" "to step 0" "slowdown" "ok" "$same_name" "fused" "dropped (median)"
printf '|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n' "-------:" "--------:" "--------:" "--------:" "----------:" \
  "---------:" "------:" "----------:" "--------:" "--------------------"
base_median=""
notes=()
for loss in "${losses[@]}"; do
  walls=(); starts=(); shares=(); counts=(); fused_shares=()
  ok=0; same=0
  for ((i = 0; i < runs; i++)); do
    out="$tmp/loss$loss-$i"
    log="$out.log"
    mkdir -p "$out"
    start=$EPOCHREALTIME
    status=0
    # Each line of the run's output is stamped with the time it arrived, so that the time
    # to the world's first step line (discovery) can be read off afterwards.
    timeout --kill-after=5 "$run_timeout" "$harness" --loss "$loss" --stats "$out.stats" --quiet -- \
      "$bin/vantage" run --scenario "$scenario" --domain 17 --out "$out" "${run_flags[@]}" 2>&1 </dev/null |
      while IFS= read -r line; do printf '%s %s\n' "$EPOCHREALTIME" "$line"; done >"$log" ||
      status=$?
    end=$EPOCHREALTIME
    walls+=("$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')")
    # "[world] step 0/80 ..." or "[world] k=  0/80 ...": the world's line of step 0.
    step0=$(awk '/\[world\] (step |k= *)0\// { print $1; exit }' "$log")
    [[ -n "$step0" ]] && starts+=("$(awk -v a="$start" -v b="$step0" 'BEGIN { print b - a }')")
    if [[ -f "$out.stats" ]]; then
      # shellcheck disable=SC1090
      source "$out.stats"
      counts+=("$udp_dropped")
      shares+=("$(awk -v d="$udp_dropped" -v s="$udp_packets" 'BEGIN { print (s > 0 ? 100 * d / s : 0) }')")
    fi
    taken=$(sed -n "s/.*robot '.*' took \([0-9]*\) bearings.*/\1/p" "$log" | awk '{ s += $1 } END { print s + 0 }')
    if [[ -f "$out/run.jsonl" && "$taken" -gt 0 ]]; then
      fused=$(grep -o '"bearing":' "$out/run.jsonl" | wc -l)
      fused_shares+=("$(awk -v f="$fused" -v t="$taken" 'BEGIN { print 100 * f / t }')")
    fi
    if [[ "$realtime" == 1 ]]; then
      against=(--realtime)
    else
      against=(--compare "$tmp/reference/run.jsonl")
    fi
    reason=""
    if [[ "$status" -eq 0 ]]; then
      ok=$((ok + 1))
      if "$bin/vantage" check --scenario "$scenario" --record "$out/run.jsonl" \
          "${against[@]}" >"$out.check" 2>&1; then
        same=$((same + 1))
      else
        reason="exit 0, record $([[ "$realtime" == 1 ]] && echo "refused by the checker" || echo differs)"
      fi
    elif [[ "$status" -eq 124 || "$status" -eq 137 ]]; then
      reason="timeout after ${run_timeout} s"
    else
      reason="exit $status"
    fi
    if [[ -n "$reason" ]]; then
      why=$(cut -d' ' -f2- "$log" | grep -Em1 "lost at step|left at step|timeout|failed|cannot|error" || true)
      notes+=("loss $loss %, run $i: $reason${why:+: $why}")
    fi
  done
  med=$(printf '%s\n' "${walls[@]}" | median)
  [[ -n "$base_median" ]] || base_median="$med"
  slowdown=$(awk -v m="$med" -v b="$base_median" 'BEGIN { printf "%.1fx", m / b }')
  if [[ ${#starts[@]} -gt 0 ]]; then start_med=$(seconds "$(printf '%s\n' "${starts[@]}" | median)"); else start_med="-"; fi
  if [[ ${#shares[@]} -gt 0 ]]; then
    dropped="$(printf '%.1f' "$(printf '%s\n' "${shares[@]}" | median)") % ($(printf '%s\n' "${counts[@]}" | median | cut -d. -f1))"
  else
    dropped="-"
  fi
  if [[ ${#fused_shares[@]} -gt 0 ]]; then
    fused_med="$(printf '%.1f' "$(printf '%s\n' "${fused_shares[@]}" | median)") %"
  else
    fused_med="-"
  fi
  printf '| %6s | %7s | %7s | %7s | %9s | %8s | %5s | %9s | %7s | %-18s |\n' "$loss" \
    "$(seconds "$(printf '%s\n' "${walls[@]}" | sort -g | head -n1)")" "$(seconds "$med")" \
    "$(seconds "$(printf '%s\n' "${walls[@]}" | sort -g | tail -n1)")" "$start_med" "$slowdown" \
    "$ok/$runs" "$same/$runs" "$fused_med" "$dropped"
done
if [[ ${#notes[@]} -gt 0 ]]; then
  echo
  echo "Runs that failed or differ:"
  printf '  %s\n' "${notes[@]}"
fi
