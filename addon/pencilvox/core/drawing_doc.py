# SPDX-License-Identifier: GPL-3.0-or-later
"""Drawing documents (``pencilvox.drawing/1``, docs/DOCUMENT.md) from the
add-on's settings, and the bake plan.  No bpy.

The sidebar's paper and palette become the document's ``paper`` and
``pencils``; the strokes become ``operations`` (core/gp_strokes.py).  A bake
compares the document it would draw with the document the canvas already
holds (the canvas keeps the document that made it): when paper, seed and the
pencils used so far are unchanged and the canvas's operations are the first
operations of the new document, only the rest is drawn (continue_drawing);
otherwise the whole drawing is drawn again.  Operation n always draws from
random stream n of the seed, so both give the same voxels.
"""
import json
import math
from typing import Dict, List, Optional, Sequence

FORMAT = "pencilvox.drawing/1"

# name, label, sheet size of the preset, description (docs/DOCUMENT.md)
PAPER_PRESETS = [
    ("table1-1", "Table 1 No. 1", (2048, 1536), "40,000 fibers r 4 L 400; 20,054 talc disks r 20 t 6"),
    ("table1-2", "Table 1 No. 2", (2048, 1536), "25,000 fibers r 4 L 500; 14,582 talc disks r 30 t 6"),
    ("table1-3", "Table 1 No. 3", (2048, 1536), "40,000 fibers r 4 L 300; 24,100 talc disks r 25 t 6"),
    ("demo", "Demo", (1024, 768), "table1-1's texture on a 1024 x 768 sheet"),
    ("small", "Small", (256, 192), "table1-1's texture on a 256 x 192 sheet"),
]
PRESET_NAMES = [p[0] for p in PAPER_PRESETS]

# Editable fiber (pulp) and talc parameters: key, label, default (table1-1),
# min, max, description.  Ranges are the document's (docs/DOCUMENT.md).
FIBER_FIELDS = [
    ("radius", "Radius", 4.0, 0.1, 64.0, "Fiber radius in voxels (each fiber varies it by +-15 %)"),
    ("length", "Length", 400.0, 1.0, 100000.0, "Fiber length in voxels (+-30 % per fiber)"),
    ("density", "Density", 0.03, 0.001, 1.0, "Mean material density of one fiber; densities add up"),
    ("density_spread", "Density spread", 0.5, 0.0, 1.0, "Relative spread of the fiber density"),
    ("orientation_spread_deg", "Orientation spread", 25.0, 0.0, 180.0,
     "Local random spread (degrees) about the machine direction"),
    ("tilt_deg", "Tilt", 0.8, 0.0, 45.0, "Spread of the fiber axis out of the sheet plane (degrees)"),
    ("constriction", "Constriction", 0.35, 0.0, 0.9, "Relative depth of random narrowing"),
    ("defacing", "Defacing", 0.35, 0.0, 1.0, "Share of the length with one face cut away"),
    ("fringe", "Fringe", 0.015, 0.0, 1.0, "Fibrils per voxel of fiber length"),
]
TALC_FIELDS = [
    ("radius", "Radius", 20.0, 0.1, 1000.0, "Talc disk radius in voxels"),
    ("thickness", "Thickness", 6.0, 0.1, 256.0, "Talc disk thickness in voxels"),
    ("density", "Density", 0.04, 0.001, 1.0, "Mean material density of one disk"),
    ("radius_spread", "Radius spread", 0.5, 0.0, 1.0, "Relative spread of the radius"),
    ("thickness_spread", "Thickness spread", 0.5, 0.0, 1.0, "Relative spread of the thickness"),
    ("density_spread", "Density spread", 0.5, 0.0, 1.0, "Relative spread of the density"),
]

# Curtis et al. 1997 (DESIGN 5): K and S per unit pigment amount.
PIGMENTS = {
    "quinacridone_rose": ((0.22, 1.47, 0.57), (0.05, 0.003, 0.03)),
    "indian_red": ((0.46, 1.07, 1.50), (1.28, 0.38, 0.21)),
    "cadmium_yellow": ((0.10, 0.36, 3.45), (0.97, 0.65, 0.007)),
    "hookers_green": ((1.62, 0.61, 1.64), (0.01, 0.012, 0.003)),
    "cerulean_blue": ((1.52, 0.32, 0.25), (0.06, 0.26, 0.40)),
    "burnt_umber": ((0.74, 1.54, 2.10), (0.09, 0.09, 0.004)),
    "cadmium_red": ((0.14, 1.08, 1.68), (0.77, 0.015, 0.018)),
    "brilliant_orange": ((0.13, 0.81, 3.45), (0.005, 0.009, 0.007)),
    "hansa_yellow": ((0.06, 0.21, 1.78), (0.50, 0.88, 0.009)),
    "phthalo_green": ((1.55, 0.47, 0.63), (0.01, 0.05, 0.035)),
    "french_ultramarine": ((0.86, 0.86, 0.06), (0.005, 0.005, 0.09)),
    "interference_lilac": ((0.08, 0.11, 0.07), (1.25, 0.42, 1.43)),
}
PIGMENT_NAMES = sorted(PIGMENTS)

# The palette a new scene starts with: name, sRGB color, hardness, binder, water solubility.
DEFAULT_PALETTE = [
    ("Red", (0.753, 0.157, 0.176), 0.4, 0.5, 0.0),
    ("Blue", (0.153, 0.275, 0.6), 0.6, 0.5, 0.0),
]


def clean(value, digits=6):
    """A float with ``digits`` significant digits (Blender's float32 properties
    print as 0.019999999552965164; documents should say 0.02)."""
    v = float(value)
    if not math.isfinite(v):
        raise ValueError("not a finite number: %r" % (value,))
    if v == 0.0:
        return 0.0
    return float("%.*g" % (digits, v))


def srgb_hex(rgb: Sequence[float]) -> str:
    """'#rrggbb' of an sRGB triple in [0, 1]."""
    if len(rgb) < 3:
        raise ValueError("a color needs 3 components, got %r" % (rgb,))
    return "#" + "".join("%02x" % int(round(min(1.0, max(0.0, float(c))) * 255.0)) for c in rgb[:3])


def hex_srgb(text: str):
    """(r, g, b) in [0, 1] of '#rrggbb'."""
    t = text.strip().lstrip("#")
    if len(t) != 6:
        raise ValueError("not a #rrggbb color: %r" % (text,))
    return tuple(int(t[i:i + 2], 16) / 255.0 for i in (0, 2, 4))


def _srgb_encode(linear):
    linear = min(1.0, max(0.0, linear))
    return 12.92 * linear if linear <= 0.0031308 else 1.055 * linear ** (1 / 2.4) - 0.055


def pigment_display_srgb(pigment):
    """sRGB color of a thick layer of a named pigment, or of (K, S), (KM R_inf),
    for the palette swatch."""
    k, s = PIGMENTS[pigment] if isinstance(pigment, str) else pigment
    out = []
    for kc, sc in zip(k, s):
        q = kc / max(sc, 1e-6)
        r_inf = 1.0 + q - math.sqrt(q * q + 2.0 * q)
        out.append(_srgb_encode(r_inf))
    return tuple(out)


def paper_dict(preset="table1-1", size=(512, 384), depth=6, voxel_size_mm=0.02,
               fibers: Optional[Dict] = None, talc: Optional[Dict] = None) -> Dict:
    """The document's ``paper`` object.  ``fibers`` / ``talc``: overrides of the
    preset's primitive parameters (keys of FIBER_FIELDS / TALC_FIELDS), or None."""
    if preset not in PRESET_NAMES:
        raise ValueError("paper preset %r: must be one of %s" % (preset, ", ".join(PRESET_NAMES)))
    sx, sy = (int(v) for v in size)
    if not (1 <= sx <= 32768 and 1 <= sy <= 32768):
        raise ValueError("paper size must be in [1, 32768] each, got %d x %d" % (sx, sy))
    if not 1 <= int(depth) <= 255:
        raise ValueError("paper depth must be in [1, 255], got %d" % int(depth))
    if not 0.0 < float(voxel_size_mm) <= 10.0:
        raise ValueError("voxel size must be in (0, 10] mm, got %r" % (voxel_size_mm,))
    paper = {"preset": preset, "size": [sx, sy], "depth": int(depth),
             "voxel_size_mm": clean(voxel_size_mm)}
    for key, values, fields in (("pulp", fibers, FIBER_FIELDS), ("talc", talc, TALC_FIELDS)):
        if values:
            known = {f[0] for f in fields}
            unknown = set(values) - known
            if unknown:
                raise ValueError("paper.%s: unknown field(s) %s" % (key, ", ".join(sorted(unknown))))
            paper[key] = {f[0]: clean(values[f[0]]) for f in fields if f[0] in values}
    return paper


def pencil_dict(color=None, pigment=None, hardness=0.5, binder=0.5, water_soluble=0.0,
                k=None, s=None) -> Dict:
    """A document pencil from a color (sRGB triple or '#rrggbb'), a named
    pigment, or explicit Kubelka-Munk ``k`` and ``s`` (RGB triples)."""
    if sum(x is not None for x in (color, pigment, k)) != 1 or ((k is None) != (s is None)):
        raise ValueError("a pencil needs exactly one of color, pigment, or k and s")
    out = {}
    if k is not None:
        for key, v in (("k", k), ("s", s)):
            vals = [clean(c) for c in v]
            if len(vals) != 3 or not all(0.0 <= c <= 1000.0 for c in vals):
                raise ValueError("pencil %s must be 3 numbers in [0, 1000], got %r" % (key, v))
            out[key] = vals
    elif pigment is not None:
        if pigment not in PIGMENTS:
            raise ValueError("unknown pigment %r" % (pigment,))
        out["pigment"] = pigment
    else:
        out["color"] = color if isinstance(color, str) else srgb_hex(color)
    for key, v in (("hardness", hardness), ("binder", binder), ("water_soluble", water_soluble)):
        v = clean(v)
        if not 0.0 <= v <= 1.0:
            raise ValueError("pencil %s must be in [0, 1], got %r" % (key, v))
        out[key] = v
    return out


def used_pencils(operations: Sequence[Dict]) -> List[str]:
    """Names of the pencils the operations use, in first-use order."""
    seen = []
    for op in operations:
        name = op.get("pencil")
        if op.get("tool") == "pencil" and name is not None and name not in seen:
            seen.append(name)
    return seen


def build_document(paper: Dict, seed: int, pencils: Dict[str, Dict], operations: Sequence[Dict],
                   only_used=True) -> Dict:
    """A whole drawing document.  ``pencils``: every pencil known (palette and
    pencils from foreign materials); only those the operations use are kept
    unless ``only_used`` is False.  A stroke with an unknown pencil is an error."""
    if not 0 <= int(seed) <= 2 ** 53 - 1:
        raise ValueError("seed must be in [0, 2^53 - 1], got %r" % (seed,))
    names = used_pencils(operations)
    missing = [n for n in names if n not in pencils]
    if missing:
        raise ValueError("strokes use pencil(s) not in the palette: %s" % ", ".join(missing))
    keep = names if only_used else list(pencils)
    doc = {"format": FORMAT, "seed": int(seed), "paper": dict(paper)}
    if keep:
        doc["pencils"] = {n: dict(pencils[n]) for n in keep}
    doc["operations"] = [dict(op) for op in operations]
    return doc


def dumps(doc: Dict) -> str:
    return json.dumps(doc, separators=(",", ":"), allow_nan=False)


def normalized(doc: Dict) -> Dict:
    """The document as the solver will store it (a JSON round trip)."""
    return json.loads(json.dumps(doc, allow_nan=False))


def paper_only(doc: Dict) -> Dict:
    """The document without operations (and without pencils): the blank sheet."""
    return {"format": FORMAT, "seed": doc.get("seed", 1), "paper": doc.get("paper", {}), "operations": []}


class BakePlan:
    """What a bake has to do: ``kind`` is 'full', 'continue' or 'none'.

    ``document``: for 'full' the whole document; for 'continue' a document of
    the new operations only (with the same seed, paper and the pencils they
    use), to be given to continue_drawing.  ``reason`` says why in words.
    """

    def __init__(self, kind, document, new_operations, total_operations, reason):
        self.kind = kind
        self.document = document
        self.new_operations = new_operations
        self.total_operations = total_operations
        self.reason = reason

    def __repr__(self):
        return "BakePlan(%s, %d new of %d: %s)" % (self.kind, self.new_operations,
                                                   self.total_operations, self.reason)


def plan_bake(baked: Optional[Dict], new: Dict) -> BakePlan:
    """Compare the canvas's document ``baked`` (None: no canvas) with ``new``."""
    new = normalized(new)
    ops = new.get("operations", [])
    if baked is None:
        return BakePlan("full", new, len(ops), len(ops), "first bake")
    baked = normalized(baked)
    if baked.get("seed", 1) != new.get("seed", 1):
        return BakePlan("full", new, len(ops), len(ops), "the seed changed")
    if baked.get("paper", {}) != new.get("paper", {}):
        return BakePlan("full", new, len(ops), len(ops), "the paper changed")
    old_ops = baked.get("operations", [])
    if len(old_ops) > len(ops) or ops[:len(old_ops)] != old_ops:
        return BakePlan("full", new, len(ops), len(ops), "strokes were removed or changed")
    old_pencils = baked.get("pencils", {})
    new_pencils = new.get("pencils", {})
    for name in sorted(set(old_pencils) & set(new_pencils)):
        if old_pencils[name] != new_pencils[name]:
            return BakePlan("full", new, len(ops), len(ops), "pencil '%s' changed" % name)
    tail = ops[len(old_ops):]
    if not tail:
        return BakePlan("none", None, 0, len(ops), "nothing new since the last bake")
    cont = {"format": FORMAT, "seed": new.get("seed", 1), "paper": new.get("paper", {})}
    names = used_pencils(tail)
    if names:
        cont["pencils"] = {n: new_pencils[n] for n in names}
    cont["operations"] = tail
    return BakePlan("continue", cont, len(tail), len(ops),
                    "%d new stroke%s" % (len(tail), "" if len(tail) == 1 else "s"))


# -- imported documents --------------------------------------------------------

PENCIL_DEFAULTS = {"hardness": 0.5, "binder": 0.5, "water_soluble": 0.0}


def paper_settings(paper: Dict) -> Dict:
    """What the sidebar can show of a document's paper: preset, size, depth,
    voxel size, seed-free; fiber / talc overrides (None when absent)."""
    preset = paper.get("preset", "table1-1")
    size = next((p[2] for p in PAPER_PRESETS if p[0] == preset), (2048, 1536))
    fiber_keys = {f[0] for f in FIBER_FIELDS}
    talc_keys = {f[0] for f in TALC_FIELDS}
    return {"preset": preset, "size": tuple(paper.get("size", size)), "depth": paper.get("depth", 6),
            "voxel_size_mm": paper.get("voxel_size_mm", 0.02),
            "fibers": {k: v for k, v in paper.get("pulp", {}).items() if k in fiber_keys} or None,
            "talc": {k: v for k, v in paper.get("talc", {}).items() if k in talc_keys} or None}


def merge_paper(model: Dict, imported: Optional[Dict]) -> Dict:
    """The imported paper, verbatim (it may hold fields the sidebar does not
    show), while the sidebar still says the same; else the sidebar's paper."""
    if imported is None:
        return model
    s = paper_settings(imported)
    try:
        projected = paper_dict(s["preset"], s["size"], s["depth"], s["voxel_size_mm"],
                               fibers=s["fibers"], talc=s["talc"])
    except ValueError:
        return model
    if normalized(projected) == normalized(_model_without_defaults(model, s)):
        return dict(imported)
    return model


def _model_without_defaults(model, s):
    # The sidebar writes every fiber / talc field when "custom" is on; the
    # imported paper may give only some: compare only those.
    m = dict(model)
    for key, given in (("pulp", s["fibers"]), ("talc", s["talc"])):
        if key in m and given:
            m[key] = {k: v for k, v in m[key].items() if k in given}
    return m


def pencil_equivalent(a: Dict, b: Dict) -> bool:
    """Two document pencils that draw the same (defaults filled in)."""
    def full(p):
        q = dict(PENCIL_DEFAULTS)
        q.update(p)
        if "color" in q:
            q["color"] = q["color"].lower()
        return normalized(q)
    return full(a) == full(b)
