# Sourced by the integration scripts that start Vantage processes by hand
# (agent_killed.sh, planner_failover.sh): the processes by name in `pid_of`, and how to
# wait for one, kill what is left, and report a failure with every log.
#   $bin, $work, $record    # the executables, the work dir (its *.log are shown on
#                           # failure) and the world's record, $work/dds/run.jsonl
#   "${common[@]}"          # the flags every process gets (--scenario, --domain)

declare -A pid_of=()

alive() {  # running and not a zombie (kill -0 succeeds on an unreaped child)
  local stat
  stat=$(cat /proc/"$1"/stat 2>/dev/null) || return 1
  stat=${stat##*) }
  [[ "${stat:0:1}" != Z ]]
}

# Kills every process still running (the EXIT trap).
cleanup() {
  for name in "${!pid_of[@]}"; do
    local pid="${pid_of[$name]}"
    if alive "$pid"; then kill -KILL "$pid" 2>/dev/null || true; fi
    wait "$pid" 2>/dev/null || true
  done
}
trap cleanup EXIT

# fail MESSAGE: the tail of every log, the record's length, then exit 1.
fail() {
  for f in "$work"/*.log; do echo "---- $(basename "$f") (last 40 lines) ----"; tail -n 40 "$f"; done
  echo "---- record: $(wc -l 2>/dev/null <"$record" || echo 0) lines ----"
  echo "FAIL: $*"; exit 1
}

# wait_exit NAME TIMEOUT_S: waits for the process to end; sets $rc (124 on timeout).
wait_exit() {
  local pid="${pid_of[$1]}" deadline=$((SECONDS + $2))
  while alive "$pid" && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.05; done
  if alive "$pid"; then rc=124; return; fi
  rc=0; wait "$pid" 2>/dev/null || rc=$?
  unset "pid_of[$1]"
}

# start_mission ROBOTS...: the world (record in $work/dds), the planner and one agent per
# robot, as pid_of[world], pid_of[planner], pid_of["agent ID"], each logging to $work.
start_mission() {
  "$bin/vantage_world" "${common[@]}" --out "$work/dds" >"$work/world.out" 2>"$work/world.log" &
  pid_of[world]=$!
  "$bin/vantage_planner" "${common[@]}" >"$work/planner.out" 2>"$work/planner.log" &
  pid_of[planner]=$!
  local r
  for r in "$@"; do
    "$bin/vantage_agent" "${common[@]}" --robot "$r" >"$work/agent-$r.out" 2>"$work/agent-$r.log" &
    pid_of["agent $r"]=$!
  done
}

# wait_for_lines N: until the world has written N record lines (60 s at most; fails if the
# world exits first).
wait_for_lines() {
  local deadline=$((SECONDS + 60)) lines=0
  while [ "$SECONDS" -lt "$deadline" ]; do
    lines=$(wc -l 2>/dev/null <"$record" || echo 0)
    [ "$lines" -ge "$1" ] && return
    alive "${pid_of[world]}" || fail "the world exited after $lines record lines"
    sleep 0.01
  done
  fail "the world wrote only $lines record lines in 60 s"
}
