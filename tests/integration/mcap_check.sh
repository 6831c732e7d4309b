#!/usr/bin/env bash
# Reads an MCAP file back with the reference reader (tests/js/check_mcap.mjs on @mcap/core,
# installed by deploy/setup.sh): CRCs, indexed = streaming read, every message valid against
# its embedded schema, the values equal to the JSONL record (docs/view.md, "Checks").
#   mcap_check.sh <run.mcap> <run.jsonl> [other.mcap: the same messages, plan.seconds aside]
set -euo pipefail
js="$(cd "$(dirname "${BASH_SOURCE[0]}")/../js" && pwd)"
mcap="$1"; record="$2"; other="${3:-}"
command -v node >/dev/null || { echo "FAIL: node is missing: run deploy/setup.sh (it installs nodejs)"; exit 1; }
[ -d "$js/node_modules/@mcap/core" ] ||
  { echo "FAIL: $js/node_modules is missing: run deploy/setup.sh (npm ci in tests/js)"; exit 1; }
args=(--mcap "$mcap" --record "$record")
[ -z "$other" ] || args+=(--compare "$other")
node "$js/check_mcap.mjs" "${args[@]}"
