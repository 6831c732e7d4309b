#!/usr/bin/env bash
# Compare.Layouts: `vantage compare --layout spread,paper` (docs/results.md, "Beside the
# paper") writes each layout's outputs in its own directory and DIR/layouts.md, says on
# stdout which layout matches the paper's Table I, and exits 0; the layout flags it refuses
# exit 2 naming the flag.
#   compare_layouts.sh <bin dir> <work dir>
set -euo pipefail
bin="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$bin/vantage" compare --layout spread,paper --trials 4 --steps 4 --seed 3 --jobs 2 \
  --out "$work/out" --quiet >"$work/compare.log" 2>&1 || { cat "$work/compare.log"; fail "vantage compare exited non-zero"; }
cat "$work/compare.log"
for layout in spread paper; do
  [[ -s "$work/out/$layout/report.md" && -s "$work/out/$layout/trials.csv" ]] || fail "no report of $layout"
  grep -q "^0,$layout,eets3," "$work/out/$layout/trials.csv" || fail "trials.csv of $layout does not say its layout"
done
grep -q "matches the paper best" "$work/out/layouts.md" || fail "layouts.md does not say which layout matches"
grep -q "<- matches best" "$work/compare.log" || fail "stdout does not say which layout matches"
# The paper layout's trial files carry its setting (sigma 0.0846, priors x 0.175).
grep -q "bearing_sigma: 0.0846" "$work/out/paper/trials/000.yaml" || fail "paper trial without sigma 0.0846"
# Flags it refuses, each naming itself.
refused() {
  local flag="$1"; shift
  set +e
  "$bin/vantage" compare --trials 2 --steps 2 --out "$work/refused" --quiet "$@" >"$work/refused.log" 2>&1
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || { cat "$work/refused.log"; fail "$* exited $rc, not 2"; }
  grep -q -- "$flag" "$work/refused.log" || { cat "$work/refused.log"; fail "$* did not name $flag"; }
}
refused --layout --layout paper,paper
refused --layout --layout spread,sideways
refused --bearing-sigma --heterogeneous --bearing-sigma 0.1
refused --distributed --layout spread,paper --distributed 1
refused prior_scale --prior-scale 0
refused area --area -1
echo "PASS"
