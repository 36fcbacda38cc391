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
import re
from typing import Dict, List, Optional, Sequence

from . import facts

FORMAT = "pencilvox.drawing/1"

# The paper's fields and presets and the named pigments: data/*.json, shared
# with the core (core/facts.py).
_PAPER = facts.load("paper_presets")


def _field_tuple(f):
    """(key, label, default, sidebar min, max, description) of a field of
    data/paper_presets.json."""
    lo = f.get("ui_min", f["min"])
    return (f["key"], f["label"], f["default"], lo, f["max"], f["description"])


# name, label, sheet size of the preset, description (docs/DOCUMENT.md)
PAPER_PRESETS = [(p["name"], p["label"], tuple(p["size"]), p["description"]) for p in _PAPER["presets"]]

PRESET_NAMES = [p[0] for p in PAPER_PRESETS]
DEFAULT_PRESET = _PAPER["default_preset"]
# Editable fiber (pulp) and talc parameters: key, label, default (the
# document's, which table1-1 keeps), min, max, description.
FIBER_FIELDS = [_field_tuple(f) for f in _PAPER["pulp_fields"]]
TALC_FIELDS = [_field_tuple(f) for f in _PAPER["talc_fields"]]
# The sheet's fields as the document checks them: key -> the field.
SHEET_FIELDS = {f["key"]: f for f in _PAPER["sheet_fields"]}
# The voxel size a preset sets (the paper sizes A6 to A3), else the sheet's default.
PRESET_VOXEL_SIZES = {p["name"]: p.get("voxel_size_mm", SHEET_FIELDS["voxel_size_mm"]["default"])
                      for p in _PAPER["presets"]}

# Curtis et al. 1997 (ARCHITECTURE 5): K and S per unit pigment amount.
PIGMENTS = {p["name"]: (tuple(p["k"]), tuple(p["s"])) for p in facts.load("pigments")["pigments"]}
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


def _check_sheet(key, value, what=None):
    """ValueError unless ``value`` lies in the range of the sheet field ``key``."""
    f = SHEET_FIELDS[key]
    lo_ok = value > f["min"] if f.get("min_exclusive") else value >= f["min"]
    if not (lo_ok and value <= f["max"]):
        raise ValueError("paper %s%s must be in %s%g, %g], got %r"
                         % (key, " (%s)" % what if what else "", "(" if f.get("min_exclusive") else "[",
                            f["min"], f["max"], value))


def paper_dict(preset="table1-1", size=(512, 384), depth=6, voxel_size_mm=0.02,
               fibers: Optional[Dict] = None, talc: Optional[Dict] = None) -> Dict:
    """The document's ``paper`` object.  ``fibers`` / ``talc``: overrides of the
    preset's primitive parameters (keys of FIBER_FIELDS / TALC_FIELDS), or None."""
    if preset not in PRESET_NAMES:
        raise ValueError("paper preset %r: must be one of %s" % (preset, ", ".join(PRESET_NAMES)))
    sx, sy = (int(v) for v in size)
    _check_sheet("size", sx, "width")
    _check_sheet("size", sy, "height")
    _check_sheet("depth", int(depth))
    # (the value the document will say: the panel's float32 0.015 is 0.0149999996)
    _check_sheet("voxel_size_mm", clean(voxel_size_mm))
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


# -- the solver's messages in the sidebar's words -------------------------------

# The solver names what to change as the document and the CLI call it; the
# add-on's artist changes it in the sidebar or the preferences.
CLI_MEMORY_HINT = "(raise it with --max-memory)"
ADDON_MEMORY_HINT = "(raise Memory limit in Preferences > Add-ons > Pencilvox, or make the sheet smaller)"
# The memory guard's words (core/memory_estimate.h): what a refused bake
# says it passed and what to change, as the panel and the preferences say it.
ADDON_MEMORY_LIMIT_NAME = "the Memory limit of"
ADDON_MEMORY_ADVICE = ("use a larger Voxel size (Paper panel, mm), a smaller Size (Paper panel, voxels), "
                       "or raise Memory limit in Preferences > Add-ons > Pencilvox")
PANEL_NAMES = {"paper.voxel_size_mm": "Voxel size (Paper panel, mm)",
               "paper.size": "Size (Paper panel, voxels)",
               "paper.depth": "Depth (Paper panel)"}


def in_panel_words(message):
    """A solver message as the add-on says it: the setting to change named as
    the sidebar (or the add-on's preferences) calls it."""
    text = str(message).replace(CLI_MEMORY_HINT, ADDON_MEMORY_HINT)
    for path, name in PANEL_NAMES.items():
        text = re.sub(r"(?<![\w.])%s(?![\w])" % re.escape(path), name, text)
    if text.startswith("paper: a ") and ADDON_MEMORY_HINT in text:
        text = "Paper: a " + text[len("paper: a "):]
    return text


def paper_settings(paper: Dict) -> Dict:
    """What the sidebar can show of a document's paper: preset, size, depth,
    voxel size, seed-free; fiber / talc overrides (None when absent)."""
    preset = paper.get("preset", DEFAULT_PRESET)
    size = next((p[2] for p in PAPER_PRESETS if p[0] == preset), tuple(SHEET_FIELDS["size"]["default"]))
    fiber_keys = {f[0] for f in FIBER_FIELDS}
    talc_keys = {f[0] for f in TALC_FIELDS}
    return {"preset": preset, "size": tuple(paper.get("size", size)),
            "depth": paper.get("depth", SHEET_FIELDS["depth"]["default"]),
            "voxel_size_mm": paper.get("voxel_size_mm", PRESET_VOXEL_SIZES.get(preset, SHEET_FIELDS["voxel_size_mm"]["default"])),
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
