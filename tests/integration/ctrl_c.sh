#!/usr/bin/env bash
# Run.CtrlC / Run.CtrlCProcessGroup: interrupting `vantage run` stops every process.
#
# Starts `vantage run` on a long mission (in its own process group), lets it run ~1.5 s,
# then sends SIGINT
#   launcher: to the launcher only (it forwards SIGTERM to its children);
#   group:    to the whole process group, as a terminal's Ctrl-C does (the launcher and
#             every child get SIGINT at the same moment).
# Asserts: the launcher exits with 130 within 5 s, says it was interrupted, and no
# vantage_world / vantage_planner / vantage_agent process of this domain is left.
#
#   ctrl_c.sh <bin dir> <scenario> <domain> <work dir> launcher|group [extra run flags...]
set -euo pipefail
bin="$1"; scenario="$2"; domain="$3"; work="$4"; target="$5"; shift 5
case "$target" in launcher|group) ;; *) echo "ctrl_c.sh: target must be launcher or group"; exit 2;; esac
rm -rf "$work"; mkdir -p "$work"
# Processes of this run: the launcher passes "--domain <D>" to every child.
pattern="vantage_(world|planner|agent) .*--domain $domain( |\$)"

launcher=""
alive() {  # running and not a zombie (kill -0 succeeds on an unreaped child)
  local stat
  stat=$(cat /proc/"$1"/stat 2>/dev/null) || return 1
  stat=${stat##*) }
  [[ "${stat:0:1}" != Z ]]
}
leftovers() { pgrep -f -- "$pattern" || true; }
cleanup() {
  if [ -n "$launcher" ] && alive "$launcher"; then kill -KILL -- "-$launcher" 2>/dev/null || true; fi
  for p in $(leftovers); do kill -KILL "$p" 2>/dev/null || true; done
  [ -z "$launcher" ] || wait "$launcher" 2>/dev/null || true
}
trap cleanup EXIT
fail() {
  echo "---- vantage run log (last 60 lines) ----"; tail -n 60 "$work/run.log" 2>/dev/null || true
  echo "FAIL: $*"; exit 1
}

[ -z "$(leftovers)" ] || fail "processes of domain $domain are running before the test: $(leftovers)"

# setsid: its own process group (pgid = its pid; setsid does not fork here, the shell's
# background child is no group leader), like a foreground job in a terminal.
setsid "$bin/vantage" run --scenario "$scenario" --domain "$domain" --out "$work/dds" --quiet "$@" \
  >"$work/run.log" 2>&1 &
launcher=$!
sleep 0.3
pgid=$(ps -o pgid= -p "$launcher" | tr -d ' ')
[ "$pgid" = "$launcher" ] || fail "vantage run is not its own process group leader (pgid $pgid, pid $launcher)"

sleep 1.2
alive "$launcher" || fail "vantage run ended before the interrupt"
children=$(leftovers | tr '\n' ' ')
echo "before SIGINT: launcher $launcher, processes of domain $domain: $children"
[ -n "$children" ] || fail "no vantage_* process of domain $domain is running 1.5 s after the start"
records=$(wc -l 2>/dev/null <"$work/dds/run.jsonl" || echo 0)
echo "record lines at the interrupt: $records"

now_us() { local t=$EPOCHREALTIME; echo $((10#${t/./})); }
if [ "$target" = group ]; then kill -INT -- "-$launcher"; else kill -INT "$launcher"; fi
start=$(now_us)
while alive "$launcher"; do
  if [ $(($(now_us) - start)) -gt 5000000 ]; then
    echo "still running 5 s after SIGINT: $(leftovers | tr '\n' ' ')"
    fail "vantage run did not exit within 5 s of SIGINT"
  fi
  sleep 0.05
done
took_ms=$((($(now_us) - start) / 1000))
rc=0; wait "$launcher" || rc=$?
launcher=""
echo "vantage run exited with $rc, $took_ms ms after SIGINT"
left=$(leftovers | tr '\n' ' ')
if [ -n "$left" ]; then
  for p in $left; do ps -o pid,ppid,stat,args -p "$p" || true; done
  fail "processes of domain $domain left after vantage run exited: $left"
fi
[ "$rc" -eq 130 ] || fail "vantage run exited with $rc after SIGINT, expected 130"
grep -q "interrupted" "$work/run.log" || fail "vantage run did not report the interrupt"
grep -Eq "^\[vantage\] [a-z]+: run: interrupted" "$work/run.log" || fail "the launcher did not report the interrupt"
echo "PASS"
