#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Budget (ARCHITECTURE 8): ODA with R = 8 on a 2480 x 1536 height field at least
10x faster than scipy.ndimage.grey_closing on the same field, in the same run.

    PENCILVOX_MODULE_DIR=build/native/python /usr/bin/python3 native/bench/oda_vs_scipy.py [--json]

With --json the one line printed is a JSON object (scripts/bench-table.py).
"""
import json
import os
import sys
import time

sys.path.insert(0, os.environ.get("PENCILVOX_MODULE_DIR", os.path.join(os.path.dirname(__file__), "../../build/native/python")))
import numpy as np  # noqa: E402
from scipy import ndimage  # noqa: E402

import _pencilvox as pv  # noqa: E402


def best_of(n, f):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    radius = 8.0
    canvas = pv.paper("table1-1", size=(2480, 1536), seed=1)
    heights = canvas.height.astype(np.float64)
    r = int(radius)
    dy, dx = np.mgrid[-r:r + 1, -r:r + 1]
    d2 = dx * dx + dy * dy
    footprint = d2 <= radius * radius
    structure = np.where(footprint, np.sqrt(np.maximum(radius * radius - d2, 0.0)), 0.0)
    t_scipy, closed = best_of(2, lambda: ndimage.grey_closing(heights, footprint=footprint, structure=structure))
    t_ours, oda = best_of(5, lambda: pv.oda(canvas, radius))
    m = 2 * r
    assert np.allclose(oda[m:-m, m:-m], (closed - heights)[m:-m, m:-m], atol=1e-4), "results differ"
    speedup = t_scipy / t_ours
    if "--json" in sys.argv[1:]:
        print(json.dumps({"radius": radius, "pencilvox_s": t_ours, "scipy_s": t_scipy, "speedup": speedup}))
        return 0 if speedup >= 10 else 1
    print(f"ODA R={radius:g} on 2480 x 1536: pencilvox {t_ours * 1000:.1f} ms, scipy grey_closing "
          f"{t_scipy * 1000:.1f} ms, speedup {speedup:.1f}x (budget >= 10x): {'ok' if speedup >= 10 else 'OVER BUDGET'}")
    return 0 if speedup >= 10 else 1


if __name__ == "__main__":
    sys.exit(main())
