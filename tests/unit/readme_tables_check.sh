#!/usr/bin/env bash
# Bench.ReadmeTablesStale: bench/make_tables.py --check-rows catches a README table that keeps a
# row the benchmarks no longer produce and one that lacks a row they do produce (the check that
# Bench.ReadmeTables runs on the real README). Usage: readme_tables_check.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir="$1"
build_dir="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# The 16-robot decentralised row dropped, a runs row the benchmark does not have added.
sed -e '/^| 16 (8) | decentralised |/d' \
    -e 's/^| centralised EETS | \(.*\)$/| centralised EETS | \1\n| a configuration that is gone | 1 s | 1 s | 1 s |/' \
    "$source_dir/README.md" >"$tmp/README.md"
if python3 "$source_dir/bench/make_tables.py" --check-rows --build "$build_dir" --readme "$tmp/README.md" \
    2>"$tmp/err"; then
  echo "FAIL: --check-rows accepted a README with a row dropped and a row added" >&2
  exit 1
fi
cat "$tmp/err"
grep -q "scale: the README lacks the row 16 (8) | decentralised" "$tmp/err" ||
  { echo "FAIL: the dropped scale row is not named" >&2; exit 1; }
grep -q "runs: the README keeps a row the benchmarks no longer produce: a configuration that is gone" "$tmp/err" ||
  { echo "FAIL: the stale runs row is not named" >&2; exit 1; }
echo "PASS"
