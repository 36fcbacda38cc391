# SPDX-License-Identifier: GPL-3.0-or-later
"""What the artist of the first hour draws, and the checks of what comes out:
shared by the real-UI test (ui/first_hour_test.py, Blender 3.4 under
xvfb-run) and the background one (workflow/test_artist_first_hour.py, every
Blender and bpy module).  No bpy here: strokes are sheet voxel coordinates,
images numpy arrays (h, w, >= 3) with row 0 at the bottom, and ``check`` the
caller's collector: ``check(name, ok, detail)``.
"""
import math

import numpy as np

# The SVG drawing: Blender's own logo, shipped by Debian's blender-data
# package (three filled paths: white, blue #265787, orange #e87d0d; the
# orange one has two outlines).
SVG = "/usr/share/icons/hicolor/scalable/apps/blender.svg"
SVG_COLORS = {"blue": (0x26 / 255, 0x57 / 255, 0x87 / 255), "orange": (0xe8 / 255, 0x7d / 255, 0x0d / 255)}
SVG_ORIGIN = (350, 200)      # where its lower left corner is put (sheet voxels)
SVG_WIDTH = 140              # voxels
RENAMED = "Ultramarine"      # the palette's Blue pencil, renamed after drawing with it
# The SVG's shapes come in as thin outlines (and fills, which the pencil does
# not draw): the artist thickens its layer (Adjustments > Stroke Thickness) by
# this many voxels so that the outlines are pencil lines.
SVG_THICKEN = 8


def _wave(x0, x1, y, amp, n=16):
    return [(x0 + (x1 - x0) * i / (n - 1), y + amp * math.sin(i / (n - 1) * 2 * math.pi)) for i in range(n)]


def _line(p0, p1, n=10):
    return [(p0[0] + (p1[0] - p0[0]) * i / (n - 1), p0[1] + (p1[1] - p0[1]) * i / (n - 1)) for i in range(n)]


# The artist's strokes on the default 512 x 384 sheet, in drawing order:
# name -> (tool, points).  The blue line is drawn with the palette's second
# pencil; the eraser crosses the wave at x 150.
STROKES = {
    "red wave": ("pencil", _wave(60, 260, 300, 14)),
    "red diagonal": ("pencil", _line((60, 70), (230, 220))),
    "red tap": ("pencil", [(330, 90)]),
    "blue line": ("pencil", _line((300, 140), (300, 40))),
    "eraser": ("eraser", _line((150, 250), (150, 345))),
}
# Where the paper stays blank: the reference for "darker than the paper".
BLANK = [(460, 60), (420, 150), (30, 370), (220, 25), (40, 200)]
ERASED_X = 150


# -- colours -------------------------------------------------------------------------

def linear_to_srgb(rgb):
    return tuple(12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055
                 for c in (min(1.0, max(0.0, float(v))) for v in rgb))


def near(c, rgb, tol=0.12):
    return max(abs(a - b) for a, b in zip(c, rgb)) < tol


def hex_rgb(h):
    h = h.lstrip("#")
    return tuple(int(h[i:i + 2], 16) / 255.0 for i in (0, 2, 4))


def hex_of(c):
    return "#%02x%02x%02x" % tuple(int(round(255 * min(1.0, max(0.0, v)))) for v in c)


def is_svg_op(op):
    """An operation whose points all lie in the SVG's part of the sheet."""
    pts = op.get("points") or []
    return bool(pts) and all(p[0] > SVG_ORIGIN[0] - 5 and p[1] > SVG_ORIGIN[1] - 5 for p in pts)


# -- strokes ---------------------------------------------------------------------------

def stroke_samples(points, n=9):
    """n points spread evenly along a polyline (by length); a dot: itself."""
    if len(points) < 2:
        return list(points)
    seg = [math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(points, points[1:])]
    total = sum(seg)
    if total <= 0.0:
        return [points[0]]
    out = []
    for i in range(n):
        d = total * i / (n - 1)
        for k, l in enumerate(seg):
            if d <= l or k == len(seg) - 1:
                a, b = points[k], points[k + 1]
                f = 0.0 if l <= 0.0 else min(1.0, d / l)
                out.append((a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])))
                break
            d -= l
    return out


def along(points, keep):
    """The samples of a stroke that ``keep(x, y)`` accepts."""
    return [p for p in stroke_samples(points, 15) if keep(*p)]


def lands_where_drawn(got, points, tol=6.0):
    """Every point of the stroke that landed is near the path it was drawn along."""
    path = stroke_samples(points, 60) if len(points) > 1 else list(points)
    return bool(got) and all(min(math.hypot(gx - px, gy - py) for px, py in path) < tol for gx, gy in got)


# -- pixels ------------------------------------------------------------------------------

def luminance(rgb):
    return 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]


def patch(px, x, y, r=1):
    """Mean RGB of the (2r+1)^2 pixels around (x, y), clipped to the image; None outside."""
    h, w = px.shape[:2]
    x, y = int(round(x)), int(round(y))
    x0, x1 = max(0, x - r), min(w, x + r + 1)
    y0, y1 = max(0, y - r), min(h, y + r + 1)
    if x0 >= x1 or y0 >= y1:
        return None
    return px[y0:y1, x0:x1, :3].reshape(-1, 3).mean(axis=0)


def stroke_visible(px, to_px, samples, paper_lum, darker=0.06, r=1):
    """How many of ``samples`` (sheet voxels) are darker than the paper in ``px``."""
    dark = 0
    for x, y in samples:
        c = patch(px, *to_px(x, y), r=r)
        if c is not None and paper_lum - float(luminance(c)) > darker:
            dark += 1
    return dark


def mean_rgb(px, to_px, samples, r=1):
    cs = [patch(px, *to_px(x, y), r=r) for x, y in samples]
    cs = [c for c in cs if c is not None]
    return np.mean(cs, axis=0) if cs else None


def paper_level(px, to_px, keep=lambda x, y: True):
    vals = [float(luminance(c)) for c in (patch(px, *to_px(x, y), r=3) for x, y in BLANK if keep(x, y))
            if c is not None]
    return float(np.median(vals)) if vals else 0.0


def hue(c):
    return "red" if c[0] > c[2] + 0.02 else "blue" if c[2] > c[0] + 0.02 else "grey"


def _rgb(c):
    return tuple(round(float(v), 3) for v in c) if c is not None else None


def strokes_checks(check, what, px, to_px, drawn, svg_shapes, keep=lambda x, y: True, r=1, darker=0.06):
    """The strokes show in ``px`` where they were drawn, in their colours.

    ``to_px``: sheet voxels to the image's pixels; ``drawn``: name -> (tool,
    points as they landed); ``svg_shapes``: {"blue": [strokes], "orange":
    [strokes]} of the joined SVG; ``keep``: the samples that can be seen in
    this image.  Returns the paper's luminance."""
    paper = paper_level(px, to_px, keep)
    for name, want in (("red wave", "red"), ("red diagonal", "red"), ("blue line", "blue"), ("red tap", "red")):
        points = drawn[name][1]
        if len(points) == 1:
            samples = [points[0]] if keep(*points[0]) else []
        else:       # not where the eraser crossed the wave
            samples = along(points, lambda x, y: keep(x, y) and abs(x - ERASED_X) > 18)
        dark = stroke_visible(px, to_px, samples, paper, darker, r)
        c = mean_rgb(px, to_px, samples, r)
        check("%s shows the %s where it was drawn" % (what, name),
              bool(samples) and dark >= max(1, int(0.7 * len(samples))) and c is not None and hue(c) == want,
              "%d of %d samples darker than the paper (%.3f) by %.2f; mean RGB %s"
              % (dark, len(samples), paper, darker, _rgb(c)))
    for shape, want in (("blue", "blue"), ("orange", "red")):
        samples = [p for st in svg_shapes.get(shape, []) for p in along(st, keep)]
        dark = stroke_visible(px, to_px, samples, paper, darker, r)
        c = mean_rgb(px, to_px, samples, r)
        check("%s shows the imported SVG's %s shape where it was placed, in its colour" % (what, shape),
              bool(samples) and dark >= int(0.5 * len(samples)) and c is not None and hue(c) == want,
              "%d of %d samples darker than the paper; mean RGB %s" % (dark, len(samples), _rgb(c)))
    return paper


def image_checks(check, what, px, to_px, drawn, svg_shapes):
    """A preview: not blank, the strokes where they were drawn, blank paper blank."""
    lum = luminance(px[..., :3])
    paper = paper_level(px, to_px)
    check("%s is not blank" % what, float(np.std(lum)) > 0.01 and paper > 0.2
          and float(np.mean(lum < paper - 0.15)) > 0.001,
          "paper %.3f, std %.3f, %.2f %% dark pixels" % (paper, float(np.std(lum)),
                                                       100 * float(np.mean(lum < paper - 0.15))))
    strokes_checks(check, what, px, to_px, drawn, svg_shapes)
    blank = [float(luminance(patch(px, *to_px(x, y), r=2))) for x, y in BLANK[:2]]
    check("%s: blank paper stays blank" % what, all(abs(b - paper) < 0.05 for b in blank),
          "paper %.3f, blank spots %s" % (paper, [round(b, 3) for b in blank]))


def render_checks(check, px, px_without, to_px, sheet_size, drawn, svg_shapes):
    """The render (``px``) and the same render with the Grease Pencil drawing
    hidden (``px_without``): Cycles renders the same samples the same way, so
    they are equal unless the drawing's guide strokes are in the render."""
    h, w = px.shape[:2]
    lum = luminance(px[..., :3])
    x0, y0 = to_px(0, 0)
    x1, y1 = to_px(*sheet_size)
    xa, xb = sorted((int(max(0, min(w, x0))), int(max(0, min(w, x1)))))
    ya, yb = sorted((int(max(0, min(h, y0))), int(max(0, min(h, y1)))))
    sheet_lum = float(np.mean(lum[ya:yb, xa:xb])) if xb > xa and yb > ya else 0.0
    check("the render is not a black sheet", sheet_lum > 0.2, "mean sheet luminance %.3f" % sheet_lum)
    strokes_checks(check, "the render (of the volumes)", px_without, to_px, drawn, svg_shapes, r=2, darker=0.04)
    same = px_without.shape == px.shape
    diff = np.abs(px[..., :3] - px_without[..., :3]).max(axis=2) if same else None
    check("the render shows no Grease Pencil guide strokes", same and float(diff.max()) < 0.02,
          "differs from the render without the drawing in %.2f %% of its pixels (max %.3f)"
          % (100 * float(np.mean(diff > 0.02)), float(diff.max())) if same else "sizes differ")


def document_checks(check, doc, baked_strokes, palette, drawn, n_svg, panel_total, svg_colors_seen=()):
    """The baked document: every stroke drawn and imported, the tap, the
    eraser, the renamed pencil, the SVG's colours.  ``panel_total`` and
    ``baked_strokes`` count strokes as the panel does (drawing.stroke_summary,
    bake.baked_strokes): a hatched fill is one stroke of many operations."""
    n_mouse = len(drawn)
    ops = doc.get("operations", [])
    check("the panel counts every stroke drawn and imported", panel_total == n_mouse + n_svg,
          "panel says %d strokes; drawn %d + imported %d" % (panel_total, n_mouse, n_svg))
    hatching = [op for op in ops if " fill" in str(op.get("pencil", ""))]
    check("the baked document holds every stroke drawn and imported (none dropped)",
          baked_strokes == n_mouse + n_svg and len(ops) - len(hatching) <= n_mouse + n_svg
          and len(ops) > len(hatching) >= (1 if n_svg else 0),
          "%d strokes baked (%d operations, %d of them hatching fills); drawn %d + imported %d"
          % (baked_strokes, len(ops), len(hatching), n_mouse, n_svg))
    tools = [op.get("tool") for op in ops]
    check("the eraser stroke is baked as an eraser", tools.count("eraser") == 1, tools)
    tap = drawn["red tap"][1][0]
    taps = [op for op in ops if op.get("tool") == "pencil" and op.get("points")
            and all(math.hypot(p[0] - tap[0], p[1] - tap[1]) < 6 for p in op["points"])]
    check("the tap is baked as a dot where it was drawn", len(taps) == 1,
          "%d operations at %s" % (len(taps), tuple(round(c) for c in tap)))
    blue = drawn["blue line"][1]
    blue_ops = [op for op in ops if op.get("tool") == "pencil" and op.get("points")
                and math.hypot(op["points"][0][0] - blue[0][0], op["points"][0][1] - blue[0][1]) < 6]
    check("the renamed pencil's stroke is baked with the palette's new name",
          [op.get("pencil") for op in blue_ops] == [RENAMED] and RENAMED in doc.get("pencils", {}),
          "blue stroke drawn with %s; palette %s; document pencils %s"
          % ([op.get("pencil") for op in blue_ops], palette, sorted(doc.get("pencils", {}))))
    mouse_pencils = {op.get("pencil") for op in ops if op.get("tool") == "pencil" and not is_svg_op(op)}
    check("every drawn stroke's pencil is a palette pencil", mouse_pencils <= set(palette),
          "%s, palette %s" % (sorted(map(str, mouse_pencils)), palette))
    colors = []
    for op in ops:
        if op.get("tool") == "pencil" and is_svg_op(op):
            d = doc.get("pencils", {}).get(op.get("pencil"), {})
            if "color" in d:
                colors.append(hex_rgb(d["color"]))
    found = {name: any(near(c, rgb) for c in colors) for name, rgb in SVG_COLORS.items()}
    check("the imported SVG strokes keep their colours (blue, orange)", all(found.values()),
          "SVG strokes baked with colours %s (the SVG's: %s; imported with %s)"
          % (sorted({hex_of(c) for c in colors}), ", ".join(hex_of(c) for c in SVG_COLORS.values()),
             sorted(set(svg_colors_seen))))


def svg_shapes(strokes, colors):
    """{"blue": [...], "orange": [...]} of the joined SVG strokes, by the
    (sRGB) colours they were imported with, in the same order."""
    if len(strokes) != len(colors):
        return {}
    return {name: [st for st, c in zip(strokes, colors) if near(c, rgb)] for name, rgb in SVG_COLORS.items()}
