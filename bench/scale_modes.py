#!/usr/bin/env python3
"""Planning modes against the number of robots: time per plan, time per closed-loop step over
DDS, and J relative to the exact centralised plan, as JSON (bench/make_tables.py renders it).

    bench/scale_modes.py --json out/bench/scale.json              # every robot count and mode
    bench/scale_modes.py --json scale.json --budget 0.05 --plans 5 --bin build/bin

Robot counts and scenarios: 2 scenarios/default.yaml, 3 three-robots.yaml, 4 four-robots.yaml,
8 eight-robots.yaml, 16 sixteen-robots.yaml. Modes:

  exact          --mode centralised, no time limit: only where the exact search fits its
                 budget (docs/model.md section 6, "Search size"); elsewhere `vantage plan`
                 refuses it and the row says so.
  anytime        --mode centralised with a time budget per plan (`vantage plan --deadline B`,
                 `vantage run --plan-budget B`).
  coordinated    --mode coordinated, where the binary has it (else the row says it is skipped), with
                 the scenario's planner.coordination_rounds; a scenario that sets a cap other than
                 the default (4) gets a second coordinated row with the default cap.
  decentralised  --mode decentralised.

Per robot count and mode:
  plan      `vantage plan` (k = 0, in-process) run --plans times: the median of the plans'
            own `seconds` and the objective J (the first run's; the exact and per-robot modes
            give the same J every time).
  step      one `vantage run --quiet` (every process over DDS, localhost-only profile, lockstep,
            DDS domain --domain): its progress lines are timestamped as they arrive, and the
            time per step is (time of line T - time of line 0) / T, so process start,
            discovery and shutdown are left out. Also the final J of the run (min over the
            targets of lambda_min at k = T).
  relative  J of the plan / J of the exact plan, and final J of the run / final J of the exact
            run, where the exact mode ran.

Standard library only; every DDS run uses the built-in localhost-only profile.
"""

import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

SCENARIOS = [(2, "scenarios/default.yaml"), (3, "scenarios/three-robots.yaml"), (4, "scenarios/four-robots.yaml"),
             (8, "scenarios/eight-robots.yaml"), (16, "scenarios/sixteen-robots.yaml")]
MODES = ["exact", "anytime", "coordinated", "decentralised"]
DEFAULT_ROUNDS = 4  # planner.coordination_rounds when a scenario does not set it (docs/scenario.md)


def fail(message):
    sys.exit("scale_modes.py: " + message)


def mode_flags(mode, budget, command):
    """The flags of `vantage plan` (command "plan") or `vantage run` ("run") for a mode."""
    if mode == "exact":
        return ["--mode", "centralised"]
    if mode == "anytime":
        return ["--mode", "centralised", "--deadline" if command == "plan" else "--plan-budget", str(budget)]
    return ["--mode", mode]


def min_eig(information):
    a, b, c = information
    return (a + c) / 2 - math.sqrt(((a - c) / 2) ** 2 + b * b)


def plan(vantage, scenario, mode, budget, repetitions):
    """Returns (row fields, or None with the reason the mode does not run here)."""
    seconds, objective = [], None
    for _ in range(repetitions):
        result = subprocess.run([vantage, "plan", "--scenario", scenario] + mode_flags(mode, budget, "plan"),
                                cwd=ROOT, capture_output=True, text=True)
        if result.returncode == 2:
            message = result.stderr.strip()
            if "beyond the budget" in message:
                return None, "beyond the exact-search budget"
            if "--mode" in message:
                return None, "mode not in this build"
            fail(f"vantage plan {scenario} ({mode}) refused: {message}")
        if result.returncode != 0:
            fail(f"vantage plan {scenario} ({mode}) exited {result.returncode}: {result.stderr.strip()}")
        out = json.loads(result.stdout)
        seconds.append(out["seconds"])
        if objective is None:
            objective = out["objective"]
    return {"plan_seconds": statistics.median(seconds), "plan_objective": objective}, None


def run(vantage, scenario, mode, budget, domain, out):
    command = [vantage, "run", "--scenario", scenario, "--domain", str(domain), "--out", str(out)] + \
        mode_flags(mode, budget, "run")
    started = time.monotonic()
    stamps = {}
    with subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True) as p:
        for line in p.stdout:  # progress lines "[world] k=  12 ...", one per step as it is recorded
            match = re.match(r"\[world\] k=\s*(\d+)\b", line)
            if match:
                stamps[int(match.group(1))] = time.monotonic()
        rc = p.wait()
    wall = time.monotonic() - started
    if rc != 0:
        fail(f"{' '.join(command)} exited {rc}")
    record = [json.loads(line) for line in (out / "run.jsonl").read_text(encoding="utf-8").splitlines()]
    steps = record[-1]["k"]
    if 0 not in stamps or steps not in stamps:
        fail(f"{' '.join(command)}: no progress lines for k = 0 and k = {steps} (the format changed?)")
    plan_seconds = [line["plan"]["seconds"] for line in record if "plan" in line]
    return {"steps": steps, "step_seconds": (stamps[steps] - stamps[0]) / steps, "run_seconds": wall,
            "run_plan_seconds": statistics.mean(plan_seconds),
            "final_j": min(min_eig(t["information"]) for t in record[-1]["targets"])}


ROUNDS_KEY = re.compile(r"^\s*coordination_rounds:\s*(\d+)", re.M)


def planned_rows(wanted):
    """The rows this benchmark writes, in order, without running anything (also --list-rows,
    which bench/make_tables.py --check-rows compares with the README's table): per robot count
    every mode of MODES, coordinated with the scenario's cap on descent rounds and, where that
    is not the default, once more with the default cap (default_rounds_copy)."""
    rows = []
    for robots, scenario in SCENARIOS:
        if robots not in wanted:
            continue
        text = (ROOT / scenario).read_text(encoding="utf-8")
        targets = len(re.findall(r"^\s*- id: t", text, re.M))
        cap = ROUNDS_KEY.search(text)
        rounds = int(cap.group(1)) if cap else DEFAULT_ROUNDS
        variants = [(mode, rounds if mode == "coordinated" else None, False) for mode in MODES]
        if rounds != DEFAULT_ROUNDS:
            variants.insert(MODES.index("coordinated") + 1, ("coordinated", DEFAULT_ROUNDS, True))
        for index, (mode, mode_rounds, default_copy) in enumerate(variants):
            row = {"index": index, "robots": robots, "targets": targets, "scenario": scenario, "mode": mode}
            if mode_rounds is not None:
                row["rounds"] = mode_rounds
            if default_copy:
                row["default_rounds_copy"] = True
            rows.append(row)
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", type=Path, help="write the results here (required unless --list-rows)")
    parser.add_argument("--bin", type=Path, default=ROOT / "build" / "bin", help="directory of vantage (build/bin)")
    parser.add_argument("--budget", type=float, default=0.05, help="seconds per plan of the anytime mode (0.05)")
    parser.add_argument("--plans", type=int, default=5, help="`vantage plan` runs per row (5)")
    parser.add_argument("--domain", type=int, default=200, help="DDS domain of the runs (200, the benchmarks')")
    parser.add_argument("--robots", default=",".join(str(n) for n, _ in SCENARIOS),
                        help="robot counts to measure (default: all)")
    parser.add_argument("--list-rows", action="store_true",
                        help="print the rows this benchmark writes (JSON: robots, targets, mode, rounds) and the "
                             "budget, without running anything")
    args = parser.parse_args()
    wanted = {int(n) for n in args.robots.split(",") if n.strip()}
    if args.list_rows:
        rows = [{k: v for k, v in row.items() if k in ("robots", "targets", "mode", "rounds")}
                for row in planned_rows(wanted)]
        print(json.dumps({"budget_seconds": args.budget, "rows": rows}))
        return
    if args.json is None:
        fail("--json FILE is required")
    vantage = args.bin.resolve() / "vantage"
    if not vantage.exists():
        fail(f"{vantage} not found (build first, or pass --bin)")
    os.environ.pop("VANTAGE_DDS_PROFILE", None)  # the built-in localhost-only profile

    rows = []
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="vantage-scale-") as tmp:
        exact = None
        for planned in planned_rows(wanted):
            robots, targets, scenario, mode, mode_rounds = (
                planned["robots"], planned["targets"], planned["scenario"], planned["mode"], planned.get("rounds"))
            if planned["index"] == 0:
                exact = None
            scenario_file = scenario
            if planned.get("default_rounds_copy"):  # the default cap, from a copy of the scenario without it
                text = (ROOT / scenario).read_text(encoding="utf-8")
                cap = ROUNDS_KEY.search(text)
                scenario_file = str(Path(tmp) / f"{robots}-default-rounds.yaml")
                Path(scenario_file).write_text(text[:cap.start()] + text[cap.end():].split("\n", 1)[1],
                                               encoding="utf-8")
            print(f"scale_modes.py: {robots} robots, {mode}", file=sys.stderr, flush=True)
            row = {"robots": robots, "targets": targets, "scenario": scenario, "mode": mode}
            if mode_rounds is not None:
                row["rounds"] = mode_rounds
            fields, skipped = plan(vantage, scenario_file, mode, args.budget, args.plans)
            if skipped:
                row["skipped"] = skipped
                rows.append(row)
                continue
            row.update(fields)
            row.update(run(vantage, scenario_file, mode, args.budget, args.domain,
                           Path(tmp) / f"{robots}-{mode}-{mode_rounds}"))
            if mode == "exact":
                exact = row
            if exact:
                row["plan_j_relative"] = row["plan_objective"] / exact["plan_objective"]
                row["final_j_relative"] = row["final_j"] / exact["final_j"]
            rows.append(row)
    result = {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(), "load_average": load,
              "budget_seconds": args.budget, "plans": args.plans, "rows": rows}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=1) + "\n", encoding="utf-8")
    print(f"scale_modes.py: wrote {args.json}", file=sys.stderr)


if __name__ == "__main__":
    main()
