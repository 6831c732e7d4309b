#!/usr/bin/env python3
"""A seeded fault campaign: many short `vantage run`s, each with one fault.

Every run draws, from the campaign's seed: a planning mode, a timing mode (lockstep, or real
time with a short step), a victim (the world, the planner when centralised, or an agent), a
fault (SIGKILL; SIGSTOP for a while then SIGCONT; SIGKILL then the same process started again
at once or after a while), the moment of the fault and, with --loss, a UDP loss rate (each run
then goes inside a network namespace of its own that drops that share of packets:
deploy/lossy-netns.sh). It then holds the run to the rule of docs/failures.md:

  * exit 0: the record has every line and `vantage check` (`--realtime` in real time)
    accepts it;
  * otherwise the documented exit code for that fault (the world lost: 1; a process lost
    under --strict: 3), with the launcher's message naming the process; under loss also
    exit 1 when the world names bearings of a live robot that were never fused;
  * never a run that hangs, and no process of the run left behind.

It prints one line per run and a table of faults tried and outcomes; it exits 1 if any run
broke the rule (the runs that did are listed with their work directories, kept for reading).

  bench/fault_campaign.py [--bin build/bin] [--runs 40] [--seed 1] [--loss 0,20]
                          [--modes centralised,decentralised,coordinated]
                          [--timing lockstep,realtime] [--victims world,planner,agent]
                          [--faults kill,stop,restart] [--domain-base 224] [--domains 8]
                          [--case MODE,TIMING,VICTIM,FAULT[,SECONDS]] [--work DIR]

Standard library only. Runs one mission at a time (the machine has 2 cores); a run is about
5 s in real time (40 steps of 0.1 s) and under 2 s in lockstep.
"""

import argparse
import json
import os
import random
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
BASE_SCENARIO = REPO / "scenarios" / "default.yaml"
LOSSY = REPO / "deploy" / "lossy-netns.sh"

# The mission of every run: the default scenario, shorter in real time.
LOCKSTEP_STEPS = 400      # ~1.6 ms a step over DDS: the fault lands mid-run
REALTIME_STEPS = 40
REALTIME_STEP = 0.1       # tau [s]
RUN_LIMIT = 150.0         # s: a run still going after this has hung


def scenario_text(steps, step_duration):
    text = BASE_SCENARIO.read_text()
    text = re.sub(r"(?m)^steps:\s*\d+", f"steps: {steps}", text)
    text = re.sub(r"(?m)^step_duration:\s*[0-9.]+", f"step_duration: {step_duration}", text)
    return text


def pids_of(run_id, program=None, tail=None):
    """The pids of the processes of a run (vantage run passes --run-id to every one)."""
    out = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            argv = (Path("/proc") / entry / "cmdline").read_bytes().split(b"\0")
            stat = (Path("/proc") / entry / "stat").read_text()
        except OSError:
            continue
        if stat.rsplit(")", 1)[-1].split()[0] == "Z":
            continue
        args = [a.decode(errors="replace") for a in argv if a]
        if not args or not re.search(r"vantage_(world|planner|agent)$", args[0]):
            continue
        if "--run-id" not in args or args[args.index("--run-id") + 1] != run_id:
            continue
        if program and not args[0].endswith(program):
            continue
        if tail and " ".join(args[-len(tail):]) != " ".join(tail):
            continue
        out.append((int(entry), args))
    return out


def lines_of(path):
    try:
        with open(path, "rb") as f:
            return sum(1 for _ in f)
    except OSError:
        return 0


def one_run(spec):
    """One run with its fault, inside whatever network this process is in. Returns a dict."""
    work = Path(spec["work"])
    work.mkdir(parents=True, exist_ok=True)
    bin_dir = Path(spec["bin"])
    realtime = spec["timing"] == "realtime"
    steps = spec.get("realtime_steps", REALTIME_STEPS) if realtime else LOCKSTEP_STEPS
    scenario = work / "scenario.yaml"
    scenario.write_text(scenario_text(steps, spec.get("step", REALTIME_STEP) if realtime else 1.0))
    record = work / "dds" / "run.jsonl"
    run_id = spec["run_id"]
    cmd = [str(bin_dir / "vantage"), "run", "--scenario", str(scenario), "--out", str(work / "dds"),
           "--run-id", run_id, "--domain", str(spec["domain"]), "--mode", spec["mode"], "--quiet"]
    if realtime:
        cmd.append("--realtime")
    log = open(work / "run.log", "wb")
    started = time.monotonic()
    launcher = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    result = dict(spec)
    note = ""
    restarted = None
    # The fault, once the mission is under way.
    while lines_of(record) < 1 and launcher.poll() is None and time.monotonic() - started < 60:
        time.sleep(0.002)
    # The fault at a line of the record (lockstep: lines come every few milliseconds).
    target_line = spec["at_line"] if realtime else spec["at_line"] * LOCKSTEP_STEPS // REALTIME_STEPS // 2
    while lines_of(record) < target_line and launcher.poll() is None and time.monotonic() - started < 60:
        time.sleep(0.01 if realtime else 0.001)
    program = {"world": "vantage_world", "planner": "vantage_planner"}.get(spec["victim"], "vantage_agent")
    tail = ["--robot", spec["victim"].split(":")[1]] if spec["victim"].startswith("agent:") else None
    victims = pids_of(run_id, program, tail)
    if launcher.poll() is not None or len(victims) != 1:
        note = "the run ended before the fault" if launcher.poll() is not None else f"{len(victims)} victims"
        result["fault_applied"] = False
    else:
        pid, argv = victims[0]
        result["fault_applied"] = True
        result["fault_at_line"] = lines_of(record)
        if spec["fault"] == "stop":
            os.kill(pid, signal.SIGSTOP)
            time.sleep(spec["seconds"])
            os.kill(pid, signal.SIGCONT)
        else:
            os.kill(pid, signal.SIGKILL)
            if spec["fault"] == "restart":
                time.sleep(spec["seconds"])
                # Started again after the run ended, it would wait for a world (exit 7 after
                # its startup timeout): no part of the run, so not started.
                if launcher.poll() is None:
                    # A short startup timeout: one started as the run ends waits that long for
                    # a world (agent, planner) or for robots (a world) and exits.
                    if "--startup-timeout" in argv:
                        argv[argv.index("--startup-timeout") + 1] = "5"
                    else:
                        argv += ["--startup-timeout", "5"]
                    restarted = subprocess.Popen(argv, stdout=open(work / "restarted.log", "wb"),
                                                 stderr=subprocess.STDOUT)
                else:
                    note = "the run ended before the restart"
    try:
        rc = launcher.wait(timeout=max(1.0, RUN_LIMIT - (time.monotonic() - started)))
    except subprocess.TimeoutExpired:
        launcher.kill()
        rc = launcher.wait()
        note = (note + "; " if note else "") + f"hung: still running after {RUN_LIMIT:.0f} s"
        result["hung"] = True
    result["seconds_run"] = round(time.monotonic() - started, 2)
    result["rc"] = rc
    log.close()
    # A restarted process is no child of the launcher: it ends on the final clock, or with
    # the run's world lost; give it a few seconds.
    if restarted is not None:
        try:
            result["restarted_rc"] = restarted.wait(timeout=12)
        except subprocess.TimeoutExpired:
            restarted.kill()
            result["restarted_rc"] = "hung"
    deadline = time.monotonic() + 8
    while pids_of(run_id) and time.monotonic() < deadline:
        time.sleep(0.1)
    left = pids_of(run_id)
    for pid, _ in left:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
    result["left_behind"] = len(left)
    result["lines"] = lines_of(record)
    result["expected_lines"] = steps + 1
    if rc == 0 and result["lines"] == steps + 1:
        check = [str(bin_dir / "vantage"), "check", "--scenario", str(scenario), "--record", str(record),
                 "--mode", spec["mode"]] + (["--realtime"] if realtime else [])
        with open(work / "check.log", "wb") as f:
            result["check_rc"] = subprocess.call(check, stdout=f, stderr=subprocess.STDOUT)
    result["note"] = note
    return result


def judge(r):
    """The rule (docs/failures.md): an outcome, and a problem if the rule was broken."""
    text = Path(r["work"], "run.log").read_text(errors="replace") if Path(r["work"], "run.log").exists() else ""
    problems = []
    if r.get("hung"):
        problems.append("the run hung")
    if r["left_behind"]:
        problems.append(f"{r['left_behind']} processes left behind")
    if r.get("restarted_rc") == "hung":
        problems.append("the restarted process did not end")
    if r["rc"] == 0:
        if r["lines"] != r["expected_lines"]:
            problems.append(f"exit 0 with {r['lines']} of {r['expected_lines']} lines")
        elif r.get("check_rc") != 0:
            problems.append("exit 0 with a record vantage check rejects")
        outcome = "completed"
    else:
        outcome = f"exit {r['rc']}"
        # Exit codes the fault can document: the world lost fails the run (1), or with the
        # code of a process that reported it lost first (4), docs/failures.md.
        allowed = {1, 4} if r["victim"] == "world" else set()
        # Under loss, bearings of a live robot that were never fused fail the run (exit 1,
        # the UDP loss rows of the failure table), named by the world.
        unfused = r["loss"] > 0 and r["rc"] == 1 and "bearings were never fused" in text
        if unfused:
            outcome += ", bearings never fused"
        elif r["rc"] not in allowed and not r.get("hung"):
            problems.append(f"exit {r['rc']} is not the documented outcome of this fault")
        elif r["victim"] == "world" and "world" not in text:
            problems.append("the failure does not name the world")
    if r["victim"] == "planner" and r["fault"] == "restart" and r["rc"] == 0:
        # Taken over: the planner (the restarted one) planned the last step for every robot
        # (a centralised line without "by", docs/record.md).
        took_over = False
        try:
            lines = Path(r["work"], "dds", "run.jsonl").read_text().splitlines()
            last = json.loads(lines[-2]) if len(lines) >= 2 else {}
            took_over = "plan" in last and "by" not in last["plan"]
        except (OSError, ValueError):
            pass
        r["took_over"] = took_over
        if took_over:
            outcome += ", planner took over"
        elif r.get("expect_takeover") and r.get("fault_applied"):
            problems.append("the restarted planner did not take over")
    if not r.get("fault_applied"):
        outcome += " (no fault)"
    return outcome, problems


def draw(rng, i, args):
    if args.case:
        # A fixed case: mode,timing,victim,fault[,seconds]; only the moment (and an agent's id) is drawn.
        parts = args.case.split(",")
        mode, timing, victim, fault = parts[:4]
        spec = {
            "index": i, "mode": mode, "timing": timing,
            "victim": rng.choice(["agent:r1", "agent:r2"]) if victim == "agent" else victim,
            "fault": fault, "loss": rng.choice([int(x) for x in args.loss.split(",")]),
            "at_line": rng.randint(3, max(3, args.realtime_steps * 2 // 3)), "at_ms": rng.randint(0, 400),
            "seconds": float(parts[4]) if len(parts) > 4 else 0.0,
        }
        return spec
    modes = args.modes.split(",")
    mode = rng.choice(modes)
    timing = rng.choice(args.timing.split(","))
    victims = []
    for v in args.victims.split(","):
        if v == "planner" and mode != "centralised":
            continue
        victims += ["agent:r1", "agent:r2"] if v == "agent" else [v]
    victim = rng.choice(victims)
    fault = rng.choice(args.faults.split(","))
    spec = {
        "index": i,
        "mode": mode,
        "timing": timing,
        "victim": victim,
        "fault": fault,
        "loss": rng.choice([int(x) for x in args.loss.split(",")]),
        "at_line": rng.randint(3, max(3, args.realtime_steps * 2 // 3)),
        "at_ms": rng.randint(0, 400),
        # stop: 0.3 .. 3 s (below and above the 1 s lease); restart: at once .. 2 s later
        "seconds": round(rng.uniform(0.3, 3.0), 2) if fault == "stop" else rng.choice([0.0, 0.0, 0.5, 2.0]),
    }
    return spec


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=str(REPO / "build" / "bin"))
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--loss", default="0", help="UDP loss rates in percent, drawn per run (netns, root)")
    ap.add_argument("--modes", default="centralised,decentralised,coordinated")
    ap.add_argument("--timing", default="lockstep,realtime")
    ap.add_argument("--victims", default="world,planner,agent")
    ap.add_argument("--faults", default="kill,stop,restart")
    ap.add_argument("--case", default=None,
                    help="one case instead of random draws: mode,timing,victim,fault[,seconds] "
                         "(victim world, planner or agent; fault kill, stop or restart)")
    ap.add_argument("--step", type=float, default=REALTIME_STEP, help="real time: step_duration [s]")
    ap.add_argument("--realtime-steps", type=int, default=REALTIME_STEPS, help="real time: steps of the mission")
    ap.add_argument("--expect-takeover", action="store_true",
                    help="a restarted planner must take over again (the world accepts its offer)")
    ap.add_argument("--domain-base", type=int, default=224)
    ap.add_argument("--domains", type=int, default=8, help="run i uses domain base + i %% this")
    ap.add_argument("--work", default=None)
    ap.add_argument("--one", help=argparse.SUPPRESS)  # internal: one run from a JSON spec
    args = ap.parse_args()
    if args.one:
        print("RESULT " + json.dumps(one_run(json.loads(args.one))), flush=True)
        return 0

    work = Path(args.work or tempfile.mkdtemp(prefix="vantage-faults-"))
    work.mkdir(parents=True, exist_ok=True)
    rng = random.Random(args.seed)
    results = []
    print(f"fault campaign: seed {args.seed}, {args.runs} runs, work {work}")
    for i in range(args.runs):
        spec = draw(rng, i, args)
        spec.update(bin=str(Path(args.bin).resolve()), work=str(work / f"run{i:03d}"), step=args.step,
                    realtime_steps=args.realtime_steps, expect_takeover=args.expect_takeover,
                    run_id=f"faults-{args.seed}-{i}-{os.getpid()}", domain=args.domain_base + i % args.domains)
        if spec["loss"] > 0:
            shutil.rmtree(spec["work"], ignore_errors=True)
            Path(spec["work"]).mkdir(parents=True)
            cp = subprocess.run([str(LOSSY), "--loss", str(spec["loss"]), "--quiet", "--", sys.executable,
                                 __file__, "--one", json.dumps(spec)], capture_output=True, text=True)
            if cp.returncode == 77:
                print("SKIP: no network namespace with nftables here (root needed) for a lossy run")
                return 77
            found = [l for l in cp.stdout.splitlines() if l.startswith("RESULT ")]
            if not found:
                print(cp.stdout + cp.stderr)
                raise SystemExit("a lossy run gave no result")
            r = json.loads(found[-1][7:])
        else:
            r = one_run(spec)
        r["outcome"], r["problems"] = judge(r)
        results.append(r)
        what = f"{r['fault']}{'' if r['fault'] == 'kill' else ' ' + str(r['seconds']) + ' s'}"
        print(f"  run {i:3d}: {r['mode']:13s} {r['timing']:8s} loss {r['loss']:2d} %  {r['victim']:9s} {what:14s}"
              f" at line {r.get('fault_at_line', '-')!s:>4}: {r['outcome']}"
              f"{'  BROKEN: ' + '; '.join(r['problems']) if r['problems'] else ''}", flush=True)

    print()
    print("| victim | fault | timing | runs | completed | failed as documented | of which bearings never fused | broke the rule |")
    print("|---|---|---|---|---|---|---|---|")
    keys = sorted({(r["victim"].split(":")[0], r["fault"], r["timing"]) for r in results})
    for key in keys:
        group = [r for r in results if (r["victim"].split(":")[0], r["fault"], r["timing"]) == key]
        done = sum(1 for r in group if r["outcome"].startswith("completed") and not r["problems"])
        broke = sum(1 for r in group if r["problems"])
        unfused = sum(1 for r in group if "bearings never fused" in r["outcome"] and not r["problems"])
        print(f"| {key[0]} | {key[1]} | {key[2]} | {len(group)} | {done} | {len(group) - done - broke} | {unfused} | {broke} |")
    broken = [r for r in results if r["problems"]]
    print()
    if broken:
        print(f"{len(broken)} of {len(results)} runs broke the rule:")
        for r in broken:
            print(f"  run {r['index']}: {'; '.join(r['problems'])} (work {r['work']})")
        return 1
    print(f"all {len(results)} runs kept the rule")
    if not args.work:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
