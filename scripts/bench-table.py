#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Runs one benchmark per budget of ARCHITECTURE section 8, each in a process of its
own, and prints the Markdown table `work | budget | measured | peak RSS |
verdict`, then the load the machine was under while they ran.

    BUILD_DIR=build-bench bash scripts/build.sh     # Release build with the benchmarks
    /usr/bin/python3 scripts/bench-table.py --build-dir build-bench [--repetitions 3] [--cycles] [--json out.json]

Time is the wall time, best of --repetitions runs (the least disturbed; the
median is shown too), then the CPU time of all the process's threads per run
(the benchmarks measure process CPU time), which other processes' load
inflates far less. As it sums the threads, it is about the wall time an idle
machine would give for serial work and up to twice that for work spread
over both cores, so CPU time within a budget means the wall time would be
too on an idle machine. The verdict goes by the wall time. Peak RSS is the process's ru_maxrss, so it includes what the
benchmark sets up untimed (e.g. the paper under a pencil pass). The watering
row reads a benchmark named like BM_Watering52 from any pencilvox_bench*
binary once one exists. The Cycles row is opt-in (--cycles: it draws the
pumpkin, then renders 800 x 600 at 8 samples through `pencilvox render`,
a few minutes of both cores). Exit status 0 when every figure measured is
within its budget, 1 otherwise.
"""
import argparse
import glob
import json
import os
import re
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import ROOT, find_benchmark, machine_line, run_benchmark, run_measured  # noqa: E402

CYCLES_SAMPLES = 8  # the batch render's default

# work, budget text, how to measure, limits (seconds, MiB); ARCHITECTURE section 8.
ROWS = [
    {"work": "paper `table1-1`, 2048 x 1536 x 6", "budget": "<= 1.5 s, peak RSS <= 1 GB",
     "bench": r"^BM_PaperPreset/table1_1\b", "time": 1.5, "rss": 1024},
    {"work": "export of that paper to .vdb, all grids, compressed", "budget": "<= 2 s",
     "bench": r"^BM_ExportTable1\b", "time": 2.0},
    {"work": "ODA, R = 8, on 2480 x 1536 against scipy grey_closing, same input, same run",
     "budget": ">= 10x faster", "oda": True},
    {"work": "pencil pass: the pumpkin, 1,112 strokes of width 8 on 2480 x 1536 x 10",
     "budget": "<= 2 s, peak RSS <= 2 GB", "bench": r"^BM_PumpkinPencilPass\b", "time": 2.0, "rss": 2048},
    {"work": "52 watering strokes of width 30, kernel 60", "budget": "<= 1 s",
     "bench": r"Watering52", "time": 1.0},
    {"work": "one stroke applied and re-exported on a 1024 x 1024 sheet", "budget": "<= 50 ms",
     "bench": r"^BM_OneStrokeAndExport1024\b", "time": 0.050},
    {"work": "the same on the A4 sheet, 5250 x 7425 at 0.04 mm (ratio to 1024 x 1024 in the same run: "
             "the benchmark's `ratio`, <= 1.3)", "budget": "<= 50 ms",
     "bench": r"^BM_OneStrokeAndExportA4\b", "time": 0.050},
    {"work": "native preview 800 x 600 of the pumpkin", "budget": "<= 0.3 s",
     "bench": r"^BM_PumpkinPreview800x600\b", "time": 0.3},
    {"work": "Cycles 800 x 600 of the pumpkin, %d samples" % CYCLES_SAMPLES, "budget": "<= 120 s",
     "cycles": True, "time": 120.0},
]


def fmt_time(seconds):
    if seconds >= 10:
        return "%.0f s" % seconds
    if seconds >= 1:
        return "%.2f s" % seconds
    return "%.0f ms" % (seconds * 1000) if seconds >= 0.1 else "%.1f ms" % (seconds * 1000)


def fmt_rss(mib):
    return "%.0f MiB" % mib if mib < 1024 else "%.2f GiB" % (mib / 1024)


def verdict(row, best, rss):
    over = []
    if "time" in row and best > row["time"]:
        over.append("time")
    if "rss" in row and rss > row["rss"]:
        over.append("RSS")
    return "ok" if not over else "**over** (" + ", ".join(over) + ")"


def measure_benchmark(row, binaries, repetitions):
    binary, name = find_benchmark(binaries, row["bench"])
    if binary is None:
        return {"measured": "not benchmarked yet (no benchmark matching `%s`)" % row["bench"], "rss": "",
                "verdict": "-", "ok": True}
    r = run_benchmark(binary, name, repetitions)
    if r["returncode"] != 0 or not r["times_s"]:
        sys.stderr.write(r["output"])
        return {"measured": "failed (exit %d)" % r["returncode"], "rss": "", "verdict": "**failed**", "ok": False}
    best, median = min(r["times_s"]), statistics.median(r["times_s"])
    cpu = min(r["cpu_times_s"])
    measured = fmt_time(best)
    if len(r["times_s"]) > 1:
        measured += " (best of %d, median %s)" % (len(r["times_s"]), fmt_time(median))
    measured += "; CPU %s" % fmt_time(cpu)
    v = verdict(row, best, r["peak_rss_mib"])
    if v != "ok" and "time" in row and best > row["time"] and cpu <= row["time"] and \
            ("rss" not in row or r["peak_rss_mib"] <= row["rss"]):
        v = "**over** on wall time only; CPU time within (load?)"
    return {"measured": measured, "rss": fmt_rss(r["peak_rss_mib"]), "verdict": v, "ok": v == "ok",
            "best_s": best, "median_s": median, "cpu_s": cpu, "peak_rss_mib": r["peak_rss_mib"], "benchmark": name,
            "binary": os.path.basename(binary), "others_cores": r["others_cores"], "wall_s": r["wall_s"]}


def measure_oda(module_dir):
    env = dict(os.environ, PENCILVOX_MODULE_DIR=module_dir)
    r = run_measured(["/usr/bin/python3", os.path.join(ROOT, "native/bench/oda_vs_scipy.py"), "--json"], env=env)
    try:
        data = json.loads(r["output"].strip().splitlines()[-1])
    except (ValueError, IndexError):
        sys.stderr.write(r["output"])
        return {"measured": "failed (exit %d)" % r["returncode"], "rss": "", "verdict": "**failed**", "ok": False}
    ok = data["speedup"] >= 10
    return {"measured": "%.1fx (%s against %s)" % (data["speedup"], fmt_time(data["pencilvox_s"]),
                                                  fmt_time(data["scipy_s"])),
            "rss": fmt_rss(r["peak_rss_mib"]) + " (with scipy)", "verdict": "ok" if ok else "**over**", "ok": ok,
            "speedup": data["speedup"], "pencilvox_s": data["pencilvox_s"], "scipy_s": data["scipy_s"],
            "peak_rss_mib": r["peak_rss_mib"], "others_cores": r["others_cores"], "wall_s": r["wall_s"]}


def measure_cycles(build_dir):
    cli = os.path.join(build_dir, "native/cli/pencilvox")
    with tempfile.TemporaryDirectory(prefix="pencilvox-bench-") as tmp:
        doc = os.path.join(ROOT, "examples/pumpkin/pumpkin.json")
        vdb, png = os.path.join(tmp, "pumpkin.vdb"), os.path.join(tmp, "pumpkin.png")
        drawn = run_measured([cli, "--quiet", "draw", doc, "-o", vdb])
        if drawn["returncode"] != 0:
            sys.stderr.write(drawn["output"])
            return {"measured": "failed to draw the pumpkin", "rss": "", "verdict": "**failed**", "ok": False}
        r = run_measured([cli, "--quiet", "render", vdb, "-o", png, "--preset", "scan", "--resolution", "800x600",
                          "--samples", str(CYCLES_SAMPLES)])
    if r["returncode"] != 0:
        sys.stderr.write(r["output"])
        return {"measured": "failed (exit %d)" % r["returncode"], "rss": "", "verdict": "**failed**", "ok": False}
    row = ROWS[-1]
    v = verdict(row, r["wall_s"], r["peak_rss_mib"])
    if v != "ok" and r["cpu_s"] <= row["time"]:
        v = "**over** on wall time only; CPU time within (load?)"
    return {"measured": fmt_time(r["wall_s"]) + "; CPU %s (the whole `pencilvox render`, Blender's start included)"
            % fmt_time(r["cpu_s"]),
            "rss": fmt_rss(r["peak_rss_mib"]) + " (Blender)", "verdict": v, "ok": v == "ok",
            "best_s": r["wall_s"], "cpu_s": r["cpu_s"], "peak_rss_mib": r["peak_rss_mib"],
            "others_cores": r["others_cores"],
            "wall_s": r["wall_s"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", default=os.environ.get("BUILD_DIR", "build"),
                    help="Release build with the benchmarks (default $BUILD_DIR or build)")
    ap.add_argument("--repetitions", type=int, default=3, help="runs of each benchmark; the best counts (default 3)")
    ap.add_argument("--cycles", action="store_true", help="also time the Cycles render (minutes)")
    ap.add_argument("--json", help="also write every figure to this JSON file")
    ap.add_argument("--only", help="only the rows whose work matches this regex (e.g. Cycles)")
    args = ap.parse_args()
    build_dir = os.path.abspath(os.path.join(ROOT, args.build_dir))
    binaries = sorted(glob.glob(os.path.join(build_dir, "native/bench/pencilvox_bench*")))
    binaries = [b for b in binaries if os.access(b, os.X_OK) and os.path.isfile(b)]
    if not binaries:
        sys.exit("bench-table.py: no benchmarks in %s/native/bench; build them first: "
                 "BUILD_DIR=%s bash scripts/build.sh" % (build_dir, args.build_dir))
    start_line = machine_line()
    results = []
    for row in ROWS:
        if args.only and not re.search(args.only, row["work"], re.I):
            continue
        sys.stderr.write("bench-table.py: %s ...\n" % row["work"])
        if row.get("oda"):
            res = measure_oda(os.path.join(build_dir, "native/python"))
        elif row.get("cycles"):
            res = measure_cycles(build_dir) if args.cycles else {
                "measured": "not run (`--cycles`)", "rss": "", "verdict": "-", "ok": True}
        else:
            res = measure_benchmark(row, binaries, args.repetitions)
        results.append(dict(row, **res))
    end_line = machine_line()

    print("| work | budget | measured | peak RSS | verdict |")
    print("|---|---|---|---|---|")
    for r in results:
        work = r["work"]
        if r.get("benchmark"):
            work += " (`%s %s`)" % (r["binary"], re.sub(r"/(real_time|process_time|iterations:\d+)", "",
                                                         r["benchmark"]))
        elif r.get("oda"):
            work += " (`oda_vs_scipy.py`)"
        elif r.get("cycles") and "wall_s" in r:
            work += " (`pencilvox render --preset scan`)"
        print("| %s | %s | %s | %s | %s |" % (work, r["budget"], r["measured"], r["rss"], r["verdict"]))
    print()
    print("Before: %s." % start_line)
    print("After: %s." % end_line)
    loads = ["%s %.1f" % (r["work"].split(",")[0].split(":")[0], r["others_cores"]) for r in results
             if "others_cores" in r]
    if loads:
        print("Cores kept busy by other processes while each ran (mean over its run, of %d): %s." %
              (os.cpu_count(), "; ".join(loads)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"before": start_line, "after": end_line, "rows": results}, f, indent=1)
    return 0 if all(r["ok"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
