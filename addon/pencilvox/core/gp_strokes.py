# SPDX-License-Identifier: GPL-3.0-or-later
"""Grease Pencil strokes to document operations, and back.  No bpy.

Coordinates.  A stroke point ``co`` is in the Grease Pencil object's space;
``matrix`` (ob.matrix_world @ layer.matrix_layer, TOOLCHAIN) takes it to the
world, ``sheet_inverse`` (the inverse of the paper object's matrix_world)
takes the world to the sheet's object space, in metres, where voxel (i, j)
covers [i, i + 1) x [j, j + 1) voxel sizes.  The sheet coordinate of a point
is that position's x and y divided by the voxel size: the point is projected
along the sheet's normal (its height above the paper does not matter).

Width.  Blender draws a stroke (world-space thickness) with a diameter of
``(line_width + layer.line_change) * pixel_factor / 1000`` object units,
times the object's scale (the GPv2 stroke shader's ``defaultpixsize`` and
``objscale``); the tablet pressure thins it further on screen, but in
Pencilvox pressure is its own parameter, so the document's ``width`` is the
full-pressure diameter in voxels.  ``drawing_scale`` picks the object scale
and pixel factor of a new drawing so that line width 1 is one voxel: the
brush size in the tool settings is then the stroke width in voxels.

Pressure.  Tablet pressure (``point.pressure``, 0..1) becomes each point's
pressure, times the tool's pressure factor.  The eraser, whose pats have a
single pressure, takes the stroke's mean pressure.

Drawing order.  Strokes of one layer are in the order they were drawn.  The
drawing's ``order log`` (a string of tool letters, one per stroke, kept by
the add-on while the artist draws) says how the layers interleave; strokes
the log does not know yet (drawn by a script, or before the log existed)
follow in layer order: pencil, water, eraser.
"""
import hashlib
import json
import math
from typing import Dict, List, Optional, Sequence, Tuple

TOOLS = ("pencil", "water", "eraser")
LAYER_NAMES = {"pencil": "Pencil", "water": "Water", "eraser": "Eraser"}
TOOL_OF_LAYER = {v: k for k, v in LAYER_NAMES.items()}
LOG_CODES = {"pencil": "P", "water": "W", "eraser": "E"}
CODE_TOOL = {v: k for k, v in LOG_CODES.items()}
IMPORTED_LAYER = "Imported"
SHEET_LAYER = "Sheet"

MAX_WIDTH = 512.0
MIN_WIDTH = 0.25
MIN_STEP = 0.25          # voxels: closer points are merged
COORD_DIGITS = 3
PRESSURE_DIGITS = 4
MIN_PIXEL_FACTOR = 0.1   # Blender's hard limits of GreasePencil.pixel_factor
MAX_PIXEL_FACTOR = 30.0

TOOL_DEFAULTS = {
    "pencil": {"pressure": 0.5, "pressure_factor": 1.0, "use_pressure": True, "attach": 0.5},
    "water": {"thickness": 4.0, "water": 0.7, "pressure": 0.5, "pressure_factor": 1.0,
              "use_pressure": True, "speed": 0.5, "kernel_length": 60.0},
    "eraser": {"softness": 0.7, "pressure": 0.5, "pressure_factor": 1.0, "use_pressure": True,
               "aspect": 0.6, "angle_deg": 0.0},
}

IDENTITY = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0))


# -- small 4 x 4 matrix math (row-major nested sequences, like mathutils) ----

def matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)) for i in range(4))


def transform(m, p):
    x, y, z = p[0], p[1], p[2]
    return tuple(m[i][0] * x + m[i][1] * y + m[i][2] * z + m[i][3] for i in range(3))


def inverse(m):
    """Inverse of an affine 4 x 4 matrix (last row 0 0 0 1)."""
    a = [[m[i][j] for j in range(3)] for i in range(3)]
    det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
           - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
           + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    if abs(det) < 1e-300:
        raise ValueError("the matrix is singular (an object with scale 0?)")
    inv = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            r = [k for k in range(3) if k != j]
            c = [k for k in range(3) if k != i]
            minor = a[r[0]][c[0]] * a[r[1]][c[1]] - a[r[0]][c[1]] * a[r[1]][c[0]]
            inv[i][j] = (-1) ** (i + j) * minor / det
    t = [m[i][3] for i in range(3)]
    it = [-sum(inv[i][k] * t[k] for k in range(3)) for i in range(3)]
    return tuple(tuple(inv[i]) + (it[i],) for i in range(3)) + ((0.0, 0.0, 0.0, 1.0),)


def xy_scale(m):
    """Mean length of the images of the x and y unit vectors."""
    sx = math.sqrt(sum(m[i][0] ** 2 for i in range(3)))
    sy = math.sqrt(sum(m[i][1] ** 2 for i in range(3)))
    return 0.5 * (sx + sy)


def translation(x, y, z):
    return ((1.0, 0.0, 0.0, x), (0.0, 1.0, 0.0, y), (0.0, 0.0, 1.0, z), (0.0, 0.0, 0.0, 1.0))


def scaling(s):
    return ((s, 0.0, 0.0, 0.0), (0.0, s, 0.0, 0.0), (0.0, 0.0, s, 0.0), (0.0, 0.0, 0.0, 1.0))


# -- the drawing's set-up ----------------------------------------------------

def drawing_scale(voxel_size_m: float) -> Tuple[float, float]:
    """(object scale, pixel factor) of a drawing whose line width 1 is one voxel:
    scale * pixel_factor / 1000 = voxel size, pixel factor within Blender's limits."""
    if not voxel_size_m > 0.0:
        raise ValueError("voxel size must be positive")
    target = 1000.0 * voxel_size_m           # scale * pixel_factor
    if target >= MIN_PIXEL_FACTOR:
        pf = min(target, MAX_PIXEL_FACTOR)
        return target / pf, pf
    scale = target / (2.0 * MIN_PIXEL_FACTOR)  # pixel factor 0.2: room both ways
    return scale, 2.0 * MIN_PIXEL_FACTOR


def stroke_width_m(line_width, line_change, pixel_factor, matrix) -> float:
    """World diameter (m) Blender draws a world-space-thickness stroke with."""
    return max(0.0, float(line_width + line_change)) * float(pixel_factor) / 1000.0 * xy_scale(matrix)


class Sheet:
    """Where the sheet is: ``inverse_matrix`` world -> sheet object space (m)."""

    def __init__(self, voxel_size_m: float, inverse_matrix=IDENTITY, size=None):
        if not voxel_size_m > 0.0:
            raise ValueError("voxel size must be positive")
        self.voxel_size_m = float(voxel_size_m)
        self.inverse_matrix = inverse_matrix
        self.size = size

    def to_voxels(self, world_point):
        p = transform(self.inverse_matrix, world_point)
        return p[0] / self.voxel_size_m, p[1] / self.voxel_size_m

    def width_to_voxels(self, world_width_m):
        return world_width_m * xy_scale(self.inverse_matrix) / self.voxel_size_m


class StrokeIn:
    """One Grease Pencil stroke as plain data (what gp_io reads from bpy)."""

    def __init__(self, tool, co, pressure, line_width, line_change=0, pixel_factor=1.0,
                 matrix=IDENTITY, pencil=None):
        if tool not in TOOLS:
            raise ValueError("unknown tool %r" % (tool,))
        if len(co) != len(pressure):
            raise ValueError("%d points but %d pressures" % (len(co), len(pressure)))
        self.tool = tool
        self.co = [tuple(float(c) for c in p) for p in co]
        self.pressure = [float(p) for p in pressure]
        self.line_width = line_width
        self.line_change = line_change
        self.pixel_factor = pixel_factor
        self.matrix = matrix
        self.pencil = pencil


def _r(v, digits):
    v = round(float(v), digits)
    return 0.0 if v == 0.0 else v   # no -0.0


def _clamp01(v):
    return min(1.0, max(0.0, v))


def sheet_points(stroke: StrokeIn, sheet: Sheet):
    """[(x, y, tablet pressure)] in voxels, close points merged (the last kept)."""
    pts = []
    for co, p in zip(stroke.co, stroke.pressure):
        x, y = sheet.to_voxels(transform(stroke.matrix, co))
        pts.append((x, y, _clamp01(p)))
    if len(pts) <= 2:
        return pts
    out = [pts[0]]
    for q in pts[1:-1]:
        if math.hypot(q[0] - out[-1][0], q[1] - out[-1][1]) >= MIN_STEP:
            out.append(q)
    last = pts[-1]
    if len(out) > 1 and math.hypot(last[0] - out[-1][0], last[1] - out[-1][1]) < MIN_STEP:
        out[-1] = last
    else:
        out.append(last)
    return out


def convert_stroke(stroke: StrokeIn, sheet: Sheet, tools: Optional[Dict] = None) -> Optional[Dict]:
    """The document operation of one stroke, or None for a stroke without points.

    ``tools``: per-tool settings (TOOL_DEFAULTS' keys); missing ones default.
    """
    settings = dict(TOOL_DEFAULTS[stroke.tool])
    settings.update((tools or {}).get(stroke.tool, {}))
    pts = sheet_points(stroke, sheet)
    if not pts:
        return None
    width = sheet.width_to_voxels(stroke_width_m(stroke.line_width, stroke.line_change,
                                                 stroke.pixel_factor, stroke.matrix))
    width = _r(min(MAX_WIDTH, max(MIN_WIDTH, width)), COORD_DIGITS)
    factor = float(settings["pressure_factor"])
    use_pressure = bool(settings["use_pressure"])
    if len(pts) == 1:  # a dab: a stroke needs two points
        x, y, p = pts[0]
        pts = [(x - 0.25, y, p), (x + 0.25, y, p)]

    def point(x, y, p):
        xy = [_r(x, COORD_DIGITS), _r(y, COORD_DIGITS)]
        if use_pressure:
            xy.append(_r(_clamp01(p * factor), PRESSURE_DIGITS))
        return xy

    if stroke.tool == "pencil":
        if not stroke.pencil:
            raise ValueError("a pencil stroke needs a pencil (its Grease Pencil material)")
        return {"tool": "pencil", "pencil": stroke.pencil, "width": width,
                "pressure": _r(settings["pressure"], PRESSURE_DIGITS),
                "attach": _r(settings["attach"], PRESSURE_DIGITS),
                "points": [point(*q) for q in pts]}
    if stroke.tool == "water":
        return {"tool": "water", "width": width,
                "thickness": _r(settings["thickness"], COORD_DIGITS),
                "water": _r(settings["water"], PRESSURE_DIGITS),
                "pressure": _r(settings["pressure"], PRESSURE_DIGITS),
                "speed": _r(settings["speed"], PRESSURE_DIGITS),
                "kernel_length": _r(settings["kernel_length"], COORD_DIGITS),
                "points": [point(*q) for q in pts]}
    # eraser: elliptical pats along the stroke, one pressure
    if use_pressure:
        mean = sum(q[2] for q in pts) / len(pts)
        pressure = _clamp01(mean * factor)
    else:
        pressure = float(settings["pressure"])
    a = max(MIN_WIDTH, width / 2.0)
    b = max(MIN_WIDTH, a * float(settings["aspect"]))
    return {"tool": "eraser", "axes": [_r(a, COORD_DIGITS), _r(b, COORD_DIGITS)],
            "angle_deg": _r(settings["angle_deg"], COORD_DIGITS),
            "softness": _r(settings["softness"], PRESSURE_DIGITS),
            "pressure": _r(pressure, PRESSURE_DIGITS),
            "points": [[_r(q[0], COORD_DIGITS), _r(q[1], COORD_DIGITS)] for q in pts]}


def stroke_signature(stroke: StrokeIn, sheet: Sheet) -> str:
    """Identity of a stroke's geometry (tool, pencil, points, pressures, width):
    a stroke keeps the operation it was first baked with, whatever the tool
    settings are later."""
    pts = [[_r(x, COORD_DIGITS), _r(y, COORD_DIGITS), _r(p, PRESSURE_DIGITS)]
           for x, y, p in sheet_points(stroke, sheet)]
    width = _r(sheet.width_to_voxels(stroke_width_m(stroke.line_width, stroke.line_change,
                                                    stroke.pixel_factor, stroke.matrix)), COORD_DIGITS)
    text = json.dumps([stroke.tool, stroke.pencil, width, pts], separators=(",", ":"))
    return hashlib.sha1(text.encode("utf-8")).hexdigest()


# -- drawing order -----------------------------------------------------------

def sync_log(log: str, counts: Dict[str, int]) -> str:
    """The order log brought in line with the layers' stroke counts: strokes
    beyond the log are appended (layer order); when a layer has fewer strokes
    than the log says, its last entries are dropped."""
    out = []
    seen = {t: 0 for t in TOOLS}
    for code in log:
        tool = CODE_TOOL.get(code)
        if tool is None:
            continue
        if seen[tool] < counts.get(tool, 0):
            out.append(code)
            seen[tool] += 1
    for tool in TOOLS:
        out.extend(LOG_CODES[tool] * max(0, counts.get(tool, 0) - seen[tool]))
    return "".join(out)


def drawing_order(log: str, counts: Dict[str, int]) -> List[Tuple[str, int]]:
    """[(tool, index within its layer)] in drawing order."""
    seen = {t: 0 for t in TOOLS}
    order = []
    for code in sync_log(log, counts):
        tool = CODE_TOOL[code]
        order.append((tool, seen[tool]))
        seen[tool] += 1
    return order


def convert_drawing(layers: Dict[str, Sequence[StrokeIn]], sheet: Sheet, tools=None, log="",
                    ledger: Optional[Dict[str, Dict]] = None):
    """All strokes to operations in drawing order.

    ``ledger``: signature -> operation of strokes converted before; a known
    stroke keeps its operation.  Returns (operations, new ledger, signatures).
    """
    ledger = ledger or {}
    counts = {t: len(layers.get(t, ())) for t in TOOLS}
    ops, new_ledger, sigs = [], {}, []
    for tool, i in drawing_order(log, counts):
        stroke = layers[tool][i]
        sig = stroke_signature(stroke, sheet)
        op = ledger.get(sig)
        if op is None:
            op = convert_stroke(stroke, sheet, tools)
        if op is None:
            continue
        new_ledger[sig] = op
        ops.append(op)
        sigs.append(sig)
    return ops, new_ledger, sigs


# -- operations back to strokes (imported documents shown in Grease Pencil) --

def operation_polyline(op: Dict) -> Tuple[List[Tuple[float, float]], List[float], float]:
    """(points in voxels, pressures, width in voxels) to draw an operation with."""
    tool = op.get("tool")
    default_p = float(op.get("pressure", 0.5))
    if tool == "eraser":
        a = float(op.get("axes", [4.0, 4.0])[0])
        if "center" in op:
            cx, cy = op["center"][:2]
            pts = [(cx - a / 2.0, cy), (cx + a / 2.0, cy)]
        else:
            pts = [tuple(p[:2]) for p in op.get("points", [])]
        return pts, [default_p] * len(pts), 2.0 * a
    pts, prs = [], []
    for p in op.get("points", []):
        pts.append((float(p[0]), float(p[1])))
        prs.append(float(p[2]) if len(p) > 2 else default_p)
    return pts, prs, float(op.get("width", 8.0))


def voxels_to_local(points, sheet_matrix, gp_inverse, voxel_size_m, z_m=0.0):
    """Sheet voxel coordinates to a Grease Pencil object's space."""
    m = matmul(gp_inverse, sheet_matrix)
    return [transform(m, (x * voxel_size_m, y * voxel_size_m, z_m)) for x, y in points]
