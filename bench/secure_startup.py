#!/usr/bin/env python3
"""The start-up of a secured 16-robot run: how long, and with every robot?

    bench/secure_startup.py [--runs 10] [--scenario scenarios/sixteen-robots.yaml]
                            [--bin build/bin] [--steps 5] [--domain-base 200]

Runs `vantage run --secure` RUNS times (a copy of the scenario cut to --steps steps: the
start-up is what is measured) and prints a table: exit code, seconds from the launch to the
world's step 0, robots live at step 0, wall time, and the UDP datagrams the kernel dropped
for full socket buffers meanwhile (RcvbufErrors, /proc/net/snmp: the whole machine's); then,
per failed run, its first error or warning lines and its log (kept in a temporary directory).
docs/protocol.md, "Security", says why the start-up is paced. Domains 200.. (the benchmarks'
range, tests/integration/CMakeLists.txt). Standard library only.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def rcvbuf_errors():
    with open("/proc/net/snmp") as f:
        lines = [l.split() for l in f if l.startswith("Udp:")]
    header, values = lines[0], lines[1]
    return int(values[header.index("RcvbufErrors")])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "sixteen-robots.yaml"))
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--steps", type=int, default=5)
    parser.add_argument("--domain-base", type=int, default=200)
    args = parser.parse_args()
    with open(args.scenario) as f:
        text = f.read()
    robots = len(re.findall(r"^\s*- id:\s*r", text, re.M))
    text = re.sub(r"^steps:.*$", f"steps: {args.steps}", text, count=1, flags=re.M)
    work = tempfile.mkdtemp(prefix="vantage-secure-startup-")
    scenario = os.path.join(work, "scenario.yaml")
    with open(scenario, "w") as f:
        f.write(text)
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    print(f"secured start-up, {os.path.basename(args.scenario)} ({robots} robots, {args.steps} steps), "
          f"{os.cpu_count()} cores, load average {load} at the start")
    print("| run | exit | to step 0 [s] | robots live at step 0 | wall [s] | UDP drops |")
    print("|---|---|---|---|---|---|")
    complete = 0
    failures = []
    for run in range(args.runs):
        out = os.path.join(work, f"run{run}")
        before = rcvbuf_errors()
        start = time.monotonic()
        proc = subprocess.Popen([os.path.join(args.bin, "vantage"), "run", "--scenario", scenario, "--secure",
                                 "--domain", str(args.domain_base + run % 16), "--out", out],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        to_step0, live = None, "-"
        log_lines = []
        for line in proc.stdout:
            log_lines.append(line)
            if to_step0 is None and re.search(r"\[world\] k=\s*0/", line):
                to_step0 = time.monotonic() - start
                m = re.search(r"\((\d+)/(\d+) robots live\)", line)
                live = f"{m.group(1)}/{m.group(2)}" if m else f"{robots}/{robots}"
        code = proc.wait()
        wall = time.monotonic() - start
        drops = rcvbuf_errors() - before
        complete += code == 0 and live == f"{robots}/{robots}"
        print(f"| {run + 1} | {code} | {'-' if to_step0 is None else f'{to_step0:.1f}'} | {live} | {wall:.1f} | {drops} |",
              flush=True)
        with open(out + ".log", "w") as f:
            f.writelines(log_lines)
        if code != 0:
            why = [l.strip() for l in log_lines if "error" in l or "warning" in l][:3]
            failures.append(f"run {run + 1} (log {out}.log): " + (" / ".join(why) or "no error line"))
    print(f"\n{complete} of {args.runs} runs completed with every robot")
    for failure in failures:
        print(failure)
    return 0 if complete == args.runs else 1


if __name__ == "__main__":
    sys.exit(main())
