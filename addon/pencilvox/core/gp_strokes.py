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
pressure, times the tool's pressure factor, for the eraser's pats too.

Layers.  Every layer of the drawing is baked by one rule (``layer_tool``):
a layer's own setting (the panel's *Layers*: Pencil, Water, Eraser or
Ignore) wins; on Auto, the layers named Pencil, Water and Eraser are those
tools, the add-on's own Sheet (the outline) and Imported (the imported
document, baked from the document itself) are not strokes, and any other
layer (joined or imported drawings, guides) is pencil, each stroke's
material (and vertex colour) its pencil.  Whatever is not baked is counted
with its reason (``skip_reasons``): nothing is dropped silently.

Fills.  A stroke whose material shows a fill is, on ``fills`` = "HATCH",
hatched: parallel pencil strokes ``hatch_spacing`` voxels apart at
``hatch_angle_deg``, clipped to the stroke's polygon (nonzero winding, as
SVG fills; consecutive strokes of one fill pencil are one region, so an
imported shape's hole stays open), leaving out what later fills cover, in
the fill's colour (``hatch_region``); on "LEAVE_OUT" the fill is counted as
left out.  A material that hides its line (fill only) bakes no outline.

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
RESERVED_LAYERS = (SHEET_LAYER, IMPORTED_LAYER)   # the add-on's own: shown, never baked as strokes
LAYER_SETTINGS = ("AUTO", "PENCIL", "WATER", "ERASER", "IGNORE")
LAYER_RULE = ("Auto: the layers Pencil, Water and Eraser are those tools; any other layer "
              "(joined or imported drawings) draws pencil strokes, each stroke's material its "
              "pencil; Sheet and Imported are the add-on's own and not baked")
FILL_SETTINGS = ("HATCH", "LEAVE_OUT")

MAX_WIDTH = 512.0
MIN_WIDTH = 0.25
MIN_STEP = 0.25          # voxels: closer points are merged
COORD_DIGITS = 3
PRESSURE_DIGITS = 4
MIN_PIXEL_FACTOR = 0.1   # Blender's hard limits of GreasePencil.pixel_factor
MAX_PIXEL_FACTOR = 30.0

TOOL_DEFAULTS = {
    "pencil": {"pressure": 0.5, "pressure_factor": 1.0, "use_pressure": True,
               "fills": "HATCH", "hatch_spacing": 4.0, "hatch_angle_deg": 45.0},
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
                 matrix=IDENTITY, pencil=None, fill_pencil=None, line=True):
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
        self.fill_pencil = fill_pencil   # hatched in this pencil when fills are hatched
        self.line = bool(line)           # False: the material hides the line (a fill only)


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
    if len(pts) == 1 and stroke.tool != "pencil":  # a dab: water and eraser strokes need two points
        x, y, p = pts[0]
        pts = [(x - 0.25, y, p), (x + 0.25, y, p)]
    # (a pencil stroke of one point is a tap: the solver draws a round dot)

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
                "points": [point(*q) for q in pts]}
    if stroke.tool == "water":
        return {"tool": "water", "width": width,
                "thickness": _r(settings["thickness"], COORD_DIGITS),
                "water": _r(settings["water"], PRESSURE_DIGITS),
                "pressure": _r(settings["pressure"], PRESSURE_DIGITS),
                "speed": _r(settings["speed"], PRESSURE_DIGITS),
                "kernel_length": _r(settings["kernel_length"], COORD_DIGITS),
                "points": [point(*q) for q in pts]}
    # eraser: elliptical pats along the stroke, each with the pressure of its
    # place on it (the solver interpolates between the points)
    a = max(MIN_WIDTH, width / 2.0)
    b = max(MIN_WIDTH, a * float(settings["aspect"]))
    return {"tool": "eraser", "axes": [_r(a, COORD_DIGITS), _r(b, COORD_DIGITS)],
            "angle_deg": _r(settings["angle_deg"], COORD_DIGITS),
            "softness": _r(settings["softness"], PRESSURE_DIGITS),
            "pressure": _r(settings["pressure"], PRESSURE_DIGITS),
            "points": [point(*q) for q in pts]}


def layer_tool(name: str, setting: str = "AUTO"):
    """(tool or None, reason or None) of a layer: LAYER_RULE.  A reason means
    its strokes are counted as skipped; (None, None) is one of the add-on's
    own layers, which hold no strokes of the artist's."""
    if name in RESERVED_LAYERS:
        return None, None
    if setting == "IGNORE":
        return None, "layer '%s' is set to Ignore" % name
    if setting in ("PENCIL", "WATER", "ERASER"):
        return setting.lower(), None
    return TOOL_OF_LAYER.get(name, "pencil"), None


def _crossings(rings, w):
    """Where the line at w (hatch frame) is inside the region ``rings``:
    [(u_in, u_out)] sorted, by the nonzero winding rule (SVG's default: a
    ring wound against the others is a hole; an edge's lower vertex counts
    once)."""
    xs = []
    for uw in rings:
        for i in range(len(uw)):
            (u0, v0), (u1, v1) = uw[i], uw[(i + 1) % len(uw)]
            if (v0 <= w) != (v1 <= w):
                xs.append((u0 + (w - v0) * (u1 - u0) / (v1 - v0), 1 if v1 > v0 else -1))
    xs.sort()
    spans, winding, start = [], 0, 0.0
    for u, d in xs:
        if winding == 0:
            start = u
        winding += d
        if winding == 0 and u > start:
            spans.append((start, u))
    return spans


def _subtract(spans, holes):
    """The parts of the intervals ``spans`` outside every interval of ``holes``."""
    for h0, h1 in holes:
        out = []
        for a, b in spans:
            if h1 <= a or h0 >= b:
                out.append((a, b))
                continue
            if h0 > a:
                out.append((a, h0))
            if h1 < b:
                out.append((h1, b))
        spans = out
    return spans


def _ring(points):
    pts = [(float(p[0]), float(p[1])) for p in points]
    if len(pts) >= 2 and pts[0] == pts[-1]:
        pts = pts[:-1]
    return pts


def hatch_region(rings, spacing, angle_deg=45.0, covers=()):
    """Parallel hatch lines clipped to a region: [((x0, y0), (x1, y1))],
    lines ``spacing`` apart at ``angle_deg`` against +x, the first half a
    spacing inside the region's extent.  ``rings``: the region's closed
    polygons (nonzero winding: the subpaths of one SVG path, its holes
    wound the other way).  ``covers``: regions (lists of rings) whose insides
    the lines leave out: fills painted above this one, as an SVG's later
    shapes cover its earlier ones."""
    rings = [r for r in map(_ring, rings) if len(r) >= 3]
    if not rings or not spacing > 0.0:
        return []
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)

    def frame(poly):   # u along the hatch, w across it
        return [(x * c + y * s, -x * s + y * c) for x, y in poly]
    uw = [frame(r) for r in rings]
    above = [[frame(r) for r in map(_ring, region) if len(r) >= 3] for region in covers]
    w0, w1 = min(q[1] for r in uw for q in r), max(q[1] for r in uw for q in r)
    n = int(math.floor((w1 - w0) / spacing + 0.5))
    if n > 100000:
        raise ValueError("a fill hatched %g voxels apart needs %d lines: too many" % (spacing, n))
    lines = []
    k = 0
    while True:
        w = w0 + (k + 0.5) * spacing
        if w >= w1:
            break
        k += 1
        spans = _crossings(uw, w)
        for region in above:
            spans = _subtract(spans, _crossings(region, w))
        for ua, ub in spans:
            if ub - ua <= 1e-9:
                continue
            lines.append(((ua * c - w * s, ua * s + w * c), (ub * c - w * s, ub * s + w * c)))
    return lines


def hatch_polygon(points, spacing, angle_deg=45.0, occluders=()):
    """hatch_region of one polygon; ``occluders``: polygons that cover it."""
    return hatch_region([points], spacing, angle_deg, [[o] for o in occluders])


def hatch_operations(group: Sequence[StrokeIn], sheet: Sheet, tools: Optional[Dict] = None,
                     covers: Sequence[Sequence] = ()) -> List[Dict]:
    """The pencil strokes hatching the fill of ``group`` (consecutive strokes
    of one fill pencil, one region: fill_groups), where none of the regions
    ``covers`` (fills drawn later, rings in sheet voxels) covers it."""
    if not group or not group[0].fill_pencil:
        return []
    settings = dict(TOOL_DEFAULTS["pencil"])
    settings.update((tools or {}).get("pencil", {}))
    spacing = float(settings["hatch_spacing"])
    width = _r(min(MAX_WIDTH, max(MIN_WIDTH, spacing)), COORD_DIGITS)
    pressure = _r(settings["pressure"], PRESSURE_DIGITS)
    rings = [[q[:2] for q in sheet_points(st, sheet)] for st in group]
    ops = []
    for (x0, y0), (x1, y1) in hatch_region(rings, spacing, float(settings["hatch_angle_deg"]), covers):
        ops.append({"tool": "pencil", "pencil": group[0].fill_pencil, "width": width, "pressure": pressure,
                    "points": [[_r(x0, COORD_DIGITS), _r(y0, COORD_DIGITS)],
                               [_r(x1, COORD_DIGITS), _r(y1, COORD_DIGITS)]]})
    return ops


def fill_groups(strokes: Sequence[StrokeIn]) -> List[List[int]]:
    """Indices of the filled strokes in runs: consecutive strokes filled with
    the same pencil are one region, as the subpaths of one SVG path are (an
    imported shape with a hole is two strokes of one material)."""
    groups: List[List[int]] = []
    for n, st in enumerate(strokes):
        if not st.fill_pencil:
            continue
        if groups and groups[-1][-1] == n - 1 and strokes[n - 1].fill_pencil == st.fill_pencil:
            groups[-1].append(n)
        else:
            groups.append([n])
    return groups


def stroke_signature(stroke: StrokeIn, sheet: Sheet) -> str:
    """Identity of a stroke's geometry (tool, pencil, points, pressures, width):
    a stroke keeps the operation it was first baked with, whatever the tool
    settings are later."""
    pts = [[_r(x, COORD_DIGITS), _r(y, COORD_DIGITS), _r(p, PRESSURE_DIGITS)]
           for x, y, p in sheet_points(stroke, sheet)]
    width = _r(sheet.width_to_voxels(stroke_width_m(stroke.line_width, stroke.line_change,
                                                    stroke.pixel_factor, stroke.matrix)), COORD_DIGITS)
    key = [stroke.tool, stroke.pencil, width, pts]
    if stroke.fill_pencil or not stroke.line:   # (so strokes without a fill keep their signatures)
        key += [stroke.fill_pencil, stroke.line]
    text = json.dumps(key, separators=(",", ":"))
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
                    ledger: Optional[Dict[str, Dict]] = None, others: Sequence[StrokeIn] = (),
                    skipped: Optional[Dict[str, int]] = None):
    """All strokes to operations: ``others`` (strokes of the other layers, in
    layer order) first, then the tool layers' strokes in drawing order.

    ``ledger``: signature -> operation of strokes converted before; a known
    stroke keeps its operation (its hatching under signature + "#fill").
    ``skipped``: {(what, reason): count} of what was not baked, added to.
    Returns (operations, new ledger, signatures).
    """
    ledger = ledger or {}
    fills = ((tools or {}).get("pencil", {}).get("fills") or TOOL_DEFAULTS["pencil"]["fills"])
    counts = {t: len(layers.get(t, ())) for t in TOOLS}
    ops, new_ledger, sigs = [], {}, []
    strokes = list(others) + [layers[tool][i] for tool, i in drawing_order(log, counts)]
    sigs_all = [stroke_signature(st, sheet) for st in strokes]
    groups = fill_groups(strokes) if fills == "HATCH" else []
    group_of = {n: g for g, members in enumerate(groups) for n in members}
    boxes = [_box([q[:2] for m in members for q in sheet_points(strokes[m], sheet)]) for members in groups]
    group_baked = {}
    for n, stroke in enumerate(strokes):
        sig = sigs_all[n]
        baked = False
        if stroke.line:
            op = ledger.get(sig)
            if op is None:
                op = convert_stroke(stroke, sheet, tools)
            if op is not None:
                new_ledger[sig] = op
                ops.append(op)
                sigs.append(sig)
                baked = True
        if stroke.fill_pencil and fills == "HATCH":
            g = group_of[n]
            members = groups[g]
            if n == members[0]:
                # Fills drawn later cover this one where they overlap it: its
                # hatching depends on them and on its other rings, so its key
                # names them all.
                covers = [h for h in range(g + 1, len(groups)) if _overlap(boxes[g], boxes[h])]
                parts = [sigs_all[m] for m in members[1:]] + [sigs_all[m] for h in covers for m in groups[h]]
                key = sig + "#fill" + ("@" + hashlib.sha1("".join(parts).encode()).hexdigest()[:16] if parts else "")
                hatch = ledger.get(key)
                if hatch is None:
                    regions = [[[q[:2] for q in sheet_points(strokes[m], sheet)] for m in groups[h]] for h in covers]
                    hatch = {"tool": "hatch", "operations": hatch_operations([strokes[m] for m in members], sheet,
                                                                             tools, regions)}
                new_ledger[key] = hatch
                ops.extend(hatch["operations"])
                group_baked[g] = bool(hatch["operations"])
                if not hatch["operations"] and skipped is not None and stroke.co:
                    count_skip(skipped, "smaller than its hatching's spacing, or covered by later fills",
                               what="fill")
            else:   # hatched with the region's first stroke
                new_ledger[sig + "#fill"] = {"tool": "hatch", "operations": [], "region": sigs_all[members[0]]}
            baked = baked or group_baked.get(g, False) or n != members[0]
        elif stroke.fill_pencil and skipped is not None:
            count_skip(skipped, "Fills is set to Leave out", what="fill")
            baked = True   # (counted: not twice as an empty stroke)
        if not baked and skipped is not None and not stroke.co:
            count_skip(skipped, "fewer than 1 point")
        elif not baked and skipped is not None and not stroke.line and not stroke.fill_pencil:
            count_skip(skipped, "its material shows neither line nor fill")
    return ops, new_ledger, sigs


def _box(points):
    if not points:
        return (0.0, 0.0, -1.0, -1.0)
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    return (min(xs), min(ys), max(xs), max(ys))


def _overlap(a, b):
    return a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]


def ledger_stroke_count(ledger: Dict[str, Dict]) -> int:
    """How many strokes a ledger holds: a stroke is one entry, or two when its
    fill is hatched (signature and signature + "#fill"), however many
    operations its hatching made."""
    return len({key.split("#", 1)[0] for key in ledger})


def count_skip(counts, reason, n=1, what="stroke"):
    counts[(what, reason)] = counts.get((what, reason), 0) + n


def skip_message(skipped) -> str:
    """"3 strokes skipped: layer 'Guides' is set to Ignore; 1 fill left out: ..."
    of {(what, reason): count} (what: "stroke" or "fill")."""
    parts = []
    for (what, reason), n in sorted(skipped.items(), key=lambda kv: (-kv[1], kv[0])):
        if n > 0:
            verb = "left out" if what == "fill" else "skipped"
            parts.append("%d %s%s %s: %s" % (n, what, "" if n == 1 else "s", verb, reason))
    return "; ".join(parts)


# -- operations back to strokes (imported documents shown in Grease Pencil) --

def operation_polyline(op: Dict) -> Tuple[List[Tuple[float, float]], List[float], float]:
    """(points in voxels, pressures, width in voxels) to draw an operation with."""
    tool = op.get("tool")
    default_p = float(op.get("pressure", 0.5))
    if tool == "eraser" and "center" in op:
        a = float(op.get("axes", [4.0, 4.0])[0])
        cx, cy = op["center"][:2]
        return [(cx - a / 2.0, cy), (cx + a / 2.0, cy)], [default_p] * 2, 2.0 * a
    pts, prs = [], []
    for p in op.get("points", []):
        pts.append((float(p[0]), float(p[1])))
        prs.append(float(p[2]) if len(p) > 2 else default_p)
    if tool == "eraser":
        return pts, prs, 2.0 * float(op.get("axes", [4.0, 4.0])[0])
    return pts, prs, float(op.get("width", 8.0))


def voxels_to_local(points, sheet_matrix, gp_inverse, voxel_size_m, z_m=0.0):
    """Sheet voxel coordinates to a Grease Pencil object's space."""
    m = matmul(gp_inverse, sheet_matrix)
    return [transform(m, (x * voxel_size_m, y * voxel_size_m, z_m)) for x, y in points]
