#!/usr/bin/env bash
# View.Join / View.JoinRealTime: vantage_view joins a run it did not start, by DDS domain and
# run id (docs/view.md, "Joining a run: vantage_view"). Around one `vantage run --run-id R`:
#   * viewer A, started before the run (--view-wait 1), and viewer L, started once the run has
#     written 5 lines, each serve a @foxglove/ws-protocol client (tests/js/live_client.mjs)
#     that must receive the same messages, in the same order, as the run's run.mcap (the
#     feed keeps 256 lines and the scenarios have fewer, so L too gets every line);
#   * viewer W of another run id sees nothing and says so (exit 7);
#   * viewer K is killed (SIGKILL) once the run has written 10 lines;
#   * a stranger (vantage_test_view_injector) writes a scenario that is none, a line of another
#     run id, a line that is no JSON and a line naming an unknown robot: viewer A rejects and
#     counts all four and shows none (its client's messages still equal the file's);
#   * the run completes as ever: exit 0, a record `vantage check` accepts, an MCAP file that
#     passes the reader's checks;
# then a second run whose world is killed (SIGKILL) after 5 lines: its viewer B ends with
# exit 4, naming the last line it got (a run that lost its data is never shown as complete).
#   view_join.sh <bin dir> <scenario> <domain> <first port> <work dir> [extra vantage run flags...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=process_helpers.sh
. "$here/process_helpers.sh"
js="$here/../js"
bin="$1"; scenario="$2"; domain="$3"; port="$4"; work="$5"; shift 5
[ -d "$js/node_modules/@foxglove/ws-protocol" ] || fail "$js/node_modules is missing: run deploy/setup.sh"
rm -rf "$work"; mkdir -p "$work"
run_id="view-join-$domain"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
lines() { [ -f "$work/dds/run.jsonl" ] && wc -l <"$work/dds/run.jsonl" || echo 0; }

# The stranger's line: a line of the scenario's own record, with an id of no robot of it.
"$bin/vantage" sim --scenario "$scenario" --out "$work/sim" --no-mcap >/dev/null
sed -n 3p "$work/sim/run.jsonl" | sed 's/"r1"/"r9"/g' >"$work/stranger.jsonl"
grep -q '"r9"' "$work/stranger.jsonl" || fail "no robot r1 in the scenario's record"

view() {  # view <name> <port> [flags...]: a vantage_view in the background
  local name="$1" p="$2"; shift 2
  "$bin/vantage_view" --domain "$domain" --view "$p" "$@" >"$work/view-$name.log" 2>&1 &
  pids+=("$!")
}
client() {  # client <name> <port>
  node "$js/live_client.mjs" --url "ws://127.0.0.1:$2" --out "$work/client-$1.jsonl" >"$work/client-$1.log" 2>&1 &
  pids+=("$!")
}
view A "$port" --run-id "$run_id" --view-wait 1; view_a=$!
client A "$port"; client_a=$!
view W "$((port + 3))" --run-id "$run_id-other" --startup-timeout 4; view_w=$!
view K "$((port + 2))" --run-id "$run_id"; view_k=$!
# Viewers A and K (W reads another run's partition): the injector writes once both matched.
"$bin/vantage_test_view_injector" --domain "$domain" --run-id "$run_id" --line-file "$work/stranger.jsonl" \
  --viewers 2 >"$work/injector.log" 2>&1 &
injector=$!; pids+=("$injector")

"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$run_id" --out "$work/dds" --quiet "$@" \
  >"$work/run.log" 2>&1 &
run=$!; pids+=("$run")
late_started=0; killed=0
while kill -0 "$run" 2>/dev/null; do
  n=$(lines)
  if [ "$late_started" -eq 0 ] && [ "$n" -ge 5 ]; then
    view L "$((port + 1))" --run-id "$run_id" --view-wait 1; view_l=$!
    client L "$((port + 1))"; client_l=$!
    late_started=$n
  fi
  if [ "$killed" -eq 0 ] && [ "$n" -ge 10 ]; then kill -KILL "$view_k"; killed=$n; fi
  sleep 0.02
done
rc=0; wait "$run" || rc=$?
[ "$rc" -eq 0 ] || { cat "$work/run.log"; fail "vantage run exited with $rc"; }
[ "$late_started" -gt 0 ] && [ "$killed" -gt 0 ] || fail "the run ended before the late viewer joined or viewer K was killed"
echo "viewer L started at line $late_started, viewer K killed at line $killed (of $(lines))"
check_flags=()
for a in "$@"; do [ "$a" = --realtime ] && check_flags+=(--realtime); done
"$bin/vantage" check --scenario "$scenario" --record "$work/dds/run.jsonl" "${check_flags[@]}" || fail "vantage check"
"$here/mcap_check.sh" "$work/dds/run.mcap" "$work/dds/run.jsonl"

for v in A L; do
  eval "vp=\$view_$(echo $v | tr A-Z a-z)"; eval "cp=\$client_$(echo $v | tr A-Z a-z)"
  rc=0; wait "$vp" || rc=$?
  cat "$work/view-$v.log"
  [ "$rc" -eq 0 ] || fail "viewer $v exited with $rc"
  wait "$cp" || { cat "$work/client-$v.log"; fail "the client of viewer $v failed"; }
  node "$js/compare_live.mjs" --mcap "$work/dds/run.mcap" --received "$work/client-$v.jsonl" ||
    fail "the client of viewer $v did not receive the file's messages"
  [ "$(head -c 200 "$work/client-$v.jsonl" | grep -c '"logTime":"0"')" -eq 1 ] || fail "viewer $v did not serve line 0"
  grep -Eq "^\[view\] info: view: run '$run_id' on DDS domain $domain \(2 robots, [0-9]+ steps\) live at ws://127\.0\.0\.1:" \
    "$work/view-$v.log" || fail "viewer $v printed no URL"
  grep -Eq "^\[view\] info: view: run '$run_id' on DDS domain $domain complete: [0-9]+ lines served" "$work/view-$v.log" ||
    fail "viewer $v did not report the run complete"
done
wait "$injector" || { cat "$work/injector.log"; fail "the injector failed"; }
for reason in "scenario: " "line k=0: of run 'someone-else', not '$run_id'" "line k=0: not a record line" \
              "line k=2: unknown robot 'r9' in robots"; do
  grep -Fq "warning: view: rejected view feed sample: $reason" "$work/view-A.log" || fail "viewer A did not reject: $reason"
done
grep -Eq "complete: [0-9]+ lines served, 4 samples rejected$" "$work/view-A.log" || fail "viewer A did not count 4 rejected samples"

rc=0; wait "$view_w" || rc=$?
cat "$work/view-W.log"
[ "$rc" -eq 7 ] || fail "the viewer of another run id exited with $rc, not 7"
grep -Fq "error: view: no world of run '$run_id-other' on DDS domain $domain publishes a view feed within the startup timeout of 4 s" \
  "$work/view-W.log" || fail "the viewer of another run id did not say it sees nothing"
! grep -q "live at" "$work/view-W.log" || fail "the viewer of another run id served a view"

# The world killed mid-run: its viewer says the run ended without its last line, exit 4.
killed_id="$run_id-killed"
view B "$((port + 2))" --run-id "$killed_id"; view_b=$!
"$bin/vantage" run --scenario "$scenario" --domain "$domain" --run-id "$killed_id" --out "$work/killed" --quiet "$@" \
  >"$work/run-killed.log" 2>&1 &
run=$!; pids+=("$run")
for _ in $(seq 600); do
  [ -f "$work/killed/run.jsonl" ] && [ "$(wc -l <"$work/killed/run.jsonl")" -ge 5 ] && break
  sleep 0.02
done
world=$(run_pids "$killed_id" vantage_world)
[ -n "$world" ] || fail "no world of run $killed_id to kill"
kill -KILL $world
rc=0; wait "$run" || rc=$?
[ "$rc" -ne 0 ] || fail "the run whose world was killed exited 0"
rc=0; wait "$view_b" || rc=$?
cat "$work/view-B.log"
[ "$rc" -eq 4 ] || fail "the viewer of the run whose world was killed exited with $rc, not 4"
grep -Eq "error: view: the world of run '$killed_id' on DDS domain $domain left after line k=[0-9]+ of [0-9]+: the run ended without its last line" \
  "$work/view-B.log" || fail "viewer B did not name the world's loss"
echo PASS
