#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Prints the lean-file figures of ARCHITECTURE 8 for the pumpkin: the canvas
file's size, `pencilvox draw` as a whole process and `pencilvox preview`
(800 x 496) as a new process, wall and CPU (user + sys) seconds, best of N.

    /usr/bin/python3 scripts/bench-files.py [--cli build/native/cli/pencilvox] [--runs 3]

CPU seconds are printed beside wall seconds because a loaded machine
stretches wall time; the budgets are wall time on an idle 2-core machine.
"""
import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def timed(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    subprocess.run([str(c) for c in cmd], check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=str(ROOT / "build" / "native" / "cli" / "pencilvox"))
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        doc = tmp / "pumpkin.json"
        subprocess.run([sys.executable, ROOT / "examples" / "pumpkin" / "make_pumpkin.py", "-o", doc,
                        "--watered", tmp / "watered.json"], check=True, stdout=subprocess.DEVNULL)
        vdb, png = tmp / "pumpkin.vdb", tmp / "preview.png"
        draw = min(timed([args.cli, "-q", "draw", doc, "-o", vdb]) for _ in range(args.runs))
        preview = min(timed([args.cli, "-q", "preview", vdb, "-o", png, "--size", "800x496"])
                      for _ in range(args.runs))
        print("pumpkin file          %.1f MB (budget 80)" % (os.path.getsize(vdb) / 1e6))
        print("draw, whole process   %.2f s wall, %.2f s CPU (budget 4 s wall)" % draw)
        print("preview, new process  %.2f s wall, %.2f s CPU (budget 1.5 s wall)" % preview)
        print("load average          %.1f" % os.getloadavg()[0])


if __name__ == "__main__":
    main()
