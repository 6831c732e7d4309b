#!/usr/bin/env python3
"""Where the wall time of a whole `vantage run` goes: start, steps, end (a benchmark, not a test).

    bench/run_phases.py --bin build/bin --runs 10
    bench/run_phases.py --bin ../main/build/bin --bin build/bin --runs 10   # A/B, interleaved

Per run of `vantage run --scenario S` (lockstep unless --realtime; every process over DDS with
the built-in localhost-only profile, DDS domain 200 + run index, 200..215), the progress lines
are timestamped as they arrive:

  start  launch -> the record line of k = 0 (process start, DDS discovery, step 0's own work)
  steps  line k = 0 -> line k = T (the mission's own time)
  end    line k = T -> `vantage run` has exited (every process ended, the summary printed)
  over   wall - steps: what a run costs beyond its steps (docs/protocol.md, "Start and end")

With several --bin the runs alternate between them, so that both see the same load. Prints one
line per run and the median and range of each phase per binary, with the load average before
and after.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROGRESS = re.compile(r"\[world\] k=\s*(\d+)/(\d+)\b")


def one_run(vantage, scenario, domain, out, extra):
    command = [str(vantage), "run", "--scenario", scenario, "--domain", str(domain), "--out", str(out)] + extra
    started = time.monotonic()
    stamps, last = {}, None
    with subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True) as p:
        for line in p.stdout:
            match = PROGRESS.match(line)
            if match:
                stamps[int(match.group(1))] = time.monotonic()
                last = int(match.group(2))
        rc = p.wait()
    ended = time.monotonic()
    if rc != 0 or last is None or 0 not in stamps or last not in stamps:
        sys.exit(f"run_phases.py: {' '.join(command)} exited {rc} (progress lines: {len(stamps)})")
    return {"start": stamps[0] - started, "steps": stamps[last] - stamps[0], "end": ended - stamps[last],
            "wall": ended - started, "over": (ended - started) - (stamps[last] - stamps[0])}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bin", type=Path, action="append", help="directory of vantage (repeat for A/B)")
    parser.add_argument("--runs", type=int, default=10, help="runs per binary (default 10, at most 16)")
    parser.add_argument("--scenario", default="scenarios/default.yaml")
    parser.add_argument("--realtime", action="store_true", help="--realtime runs (the scenario's step)")
    args = parser.parse_args()
    bins = [b.resolve() for b in (args.bin or [ROOT / "build" / "bin"])]
    if not 1 <= args.runs <= 16:
        sys.exit("run_phases.py: --runs must be 1..16 (DDS domains 200..215)")
    for b in bins:
        if not (b / "vantage").exists():
            sys.exit(f"run_phases.py: {b / 'vantage'} not found")
    os.environ.pop("VANTAGE_DDS_PROFILE", None)  # the built-in localhost-only profile
    extra = ["--realtime"] if args.realtime else []  # not --quiet: the progress lines are the clock
    load_before = os.getloadavg()[0]
    results = {b: [] for b in bins}
    with tempfile.TemporaryDirectory(prefix="vantage-phases-") as tmp:
        for i in range(args.runs):
            for j, b in enumerate(bins):
                r = one_run(b / "vantage", args.scenario, 200 + i, Path(tmp) / f"{j}-{i}", extra)
                results[b].append(r)
                print(f"{b}: run {i + 1}: " + ", ".join(f"{k} {v:.3f} s" for k, v in r.items()), flush=True)
    load_after = os.getloadavg()[0]
    print(f"\n{args.scenario}{' --realtime' if args.realtime else ''}, {args.runs} runs per binary, "
          f"{os.cpu_count()} cores, load average {load_before:.1f} before, {load_after:.1f} after")
    print("| binary | start | steps | end | wall | wall - steps |\n|---|---|---|---|---|---|")
    for b, runs in results.items():
        cells = []
        for key in ("start", "steps", "end", "wall", "over"):
            values = [r[key] for r in runs]
            cells.append(f"{statistics.median(values):.3f} s ({min(values):.3f}–{max(values):.3f})")
        print(f"| {b} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
