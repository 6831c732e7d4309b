#!/usr/bin/env python3
"""Bit-identity guard for refactorings (issue 19): hashes of every record and plan JSON.

For every shipped scenario (scenarios/*.yaml, *.json) x mode (centralised, decentralised,
coordinated) x method (eets, eets+sqp) it runs `vantage sim` (run.jsonl, plot.svg) and
`vantage plan` (the plan JSON at k = 0), drops the wall-time keys (`plan.seconds` of each
record line, `seconds` of the plan JSON: docs/record.md, docs/plan-json.md) and prints one
line per output: its name, the exit code and the SHA-256 of the rest. Two builds give the
same plans and records exactly when their outputs are equal:

    bench/golden_records.py --bin build/bin > after.txt
    diff before.txt after.txt

A combination the planner refuses (e.g. the exact centralised search of eight-robots.yaml,
beyond its budget) is listed with its exit code and the hash of its (empty) output, so a
refusal that changes shows too. --instructions adds the instruction count of each `vantage plan`
of the scenarios named by --instructions-of (valgrind --tool=callgrind: the whole process,
scenario loading included), for the "equal or lower" rule; those lines start with '#' (they
are measurements, not part of the identity).
"""
import argparse
import hashlib
import pathlib
import re
import subprocess
import sys
import tempfile

MODES = ["centralised", "decentralised", "coordinated"]
METHODS = ["eets", "eets+sqp"]
# The wall time of a plan: the only value that differs between two runs.
SECONDS = re.compile(rb',"seconds":[-+0-9.eE]+')


def digest(data: bytes) -> str:
    return hashlib.sha256(SECONDS.sub(b"", data)).hexdigest()


def instructions(cmd: list[str]) -> str:
    # callgrind's count is exact and the same on every run (perf's hardware counter is not
    # available in every virtual machine).
    out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd],
                         capture_output=True, check=False)
    found = re.search(rb"Collected : (\d+)", out.stderr)
    return found.group(1).decode() if found else "unavailable"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default="build/bin", help="directory of the vantage binary")
    parser.add_argument("--scenarios", default=str(pathlib.Path(__file__).parent.parent / "scenarios"))
    parser.add_argument("--instructions", action="store_true",
                        help="also count the instructions of `vantage plan`")
    parser.add_argument("--instructions-of", default="default.yaml,three-robots.yaml,heterogeneous.yaml",
                        help="comma-separated scenario file names whose plans --instructions counts")
    parser.add_argument("--only", default="", help="only scenarios whose file name contains this")
    args = parser.parse_args()
    vantage = str(pathlib.Path(args.bin) / "vantage")
    scenarios = sorted(p for p in pathlib.Path(args.scenarios).iterdir()
                       if p.suffix in (".yaml", ".json") and args.only in p.name)
    with tempfile.TemporaryDirectory(prefix="golden-") as tmp:
        for scenario in scenarios:
            for mode in MODES:
                for method in METHODS:
                    name = f"{scenario.name} {mode} {method}"
                    choice = ["--scenario", str(scenario), "--mode", mode, "--method", method]
                    plan_cmd = [vantage, "plan", *choice]
                    plan = subprocess.run(plan_cmd, capture_output=True, check=False)
                    print(f"{name} plan rc={plan.returncode} {digest(plan.stdout)}", flush=True)
                    if (args.instructions and plan.returncode == 0
                            and scenario.name in args.instructions_of.split(",")):
                        print(f"# {name} plan instructions {instructions(plan_cmd)}", flush=True)
                    out = pathlib.Path(tmp) / "sim"
                    sim = subprocess.run([vantage, "sim", *choice, "--quiet", "--log-level", "off",
                                          "--out", str(out)], capture_output=True, check=False)
                    for file in ("run.jsonl", "plot.svg"):
                        path = out / file
                        data = path.read_bytes() if path.exists() else b""
                        print(f"{name} {file} rc={sim.returncode} {digest(data)}", flush=True)
                        if path.exists():
                            path.unlink()
    return 0


if __name__ == "__main__":
    sys.exit(main())
