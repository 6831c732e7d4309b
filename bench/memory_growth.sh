#!/usr/bin/env bash
# Memory of a long mission (docs/protocol.md, "QoS": memory does not grow with the mission).
# Not a test (Run.MemoryBounded is): runs a lockstep `vantage run` of the default scenario
# with STEPS steps (default 20000) and prints a Markdown table of each process's resident
# memory (VmRSS) when the record reached lines 100, 2000 and STEPS, its last sample and its
# growth per step from line 100, with the load average at the end.
#
# Usage (from anywhere): bench/memory_growth.sh [BIN_DIR] [STEPS]
#   BIN_DIR  directory holding vantage and the three processes (default: build/bin)
# Uses DDS domain 219 and the built-in localhost-only profile; work files go to a temporary
# directory (KEEP=1 keeps it).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$(cd "${1:-$root/build/bin}" && pwd)"
steps="${2:-20000}"
[[ -x "$bin/vantage" ]] || { echo "memory_growth.sh: $bin/vantage not found" >&2; exit 2; }
tmp="$(mktemp -d /tmp/vantage-memory-growth.XXXXXX)"
trap '[[ "${KEEP:-0}" == 1 ]] || rm -rf "$tmp"' EXIT
marks="100,2000,$steps"
((steps > 2000)) || marks="100,$steps"
"$root/tests/integration/memory_growth.sh" "$bin" "$root/scenarios/default.yaml" "$steps" 219 "$tmp/run" "$marks"
