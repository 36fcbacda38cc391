#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scaling runs: time and peak RSS of paper generation and of a pencil pass
against sheet area, and of a pencil pass against stroke count
(native/bench/bench_scaling.cpp). Each size runs in a process of its own, so
each peak RSS is its own. The `memory` series draws hatched documents
(scripts/hatch_document.py) with `pencilvox draw` and prints the memory
guard's estimate beside the measured peak and their ratio (the estimate's
budget: within 25 %), and the peak per drawn megapixel. The `a4` series
(only when named) draws issue 13's A4 document and a blank A4 sheet: their
peaks, times and file sizes (budgets: 8 GiB, 5 minutes, 3 GiB; blank 1 GiB).
The `a4-scan` series (only when named; about an hour) renders that drawing
as a 300-dpi Cycles scan (2480 x 3508) in --blender: its time and Blender's
peak (budget: 16 GiB). Writes the figures to docs/scaling.json, the plot
to docs/scaling.png, and prints them as a Markdown table. Times are wall
times and CPU times of all threads (less inflated by other processes' load).

    BUILD_DIR=build-bench bash scripts/build.sh
    /usr/bin/python3 scripts/bench-scaling.py --build-dir build-bench
    /usr/bin/python3 scripts/bench-scaling.py --build-dir build-bench --series a4
    /usr/bin/python3 scripts/bench-scaling.py --replot          # only redraw docs/scaling.png from the JSON

Needs python3-matplotlib (scripts/setup-debian.sh).
"""
import argparse
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import ROOT, list_benchmarks, machine_line, run_benchmark  # noqa: E402

SERIES = {
    "paper": ("BM_ScalePaper", "paper table1-1, W x 3W/4 x 6"),
    "hatch": ("BM_ScaleHatch", "pencil pass hatching the whole sheet (width 8, every 12 rows)"),
    "strokes": ("BM_ScaleStrokes", "pencil pass, N random strokes of width 8 on 2048 x 1536 x 6"),
    "memory": (None, "pencilvox draw of hatched documents (40 % of the sheet): estimated against measured peak"),
    "a4": (None, "issue 13's A4 drawing (5250 x 7425 at 0.04 mm, 20,000 width-8 strokes over 40 %) and a blank A4"),
    "a4-scan": (None, "the A4 drawing rendered by Cycles as a 300-dpi scan (2480 x 3508, the render defaults)"),
}

# Hatched documents cover this share of their sheet (hatch_document's coverage).
COVERAGE = 0.4

# (width, height, strokes, patches) of the memory series.
MEMORY_RUNS = [(512, 384, 0, 1), (512, 384, 200, 4), (512, 384, 800, 4), (1024, 768, 250, 8), (1024, 768, 2000, 8),
               (1536, 1024, 3000, 4), (2048, 1536, 0, 1), (2048, 1536, 500, 16), (2048, 1536, 4000, 16)]


def run_memory(cli):
    """Each run of MEMORY_RUNS in a process of its own: its peak RSS and the
    estimate the draw report gives (what the process held at the start plus
    what the job adds)."""
    import tempfile
    from hatch_document import hatch_document
    from bench_common import run_measured
    points = []
    with tempfile.TemporaryDirectory() as tmp:
        doc, out, rep = (os.path.join(tmp, n) for n in ("doc.json", "x.vdb", "r.json"))
        for w, h, n, p in MEMORY_RUNS:
            sys.stderr.write("bench-scaling.py: memory %dx%d, %d strokes ...\n" % (w, h, n))
            with open(doc, "w") as f:
                json.dump(hatch_document(w, h, n, p, COVERAGE), f)
            r = run_measured([cli, "-q", "--max-memory", "1000", "draw", doc, "-o", out, "--report", rep])
            if r["returncode"] != 0:
                sys.exit("bench-scaling.py: %s" % r["output"])
            with open(rep) as f:
                report = json.load(f)
            e = report["memory_estimate"]
            est = (report["process_bytes"] + e["job_bytes"]) / 2.0 ** 20
            points.append({"arg": w, "size": [w, h], "megapixels": w * h / 1e6, "strokes": n, "time_s": r["wall_s"],
                           "cpu_s": r["cpu_s"], "peak_rss_mib": r["peak_rss_mib"], "estimate_mib": est,
                           "ratio": est / r["peak_rss_mib"], "size_z": report["after"]["size"][2],
                           "estimated_size_z": e["size_z"], "others_cores": r["others_cores"],
                           "drawn_megapixels": COVERAGE * w * h / 1e6 if n else 0.0})
    return points


def run_a4_scan(cli, blender):
    """The A4 drawing, drawn, then `pencilvox render`ed at 2480 x 3508 (300
    dpi) with the scan preset and the render defaults, in the Blender given:
    the render's wall and CPU time and the peak RSS of Blender (the largest
    process `pencilvox render` waited for). About an hour of both cores."""
    import tempfile
    from hatch_document import hatch_document
    from bench_common import run_measured
    with tempfile.TemporaryDirectory(dir=ROOT) as tmp:  # the file is GBs: not on a small /tmp
        doc, out, png = (os.path.join(tmp, n) for n in ("a4.json", "a4.vdb", "scan.png"))
        with open(doc, "w") as f:
            json.dump(hatch_document(5250, 7425, 20000, 80, COVERAGE, voxel_size_mm=0.04), f)
        sys.stderr.write("bench-scaling.py: A4, drawing ...\n")
        r = run_measured([cli, "-q", "draw", doc, "-o", out])
        if r["returncode"] != 0:
            sys.exit("bench-scaling.py: %s" % r["output"])
        sys.stderr.write("bench-scaling.py: A4, Cycles scan at 2480 x 3508 in %s ...\n" % blender)
        r = run_measured([cli, "render", out, "-o", png, "--preset", "scan", "--resolution", "2480x3508",
                          "--blender", blender])
        if r["returncode"] != 0:
            sys.exit("bench-scaling.py: %s" % r["output"][-2000:])
        settings = [l for l in r["output"].splitlines() if l.startswith("pencilvox-render: rendering")]
    return [{"arg": 2480, "size": [2480, 3508], "strokes": 20000, "time_s": r["wall_s"], "cpu_s": r["cpu_s"],
             "peak_rss_mib": r["peak_rss_mib"], "others_cores": r["others_cores"], "blender": blender,
             "settings": settings[0] if settings else ""}]


def run_a4(cli):
    """The A4 drawing of issue 13 and the same sheet blank, each drawn and
    written in a process of its own: peak RSS, times, the file's size, and
    the peak per drawn megapixel (what the drawing adds to the blank sheet,
    per megapixel of the sheet it covers)."""
    import tempfile
    from hatch_document import hatch_document
    from bench_common import run_measured
    points = []
    with tempfile.TemporaryDirectory(dir=ROOT) as tmp:  # the file is GBs: not on a small /tmp
        doc, out = os.path.join(tmp, "a4.json"), os.path.join(tmp, "a4.vdb")
        for strokes in (0, 20000):
            sys.stderr.write("bench-scaling.py: A4, %d strokes ...\n" % strokes)
            with open(doc, "w") as f:
                json.dump(hatch_document(5250, 7425, strokes, 80 if strokes else 1, COVERAGE, voxel_size_mm=0.04), f)
            r = run_measured([cli, "-q", "draw", doc, "-o", out])
            if r["returncode"] != 0:
                sys.exit("bench-scaling.py: %s" % r["output"])
            points.append({"arg": strokes, "size": [5250, 7425], "megapixels": 5250 * 7425 / 1e6, "strokes": strokes,
                           "drawn_megapixels": COVERAGE * 5250 * 7425 / 1e6 if strokes else 0.0,
                           "time_s": r["wall_s"], "cpu_s": r["cpu_s"], "peak_rss_mib": r["peak_rss_mib"],
                           "file_mib": os.path.getsize(out) / 2.0 ** 20, "others_cores": r["others_cores"]})
    blank = points[0]["peak_rss_mib"]
    for p in points[1:]:
        p["peak_per_drawn_mp_mib"] = (p["peak_rss_mib"] - blank) / p["drawn_megapixels"]
    return points


def run_all(binary, series, blender):
    names = list_benchmarks(binary)
    data = {"machine_before": machine_line(), "series": {}}
    for key in series:
        family, _ = SERIES[key]
        if family is None:
            cli = os.path.join(os.path.dirname(os.path.dirname(binary)), "cli", "pencilvox")
            data["series"][key] = (run_memory(cli) if key == "memory" else run_a4_scan(cli, blender)
                                   if key == "a4-scan" else run_a4(cli))
            continue
        points = []
        for name in names:
            m = re.match(re.escape(family) + r"/(\d+)\b", name)
            if not m:
                continue
            sys.stderr.write("bench-scaling.py: %s ...\n" % name)
            r = run_benchmark(binary, name)
            if r["returncode"] != 0 or not r["runs"]:
                sys.stderr.write(r["output"])
                sys.exit("bench-scaling.py: %s failed" % name)
            run = r["runs"][0]
            points.append({"arg": int(m.group(1)), "megapixels": run["megapixels"], "strokes": run["strokes"],
                           "time_s": r["times_s"][0], "cpu_s": r["cpu_times_s"][0],
                           "peak_rss_mib": r["peak_rss_mib"],
                           "others_cores": r["others_cores"]})
        data["series"][key] = points
    data["machine_after"] = machine_line()
    return data


def print_table(data):
    for key, points in data["series"].items():
        print("%s:\n" % SERIES[key][1])
        if key == "memory":
            print("| sheet | strokes | canvas height (estimated) | measured peak | estimate | ratio |")
            print("|---|---|---|---|---|---|")
            for p in points:
                print("| %d x %d | %d | %d (%d) | %.0f MiB | %.0f MiB | %.2f |" % (
                    p["size"][0], p["size"][1], p["strokes"], p["size_z"], p["estimated_size_z"],
                    p["peak_rss_mib"], p["estimate_mib"], p["ratio"]))
            per = per_drawn_megapixel(points)
            if per is not None:
                print("\nPeak per drawn megapixel (fit of peak against drawn area, sheet area held): %.0f MiB" % per)
            print()
            continue
        if key == "a4-scan":
            print("| Cycles scan | wall time | CPU time | peak RSS | budget |")
            print("|---|---|---|---|---|")
            for p in points:
                print("| %d x %d, %s | %.0f s | %.0f s | %.2f GiB | peak <= 16 GiB: %s |" % (
                    p["size"][0], p["size"][1], p["settings"].split("rendering ")[-1], p["time_s"], p["cpu_s"],
                    p["peak_rss_mib"] / 1024, "met" if p["peak_rss_mib"] <= 16 * 1024 else "missed"))
            print()
            continue
        if key == "a4":
            print("| A4 sheet | wall time | CPU time | peak RSS | file | peak per drawn megapixel |")
            print("|---|---|---|---|---|---|")
            for p in points:
                per = "%.0f MiB" % p["peak_per_drawn_mp_mib"] if "peak_per_drawn_mp_mib" in p else "-"
                print("| %s | %.0f s | %.0f s | %.2f GiB | %.2f GiB | %s |" % (
                    "%d strokes" % p["strokes"] if p["strokes"] else "blank", p["time_s"], p["cpu_s"],
                    p["peak_rss_mib"] / 1024, p["file_mib"] / 1024, per))
            print()
            continue
        x_name = "strokes" if key == "strokes" else "sheet"
        print("| %s | megapixels | strokes | wall time | CPU time | peak RSS | other load (cores) |" % x_name)
        print("|---|---|---|---|---|---|---|")
        for p in points:
            x = "%d" % p["strokes"] if key == "strokes" else "%d x %d" % (p["arg"], p["arg"] * 3 // 4)
            cpu = "%.2f s" % p["cpu_s"] if "cpu_s" in p else "-"
            print("| %s | %.2f | %d | %.2f s | %s | %.0f MiB | %.1f |" % (
                x, p["megapixels"], p["strokes"], p["time_s"], cpu, p["peak_rss_mib"], p["others_cores"]))
        print()
    print("Before: %s. After: %s." % (data["machine_before"], data["machine_after"]))


def per_drawn_megapixel(points):
    """What a drawn megapixel adds to the peak: for each hatched run, its
    peak less the blank run's of the same sheet, over its drawn area; the
    mean over those runs (None without a blank run to compare with)."""
    blank = {tuple(p["size"]): p["peak_rss_mib"] for p in points if not p["strokes"]}
    per = [(p["peak_rss_mib"] - blank[tuple(p["size"])]) / p["drawn_megapixels"]
           for p in points if p["strokes"] and tuple(p["size"]) in blank]
    return sum(per) / len(per) if per else None


def plot(data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex="col")
    area = [("paper", "paper table1-1 (depth 6)", "tab:blue"),
            ("hatch", "pencil pass hatching the sheet", "tab:red")]
    for key, label, color in area:
        pts = data["series"].get(key, [])
        if not pts:
            continue
        x = [p["megapixels"] for p in pts]
        axes[0][0].plot(x, [p["time_s"] for p in pts], "o-", color=color, label=label + ", wall")
        if all("cpu_s" in p for p in pts):
            axes[0][0].plot(x, [p["cpu_s"] for p in pts], "s--", color=color, alpha=0.7, label=label + ", CPU")
        axes[1][0].plot(x, [p["peak_rss_mib"] for p in pts], "o-", color=color, label=label)
    pts = [p for key in ("memory", "a4") for p in data["series"].get(key, []) if p["strokes"]]
    if pts:
        per = per_drawn_megapixel(data["series"].get("memory", []))
        axes[1][0].plot([p["megapixels"] for p in pts], [p["peak_rss_mib"] for p in pts], "^", color="tab:green",
                        label="pencilvox draw, 40 %% hatched%s" % (
                            ", %.0f MiB per drawn megapixel" % per if per is not None else ""))
    pts = data["series"].get("strokes", [])
    if pts:
        x = [p["strokes"] for p in pts]
        axes[0][1].plot(x, [p["time_s"] for p in pts], "o-", color="tab:red", label="pencil pass, wall")
        if all("cpu_s" in p for p in pts):
            axes[0][1].plot(x, [p["cpu_s"] for p in pts], "s--", color="tab:red", alpha=0.7,
                            label="pencil pass, CPU (all threads)")
        axes[1][1].plot(x, [p["peak_rss_mib"] for p in pts], "o-", color="tab:red", label="pencil pass (paper included)")
    axes[0][0].set_title("against sheet area (W x 3W/4)")
    axes[0][1].set_title("against stroke count (2048 x 1536 x 6, width 8)")
    axes[0][0].set_ylabel("time (s)")
    axes[1][0].set_ylabel("peak RSS (MiB)")
    axes[1][0].set_xlabel("sheet area (megapixels)")
    axes[1][1].set_xlabel("strokes")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.set_ylim(bottom=0)
        ax.set_xlim(left=0)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="upper left" if ax is not axes[1][1] else "lower right")
    others = [p["others_cores"] for pts in data["series"].values() for p in pts]
    load = " (other processes kept %.1f of %d cores busy on average)" % (
        sum(others) / len(others), os.cpu_count()) if others else ""
    fig.suptitle("Pencilvox scaling, one process per point%s" % load, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", default=os.environ.get("BUILD_DIR", "build"))
    ap.add_argument("--json", default=os.path.join(ROOT, "docs/scaling.json"))
    ap.add_argument("--png", default=os.path.join(ROOT, "docs/scaling.png"))
    ap.add_argument("--series", nargs="+", choices=sorted(SERIES), default=["paper", "hatch", "strokes", "memory"],
                    help="a4 (the A4 drawing, ~5 min and ~4 GiB) and a4-scan (it rendered at 300 dpi, about an "
                         "hour and ~14 GiB) run only when named")
    ap.add_argument("--blender", default=os.path.join(ROOT, ".venvs", "bpy-4.5", "bin", "python"),
                    help="the Blender of the a4-scan series (default: the bpy 4.5 environment)")
    ap.add_argument("--replot", action="store_true", help="do not run; plot the JSON again")
    args = ap.parse_args()
    if args.replot:
        with open(args.json) as f:
            data = json.load(f)
    else:
        binary = os.path.join(ROOT, args.build_dir, "native/bench/pencilvox_bench_scaling")
        if not os.path.exists(binary):
            sys.exit("bench-scaling.py: no %s; build first: BUILD_DIR=%s bash scripts/build.sh" % (binary, args.build_dir))
        data = run_all(binary, args.series, args.blender)
        # The series not run this time keep their last figures.
        if os.path.exists(args.json):
            with open(args.json) as f:
                kept = json.load(f).get("series", {})
            data["series"] = {**{k: v for k, v in kept.items() if k not in data["series"]}, **data["series"]}
        with open(args.json, "w") as f:
            json.dump(data, f, indent=1)
    print_table(data)
    plot(data, args.png)
    print("\nwrote %s and %s" % (os.path.relpath(args.json, ROOT), os.path.relpath(args.png, ROOT)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
