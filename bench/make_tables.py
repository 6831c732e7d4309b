#!/usr/bin/env python3
"""Regenerate the benchmark tables of README.md from the benchmarks' JSON output.

    bench/make_tables.py                      # run every benchmark, rewrite README.md
    bench/make_tables.py --only planner       # just the planner table (planner, dds, runs)
    bench/make_tables.py --json-dir out/bench # also keep the raw JSON there
    bench/make_tables.py --from out/bench     # no benchmark run: tables from saved JSON
    bench/make_tables.py --dry-run            # print the tables, leave README.md alone
    bench/make_tables.py --check-rows         # run nothing: do the README's rows match? (a test)

Four tables, each between marker comments in README.md that this script owns
(<!-- bench:NAME:begin --> ... <!-- bench:NAME:end -->; text outside them is never touched):

  planner  build/bin/vantage_bench_planner (Google Benchmark, --benchmark_out JSON): median
           wall time of --repetitions runs (min-max), leaves evaluated (the `evaluations`
           counter). Joint plans, the paper's times and the aims are fixed columns below.
  dds      build/bin/vantage_bench_dds --json, with EETS, with EETS + SQP, with EETS over the
           per-robot topics alone (VANTAGE_TOPIC_LAYOUT=per-robot) and with EETS and DDS
           Security (--secure): per-step latency observations(k) -> every plan(k) and the
           planner's solve time.
  runs     bench/dds_run_times.sh --json: wall time of whole `vantage run`s, plain and
           --secure.
  scale    bench/scale_modes.py --json: per robot count (2, 3, 4, 8, 16) and planning mode
           (centralised exact, centralised anytime at a budget, coordinated, decentralised):
           time per plan, per closed-loop step over DDS, and J relative to the exact plan.

Every DDS run uses the built-in localhost-only profile (nothing leaves the machine) on
domains 200..215, as the benchmarks themselves document. Timings depend on the machine and
its load; the tables say when and where they were measured.

Standard library only; works with Debian's python3.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Rows of the planner table: (benchmark, what, joint plans, leaves column, paper, aim).
# Leaves "counter" reads the benchmark's `evaluations` counter; anything else is printed.
# Paper: MATLAB times of the paper's Table I (2009 hardware).
PLANNER_ROWS = [
    ("BM_Eets_n2_K3", "EETS, n = 2, m = 2, N = 3, N_ω = 3 (default scenario)", "729", "counter", "0.12 s", "≤ 10 µs"),
    ("BM_Eets_n2_K9", "EETS, n = 2, N_ω = 9", "531 441", "counter", "39.7 s", "≤ 0.5 ms"),
    ("BM_Eets_n3_K3", "EETS, n = 3, m = 3, N_ω = 3", "19 683", "counter", "–", "–"),
    ("BM_Eets_n4_K3", "EETS, n = 4, m = 4, N_ω = 3", "531 441", "counter", "–", "≤ 1 ms"),
    ("BM_EetsSqp_n2_K3", "EETS + SQP (SLSQP), n = 2, N_ω = 3", "–", "–", "0.26–5.5 s", "≤ 10 ms"),
    ("BM_Decentralised_Eets_n2_K3", "decentralised EETS, n = 2", "2 × 27", "counter", "0.05–0.08 s", "–"),
    ("BM_BruteForce_n2_K3", "naive brute force, n = 2, N_ω = 3 (reference)", "729", "counter", "–", "–"),
]

TIME_UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def fail(message):
    sys.exit("make_tables.py: " + message)


def run(command, env=None):
    """Runs a benchmark, its output going to our stderr (progress); fails loudly."""
    print("make_tables.py: running " + " ".join(str(c) for c in command), file=sys.stderr, flush=True)
    result = subprocess.run([str(c) for c in command], cwd=ROOT, stdout=sys.stderr,
                            env=None if env is None else {**os.environ, **env})
    if result.returncode != 0:
        fail(f"{command[0]} exited with {result.returncode}")


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read benchmark output {path}: {e}")


def grouped(number):
    """123456 -> '123 456' (the README's digit grouping)."""
    return f"{int(number):,}".replace(",", " ")


def significant(value):
    """About two significant digits: 8.9, 19, 0.20 (at least one decimal below 10)."""
    if value >= 10:
        return f"{value:.0f}"
    return f"{value:.1f}" if value >= 1 else f"{value:.2f}"


def duration(seconds, unit=None):
    """A time in µs below 100 µs, else in ms below 1 s, else in s; unit forced if given."""
    if unit is None:
        unit = "µs" if seconds < 100e-6 else "ms" if seconds < 1.0 else "s"
    scale = {"µs": 1e6, "ms": 1e3, "s": 1.0}[unit]
    return significant(seconds * scale), unit


def machine_note(cores, load, when):
    return f"{cores} cores, load average {load:.1f} at the start, {when}"


def load_average():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


# ----------------------------------------------------------------------------- planner


def planner_table(data, repetitions_hint):
    runs = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"]).split("/")[0]
        unit = TIME_UNITS.get(b.get("time_unit", "ns"))
        if unit is None:
            fail(f"unknown time unit {b.get('time_unit')!r} in the planner benchmark output")
        runs.setdefault(name, []).append((b["real_time"] * unit, b.get("evaluations")))
    lines = [
        "| one plan at k = 0 (exact optimum) | time | joint plans | leaves evaluated | paper (MATLAB, 2009) | aim |",
        "|---|---|---|---|---|---|",
    ]
    repetitions = 0
    for bench, what, joint, leaves, paper, aim in PLANNER_ROWS:
        if bench not in runs:
            fail(f"{bench} is missing from the planner benchmark output")
        times = [t for t, _ in runs[bench]]
        repetitions = max(repetitions, len(times))
        median, unit = duration(statistics.median(times))
        low, _ = duration(min(times), unit)
        high, _ = duration(max(times), unit)
        spread = f" ({low}–{high})" if len(times) > 1 and low != high else ""
        if leaves == "counter":
            counts = {e for _, e in runs[bench] if e is not None}
            if len(counts) != 1:
                fail(f"{bench}: expected one `evaluations` counter value, got {sorted(counts)}")
            leaves = grouped(counts.pop())
        lines.append(f"| {what} | {median} {unit}{spread} | {joint} | {leaves} | {paper} | {aim} |")
    context = data.get("context", {})
    load = context.get("load_avg", [load_average()])
    when = context.get("date", "")[:10]
    lines += [
        "",
        f"Median wall time of {repetitions or repetitions_hint} repetitions (min–max, left out where "
        f"they round to the median), one core; "
        f"{machine_note(context.get('num_cpus', os.cpu_count()), load[0] if load else float('nan'), when)}.",
    ]
    return lines


def run_planner(build, repetitions, out):
    exe = build / "bin" / "vantage_bench_planner"
    if not exe.exists():
        fail(f"{exe} not found (build first, or pass --build)")
    wanted = "|".join(b for b, *_ in PLANNER_ROWS)
    run([exe, f"--benchmark_filter=^({wanted})$", f"--benchmark_repetitions={repetitions}",
         f"--benchmark_out={out}", "--benchmark_out_format=json"])


# ----------------------------------------------------------------------------- dds


def milliseconds(value):
    return f"{value:.3f}" if value < 0.1 else f"{value:.2f}"


def multiple(value):
    return f"{value:.1f}×"


# Rows of the dds table: (what, which run of vantage_bench_dds, its JSON row key, format).
# The runs: eets, sqp (EETS + SQP), per_robot (VANTAGE_TOPIC_LAYOUT=per-robot), secure.
DDS_ROWS = [
    ("observations(k) published → every plan(k) received", "eets", "latency_plans", milliseconds),
    ("of which the planner's own solve (EETS)", "eets", "solve", milliseconds),
    ("floor: round trip of a bare Fast DDS ping-pong between two processes, same profile and QoS",
     "eets", "round_trip", milliseconds),
    ("observations → every plan, in floor round trips (each percentile over the floor's)", "eets",
     "latency_plans_in_round_trips", multiple),
    ("same with EETS + SQP", "sqp", "latency_plans", milliseconds),
    ("of which the planner's own solve (EETS + SQP)", "sqp", "solve", milliseconds),
    ("EETS, per-robot topics, no security", "per_robot", "latency_plans", milliseconds),
    ("EETS, DDS Security (`--secure`: per-robot topics, authenticated, encrypted)", "secure", "latency_plans",
     milliseconds),
    ("of which the planner's own solve (EETS, secured)", "secure", "solve", milliseconds),
]


def dds_table(runs, label, note):
    eets = runs["eets"]
    steps = eets["steps"]
    lines = [
        f"| {label}, {eets['runs']} × {steps} steps [ms] | p50 | p90 | p99 | max |",
        "|---|---|---|---|---|",
    ]
    for what, source, key, form in DDS_ROWS:
        row = runs[source]["rows"].get(key)
        if row is None:
            fail(f"no row {key!r} in the vantage_bench_dds output ({source})")
        lines.append(f"| {what} | " + " | ".join(form(row[p]) for p in ("p50", "p90", "p99", "max")) + " |")
    trips = runs["eets"]["rows"]["round_trip"]["n"] // max(1, eets["runs"])
    lines += ["", f"Steps k = 1 … {steps - 1} of every run; the floor: {trips} round trips after each run, on "
              f"its domain; {note}."]
    return lines


def run_dds(build, scenario, runs, method, out, secure=False, env=None):
    exe = build / "bin" / "vantage_bench_dds"
    if not exe.exists():
        fail(f"{exe} not found (build with DDS, or pass --build)")
    run([exe, "--scenario", scenario, "--runs", runs, "--method", method, "--json", out] +
        (["--secure"] if secure else []), env=env)


# ----------------------------------------------------------------------------- runs

RUN_LABELS = {
    "centralised": "centralised EETS",
    "decentralised": "decentralised EETS",
    "eets+sqp": "centralised EETS + SQP",
    "centralised-secure": "centralised EETS, DDS Security (`--secure`)",
    "decentralised-secure": "decentralised EETS, DDS Security (`--secure`)",
    "centralised-per-robot": "centralised EETS, per-robot topics, no security",
}


def run_label(name):
    return RUN_LABELS.get(name, name)


def scenario_steps(path):
    try:
        match = re.search(r"^steps:\s*(\d+)", (ROOT / path).read_text(encoding="utf-8"), re.M)
    except OSError:
        match = None
    return f" ({match.group(1)} steps)" if match else ""


def runs_table(data, label, note):
    lines = [
        f"| whole `vantage run` of the {label}{scenario_steps(data['scenario'])}, process start included "
        f"| min | median | max |",
        "|---|---|---|---|",
    ]
    for config in data["configurations"]:
        name = run_label(config["name"])
        lines.append(f"| {name} | " + " | ".join(f"{config[k]:.2f} s" for k in ("min", "median", "max")) + " |")
    runs = data["runs"]
    lines += ["", f"{runs} run{'' if runs == 1 else 's'} each; {note}."]
    return lines


# ----------------------------------------------------------------------------- scale

SCALE_MODES = {
    "exact": "centralised, exact",
    "anytime": "centralised, anytime",
    "coordinated": "coordinated",
    "decentralised": "decentralised",
}


def ratio(row, key):
    return f"{row[key]:.3f}" if key in row else "–"


def scale_row_key(row, budget_seconds):
    """The first two cells of a scale row: robots (targets), and the mode with its parameters."""
    mode = SCALE_MODES.get(row["mode"], row["mode"])
    if "rounds" in row:
        rounds = row["rounds"]
        mode += " (the warm pass alone" if rounds == 0 else f" ({rounds} descent round{'' if rounds == 1 else 's'}"
        mode += " per step)"
    if row["mode"] == "anytime":
        mode += f" ({' '.join(duration(budget_seconds))} per plan)"
    return f"{row['robots']} ({row['targets']})", mode


def scale_table(data):
    lines = [
        "| robots (targets) | mode | time per plan | per step over DDS | J at k = 0 / exact | final J / exact | final J |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in data["rows"]:
        who, mode = scale_row_key(row, data["budget_seconds"])
        if "skipped" in row:
            lines.append(f"| {who} | {mode} | {row['skipped']} | | | | |")
            continue
        plan_time = " ".join(duration(row["plan_seconds"]))
        step_time = " ".join(duration(row["step_seconds"]))
        lines.append(f"| {who} | {mode} | {plan_time} | {step_time} | {ratio(row, 'plan_j_relative')} | "
                     f"{ratio(row, 'final_j_relative')} | {row['final_j']:.0f} |")
    lines += [
        "",
        f"Time per plan: `vantage plan` at k = 0, in-process (decentralised: every robot in turn), median of "
        f"{data['plans']}; per step: one lockstep `vantage run` of 80 steps, every process over DDS, from the "
        f"record line of k = 0 to that of k = T (start-up and shutdown left out); J at k = 0 is the plan's, final J "
        f"is min_j λ_min(I_j(T)) of the run, both relative to centralised exact where it runs, and final J also as "
        f"it is; "
        f"{machine_note(data['cores'], data['load_average'], data['date'])}.",
    ]
    return lines


# ----------------------------------------------------------------------------- row check

# How many leading cells of a table's rows name the row (the rest are measurements).
KEY_CELLS = {"planner": 1, "dds": 1, "runs": 1, "scale": 2}


def listed(command):
    """The output of a benchmark's listing mode (it runs nothing), or fail naming it."""
    result = subprocess.run([str(c) for c in command], cwd=ROOT, capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"{' '.join(str(c) for c in command)} exited {result.returncode}: {result.stderr.strip()}")
    return result.stdout


def expected_rows(build):
    """Per table, the key cells of every row the benchmarks produce today, in order, asked from
    the benchmarks themselves without running them (what --check-rows compares with)."""
    problems = []
    benchmarks = set(listed([build / "bin" / "vantage_bench_planner", "--benchmark_list_tests"]).split())
    problems += [f"planner: benchmark {b} is no longer in vantage_bench_planner"
                 for b, *_ in PLANNER_ROWS if b not in benchmarks]
    dds_keys = set(listed([build / "bin" / "vantage_bench_dds", "--list-rows"]).split())
    problems += [f"dds: vantage_bench_dds no longer writes the row {key!r}"
                 for _, _, key, _ in DDS_ROWS if key not in dds_keys]
    scale = json.loads(listed([sys.executable, ROOT / "bench" / "scale_modes.py", "--list-rows"]))
    rows = {
        "planner": [(what,) for _, what, *_ in PLANNER_ROWS],
        "dds": [(what,) for what, *_ in DDS_ROWS],
        "runs": [(run_label(name),) for name in listed([ROOT / "bench" / "dds_run_times.sh", "--list-rows"]).split()],
        "scale": [scale_row_key(row, scale["budget_seconds"]) for row in scale["rows"]],
    }
    return rows, problems


def table_rows(text, name):
    """The key cells of the rows of README block `name` (header and separator left out), and
    whether the block says on how many cores and under what load it was measured."""
    begin, end = f"<!-- bench:{name}:begin -->", f"<!-- bench:{name}:end -->"
    match = re.search(re.escape(begin) + r"\n(.*?)" + re.escape(end), text, re.S)
    if not match:
        return None, False
    lines = [line for line in match.group(1).splitlines() if line.startswith("|")]
    rows = []
    for line in lines[2:]:
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        rows.append(tuple(cells[:KEY_CELLS[name]]))
    block = match.group(1)
    return rows, "cores" in block and "load average" in block


def check_rows(build, readme):
    """Exit 1 naming every difference between the README's tables and the benchmarks' rows."""
    try:
        text = readme.read_text(encoding="utf-8")
    except OSError as e:
        fail(f"cannot read {readme}: {e.strerror}")
    expected, problems = expected_rows(build)
    for name, rows in expected.items():
        found, noted = table_rows(text, name)
        if found is None:
            problems.append(f"{name}: {readme} has no '<!-- bench:{name}:begin -->' … ':end -->' block")
            continue
        if not noted:
            problems.append(f"{name}: the table does not say on how many cores and at what load average it was "
                            f"measured")
        stale = [f"{name}: the README keeps a row the benchmarks no longer produce: {' | '.join(r)}"
                 for r in found if r not in rows]
        stale += [f"{name}: the README lacks the row {' | '.join(r)}" for r in rows if r not in found]
        if not stale and found != rows:
            stale.append(f"{name}: the README's rows are in another order (or repeated) than the benchmarks'")
        problems += stale
    for problem in problems:
        print(f"make_tables.py --check-rows: {problem}", file=sys.stderr)
    if problems:
        sys.exit(f"make_tables.py --check-rows: {readme} does not match the benchmarks' rows; regenerate "
                 f"the tables (bench/make_tables.py, or --only TABLE)")
    print(f"make_tables.py --check-rows: every table of {readme} has the benchmarks' rows "
          f"({', '.join(f'{name} {len(rows)}' for name, rows in expected.items())})")


# ----------------------------------------------------------------------------- README


def replace_block(text, name, lines):
    begin, end = f"<!-- bench:{name}:begin -->", f"<!-- bench:{name}:end -->"
    pattern = re.compile(re.escape(begin) + r"\n.*?" + re.escape(end), re.S)
    if not pattern.search(text):
        fail(f"README has no '{begin}' ... '{end}' block")
    return pattern.sub(lambda _: begin + "\n" + "\n".join(lines) + "\n" + end, text, count=1)


def scenario_label(path):
    return f"{Path(path).stem} scenario"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", type=Path, default=ROOT / "build", help="build directory (default: build)")
    parser.add_argument("--readme", type=Path, default=ROOT / "README.md", help="file to rewrite (default: README.md)")
    parser.add_argument("--only", default="planner,dds,runs,scale",
                        help="comma-separated tables: planner, dds, runs, scale")
    parser.add_argument("--from", dest="source", type=Path,
                        help="read planner.json, dds-eets.json, dds-eets+sqp.json, dds-eets-per-robot.json, "
                             "dds-eets-secure.json, runs.json, scale.json from this directory instead of running "
                             "the benchmarks")
    parser.add_argument("--json-dir", type=Path, help="keep the benchmarks' raw JSON in this directory")
    parser.add_argument("--repetitions", type=int, default=5, help="planner benchmark repetitions (default 5)")
    parser.add_argument("--dds-runs", type=int, default=5, help="runs of each DDS benchmark (default 5, at most 16)")
    parser.add_argument("--scenario", default="scenarios/default.yaml", help="scenario of the DDS benchmarks")
    parser.add_argument("--dry-run", action="store_true", help="print the tables instead of rewriting the README")
    parser.add_argument("--check-rows", action="store_true",
                        help="run nothing: check that every README table has exactly the rows the benchmarks "
                             "produce today (each asked for its row set) and says its machine and load; exit 1 "
                             "naming each difference")
    args = parser.parse_args()
    if args.check_rows:
        check_rows(args.build.resolve(), args.readme)
        return

    tables = [t.strip() for t in args.only.split(",") if t.strip()]
    unknown = set(tables) - {"planner", "dds", "runs", "scale"}
    if unknown:
        fail(f"--only: unknown table(s) {', '.join(sorted(unknown))}; expected planner, dds, runs, scale")
    if not 1 <= args.dds_runs <= 16:
        fail(f"--dds-runs must be 1..16 (DDS domains 200..215), got {args.dds_runs}")
    if args.repetitions < 1:
        fail(f"--repetitions must be >= 1, got {args.repetitions}")
    build = args.build.resolve()

    with tempfile.TemporaryDirectory(prefix="vantage-bench-") as tmp:
        raw = Path(args.source or args.json_dir or tmp).resolve()
        raw.mkdir(parents=True, exist_ok=True)
        files = {"planner": raw / "planner.json", "eets": raw / "dds-eets.json",
                 "sqp": raw / "dds-eets+sqp.json", "per_robot": raw / "dds-eets-per-robot.json",
                 "secure": raw / "dds-eets-secure.json", "runs": raw / "runs.json", "scale": raw / "scale.json",
                 "notes": raw / "notes.json"}
        # Where and when each DDS table was measured (its JSON does not say): measured now,
        # or saved by the run that wrote the JSON (--from).
        notes = read_json(files["notes"]) if args.source and files["notes"].exists() else {}

        def note_for(table):
            if not args.source:
                notes[table] = machine_note(os.cpu_count(), load_average(), time.strftime("%Y-%m-%d"))
            return notes.get(table, "machine and load not recorded")

        if not args.source:
            notes["scenario"] = args.scenario
        label = scenario_label(notes.get("scenario", args.scenario))
        blocks = {}
        if "planner" in tables:
            if not args.source:
                run_planner(build, args.repetitions, files["planner"])
            blocks["planner"] = planner_table(read_json(files["planner"]), args.repetitions)
        if "dds" in tables:
            note = note_for("dds")
            if not args.source:
                run_dds(build, args.scenario, args.dds_runs, "eets", files["eets"])
                run_dds(build, args.scenario, args.dds_runs, "eets+sqp", files["sqp"])
                run_dds(build, args.scenario, args.dds_runs, "eets", files["per_robot"],
                        env={"VANTAGE_TOPIC_LAYOUT": "per-robot"})
                run_dds(build, args.scenario, args.dds_runs, "eets", files["secure"], secure=True)
            blocks["dds"] = dds_table({k: read_json(files[k]) for k in ("eets", "sqp", "per_robot", "secure")},
                                      label, note)
        if "runs" in tables:
            note = note_for("runs")
            if not args.source:
                run([ROOT / "bench" / "dds_run_times.sh", "--json", files["runs"], build / "bin", args.dds_runs],
                    env={"SCENARIO": args.scenario})
            data = read_json(files["runs"])
            blocks["runs"] = runs_table(data, scenario_label(data["scenario"]), note)
        if "scale" in tables:
            if not args.source:
                run([sys.executable, ROOT / "bench" / "scale_modes.py", "--json", files["scale"], "--bin", build / "bin"])
            data = read_json(files["scale"])
            blocks["scale"] = scale_table(data)
        if not args.source:
            files["notes"].write_text(json.dumps(notes) + "\n", encoding="utf-8")

    if args.dry_run:
        for name, lines in blocks.items():
            print(f"<!-- bench:{name} -->\n" + "\n".join(lines) + "\n")
        return
    try:
        text = args.readme.read_text(encoding="utf-8")
    except OSError as e:
        fail(f"cannot read {args.readme}: {e.strerror}")
    for name, lines in blocks.items():
        text = replace_block(text, name, lines)
    args.readme.write_text(text, encoding="utf-8")
    print(f"make_tables.py: rewrote the {', '.join(blocks)} table(s) of {args.readme}", file=sys.stderr)


if __name__ == "__main__":
    main()
