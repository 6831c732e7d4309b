#!/usr/bin/env bash
# Run.LauncherKilled[RealTime]: `vantage run` itself gets SIGKILL mid-run. It cannot stop its
# processes then, so each one notices that its launcher died and stops on its own, as on
# SIGTERM (docs/failures.md): a few seconds after the kill no process of the run is left.
#
#   launcher_killed.sh <bin dir> <scenario> <domain> <work dir> [extra vantage run flags...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
bin="$1"; scenario="$2"; domain="$3"; work="$4"; shift 4
rm -rf "$work"; mkdir -p "$work"
run_id="launcher-killed-$domain-$$"
launcher=""
trap cleanup_launcher EXIT
record="$work/dds/run.jsonl"
steps=$(sed -n 's/^steps:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")
robots=$(grep -cE '^[[:space:]]+- id: r[0-9]+' "$scenario")

"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/dds" --quiet "$@" \
  >"$work/run.log" 2>&1 &
launcher=$!
wait_lines "$record" 5 60 || fail "the run wrote fewer than 5 record lines in 60 s"
pids=$(run_pids "$run_id")
[ "$(wc -w <<<"$pids")" -eq $((robots + 2)) ] ||
  fail "expected the world, the planner and $robots agents of run $run_id, found pids: $(tr '\n' ' ' <<<"$pids")"
kill -KILL "$launcher"
wait "$launcher" 2>/dev/null || true
launcher=""
echo "killed vantage run (SIGKILL) after $(wc -l <"$record") of $((steps + 1)) record lines; its processes: $(tr '\n' ' ' <<<"$pids")"
wait_gone "$run_id" 5 ||
  fail "processes of the run still running 5 s after their launcher was killed: $(run_pids "$run_id" | tr '\n' ' ')"
lines=$(wc -l <"$record")
[ "$lines" -lt $((steps + 1)) ] || fail "the mission completed before the launcher was killed: the test proves nothing"
echo "every process of the run is gone; the record stopped at $lines lines"
echo "PASS"
