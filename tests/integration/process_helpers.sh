# Shell helpers of the fault tests (sourced, not run): processes of a run by their run id,
# waiting for them to end, and a failure report. Used by launcher_loss.sh, world_lost.sh,
# run_conflict.sh, two_runs.sh, output_full.sh and bench/failure_detection.sh.
#
# The caller sets $work (its work directory; *.log files there are shown on failure).

# alive PID: running and not a zombie (kill -0 succeeds on an unreaped child).
alive() {
  local stat
  stat=$(cat /proc/"$1"/stat 2>/dev/null) || return 1
  stat=${stat##*) }
  [[ "${stat:0:1}" != Z ]]
}

# run_pids RUN_ID [PROGRAM] [LATER ARGUMENTS]: pids of the Vantage processes started with
# --run-id RUN_ID (vantage run passes "--run-id <id>" to every process), e.g.
# run_pids "$id" vantage_agent "--robot r3" (the agent of r3), run_pids "$id" (all of them).
run_pids() {
  pgrep -f -- "${2:-vantage_(world|planner|agent)} .*--run-id $1( |\$)${3:+.*$3( |\$)}" || true
}

# wait_gone RUN_ID SECONDS: waits until no process of the run is left; false if some are.
wait_gone() {
  local deadline=$((SECONDS + $2))
  while [ -n "$(run_pids "$1")" ] && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.1; done
  [ -z "$(run_pids "$1")" ]
}

# kill_run RUN_ID: SIGKILL whatever is left of the run (cleanup).
kill_run() {
  local p
  for p in $(run_pids "$1"); do kill -KILL "$p" 2>/dev/null || true; done
}

# cleanup_launcher: EXIT trap of the tests of one `vantage run` ($launcher, its pid, empty once
# reaped; $run_id, its run id): SIGKILL to the launcher and to whatever is left of its run.
cleanup_launcher() {
  [ -z "${launcher:-}" ] || kill -KILL "$launcher" 2>/dev/null || true
  kill_run "$run_id"
}

# wait_pid PID SECONDS: waits for a child of this shell to end; sets $rc (124 if it did not).
wait_pid() {
  local deadline=$((SECONDS + $2))
  while alive "$1" && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.05; done
  if alive "$1"; then rc=124; return; fi
  rc=0; wait "$1" 2>/dev/null || rc=$?
}

# wait_lines FILE N SECONDS: waits until FILE has at least N lines; false if it has not.
wait_lines() {
  local deadline=$((SECONDS + $3)) n=0
  while [ "$SECONDS" -lt "$deadline" ]; do
    n=$(wc -l 2>/dev/null <"$1" || echo 0)
    [ "$n" -ge "$2" ] && return 0
    sleep 0.005
  done
  return 1
}

# fail MESSAGE: shows the end of every log of $work, then fails the test.
fail() {
  local f
  for f in "$work"/*.log; do
    [ -f "$f" ] || continue
    echo "---- $(basename "$f") (last 40 lines) ----"; tail -n 40 "$f"
  done
  echo "FAIL: $*"; exit 1
}

# now_ms: wall clock in milliseconds (bash 5 EPOCHREALTIME).
now_ms() { local t=$EPOCHREALTIME; echo $((10#${t/./} / 1000)); }

# expect_exit CODE PATTERN LOG COMMAND...: runs COMMAND (output to LOG, then shown); fails
# the test unless it exits CODE with a line matching PATTERN.
expect_exit() {
  local code="$1" pattern="$2" log="$3" rc=0; shift 3
  "$@" >"$log" 2>&1 || rc=$?
  cat "$log"
  [ "$rc" -eq "$code" ] || fail "exit $rc, expected $code: $*"
  grep -Eq "$pattern" "$log" || fail "no message matching '$pattern': $*"
}
