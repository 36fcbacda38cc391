# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper color transfer function and the pigment mapping (ARCHITECTURE 6). No bpy.

These numbers drive the node groups "Pencilvox Paper" and "Pencilvox Pigment"
that shading.py builds; ``paper_optical_depth`` computes in plain Python what
the paper group computes per shading point, so tests can check the numbers.

Paper transfer function
-----------------------
occupancy = pulp + talc (trilinearly interpolated by Cycles, *then* mapped),

    ramp = smoothstep(occupancy; t + RAMP_START, t + RAMP_START + RAMP_WIDTH)
    tau  = SOLID_DENSITY * ramp + LOOSE_DENSITY * occupancy   (per voxel)
    sigma_s = tau / voxel_size_m,   sigma_a = ratio_rgb * sigma_s

with t the file's ``pencilvox_solid_threshold`` (0.5), the smoothstep of
Blender's Map Range node, and ratio_rgb = 3/8 K/S of the paper color taken as
the reflectance R_inf of a thick stack (Kubelka-Munk, optics.py).  Defaults:
ramp from 0.5 to 0.7, 32 per voxel when solid, 0.3 per voxel per unit
occupancy everywhere, isotropic.  The material also sets its volume step rate
to VOLUME_STEP_RATE (0.75 voxel).

Why these values (renders of a table1-1 sheet at 2 px per voxel, raking sun
at 10 degrees, and of examples/strokes_demo.json, scan):

* A linear map (the old sigma_s = 2 (pulp + talc) / vs) lets light into the
  top two or three layers: the relief of 1-3 voxels is smeared and the sheet
  renders near-white and flat.  Mapping the *interpolated* occupancy through
  a steep ramp turns the sheet into an iso-surface, which shades like one.
* Where the ramp sits matters more than its steepness.  The top paper layer
  is mostly fibrils and talc edges at occupancy 0.3-0.5 (55 % of its voxels)
  and 89 % of the pigment a pencil lays down sits in the top *solid* voxel of
  its column (paper occupancy 0.5-0.7).  A ramp centred on the threshold
  (0.3 to 0.7) makes that fringe opaque: the visible surface is the fairly
  uniform 0.35 level, relief is weak, and the paper scatters in front of the
  pigment, so a red pencil renders pale pink (band mean sRGB ~ (0.96, 0.84,
  0.86) at pressure 0.5, pencils with S = 1, 32 per voxel).  Starting the
  ramp *at* the threshold puts the optical surface on the solver's own
  surface (the height field of the pencil model): fibers read as ridges with
  shadowed pits between them and the pigment sits on the paper instead of
  inside its scattering (same band ~ (1.0, 0.67, 0.72) with S = 1 pencils,
  ~ (0.99, 0.43, 0.47) with the solver's current S = 4).
  A ramp 0.2 wide (0.5 to 0.7) gave crisper highlights than 0.4 (0.5 to 0.9);
  both show the relief.
* Once the solid part is optically thick per voxel the density barely
  changes the look: 16, 32 and 64 per voxel give the same relief, the
  denser a little brighter (less light lost below the surface).  3 and 8 (the
  old value range) visibly blur it.  32 it is: a mean free path of 1/32
  voxel, a surface.  (Real 80 g/m^2 paper is optically thinner inside, but
  at 20 um voxels its fiber surfaces are what raking light shows.)
* The loose term keeps fibrils and sub-threshold talc faintly visible and
  gives the pits a little haze; 0.3 is small enough not to bury pigment.
* Cycles marches a volume in steps of one voxel and takes the density as
  constant over a step, which jitters a sharp surface by up to a voxel (and
  lifts it: the sheet renders brighter, the pits shallower).  The step is
  also what the render time is made of.  Measured (raking, 2 px per voxel,
  filtered): step 1 voxel: relief std 0.096, 1.0x time; 0.75: 0.104, 1.25x;
  0.5: 0.110, 1.85x.  0.75 keeps most of the relief at 2/3 of the cost of
  0.5 (``mat.cycles.volume_step_rate``; the scene's rate multiplies it).
* Paper whiteness needs many volume bounces (the scattering is nearly
  conservative): bare white paper renders 0.93 linear in the scan preset at
  16 bounces and 1.19 at 64 or 256 before the tint calibration below
  (scene_setup.py); the default is 64.
* The tint is calibrated (tint_response_curve): Cycles' volumetric paper,
  seen from straight above, is brighter than the Kubelka-Munk R_inf of its
  coefficients, so the material computes its tint from the color that
  renders the look's own color, measured per look by
  scripts/calibrate-paper-looks.py (data/paper_looks.json
  "cycles_response").

Paper looks (PAPER_LOOKS, from data/paper_looks.json, which the native
preview compiles in: one definition for both).  Each is a whole transfer
function, color = linear R_inf of a thick stack:
  white drawing paper (0.92, 0.91, 0.88), sRGB ~ #f6f5f1, the values above
  brown (kraft) paper (0.45, 0.30, 0.17), sRGB ~ #b39573, white's transfer
      function in brown (the model paper's figure 12a: same volume)
  washi (unbleached)  (0.88, 0.84, 0.72), sRGB ~ #f1ecdd, a soft ramp from
      0.1 below the threshold over 0.4, 16 per voxel solid, 0.8 loose:
      translucent fibers with a soft edge (figure 13: the same volume,
      other rendering parameters)

Pigment
-------
sigma_a = K_SCALE * Strength * pigment_k / vs, sigma_s = S_SCALE * Strength *
pigment_s / vs with K_SCALE = 0.5 and S_SCALE = 4/3 (Kubelka-Munk K = 2
sigma_a, S = 3/4 sigma_s, one voxel as the unit thickness; optics.py).
"""
from dataclasses import dataclass
from typing import Dict, List, Sequence, Tuple

import numpy as np

from . import facts, optics

PAPER_GROUP = "Pencilvox Paper"
PIGMENT_GROUP = "Pencilvox Pigment"
# Bump when the inside of a group changes: an older group in a .blend is rebuilt.
GROUP_VERSION = 1

# The paper looks and the pigment scales: one definition shared with the
# native preview (data/paper_looks.json, which native/core compiles in).
LOOKS_FILE = facts.path("paper_looks")


@dataclass(frozen=True)
class PaperLook:
    """A paper color transfer function (data/paper_looks.json)."""
    name: str
    label: str
    description: str
    color: Tuple[float, float, float]   # linear R_inf of a thick stack
    ramp_start: float
    ramp_width: float
    solid_density: float
    loose_density: float
    # Cycles' measured response of a thick bare stack in the scan preset:
    # (tint color fed to the material, rendered linear value) pairs, one per
    # channel and probe (scripts/calibrate-paper-looks.py); empty: none.
    cycles_response: Tuple[Tuple[float, float], ...] = ()


def _load_looks():
    data = facts.load("paper_looks")    # (read and format-checked there)
    looks = {}
    for entry in data["looks"]:
        looks[entry["name"]] = PaperLook(
            name=entry["name"], label=entry["label"], description=entry["description"],
            color=tuple(float(c) for c in entry["color"]),
            ramp_start=float(entry["ramp_start"]), ramp_width=float(entry["ramp_width"]),
            solid_density=float(entry["solid_density"]),
            loose_density=float(entry["loose_density"]),
            cycles_response=tuple((float(a), float(b)) for a, b in entry.get("cycles_response", ())))
    return data, looks


_LOOKS_DATA, PAPER_LOOKS = _load_looks()
DEFAULT_PAPER = "white"

DEFAULT_SOLID_THRESHOLD = float(_LOOKS_DATA["default_solid_threshold"])  # docs/FILE_FORMAT.md
# The white look's transfer function: the defaults of the group's inputs.
RAMP_START = PAPER_LOOKS[DEFAULT_PAPER].ramp_start        # the ramp starts this far above the threshold
RAMP_WIDTH = PAPER_LOOKS[DEFAULT_PAPER].ramp_width        # ... and rises over this much occupancy
SOLID_DENSITY = PAPER_LOOKS[DEFAULT_PAPER].solid_density  # optical depth per voxel of solid paper
LOOSE_DENSITY = PAPER_LOOKS[DEFAULT_PAPER].loose_density  # per voxel per unit occupancy, everywhere
PIGMENT_K_SCALE = float(_LOOKS_DATA["pigment_k_scale"])   # = optics.PIGMENT_K_SCALE (checked by tests)
PIGMENT_S_SCALE = float(_LOOKS_DATA["pigment_s_scale"])
ANISOTROPY = 0.0
VOLUME_STEP_RATE = 0.75         # material volume step, in voxels

# Paper color = target reflectance (linear RGB) of a thick stack of the paper.
PAPER_PRESETS: Dict[str, Tuple[float, float, float]] = {
    name: look.color for name, look in PAPER_LOOKS.items()}
PAPER_LABELS = {name: (look.label, look.description) for name, look in PAPER_LOOKS.items()}


def paper_look(name: str) -> PaperLook:
    try:
        return PAPER_LOOKS[name]
    except KeyError:
        raise ValueError("unknown paper look %r (one of: %s)"
                         % (name, ", ".join(sorted(PAPER_LOOKS))))


def paper_preset(name: str) -> Tuple[float, float, float]:
    try:
        return PAPER_PRESETS[name]
    except KeyError:
        raise ValueError("unknown paper color %r (one of: %s)"
                         % (name, ", ".join(sorted(PAPER_PRESETS))))


def tint_response_curve(look) -> List[Tuple[float, float]]:
    """The Cycles tint calibration of a look as curve points (x, y): paper of
    color x (the look's R_inf, what the preview shows) renders x when the
    material's tint is computed from color y.

    Why: seen from straight above, Cycles' volumetric paper is brighter than
    the Kubelka-Munk R_inf of its coefficients (multiple scattering in a
    medium leaves it preferentially along the normal: ~1.2x for white paper,
    which would render 1.16 for its 0.92), and by a factor that falls with
    absorption.  The measured response (look.cycles_response) is inverted
    here, so both renderers show the look's own color on bare paper.  Without
    a response the tint is the color itself (the identity).
    """
    pairs = sorted(set(look.cycles_response), key=lambda p: p[1])
    if not pairs:
        return [(0.0, 0.0), (1.0, 1.0)]
    points = [(0.0, 0.0)]
    for tint, rendered in pairs:      # monotone: a darker tint renders darker
        if rendered > points[-1][0] and tint > points[-1][1]:
            points.append((rendered, tint))
    inside = [p for p in points if p[0] < 1.0]
    if len(points) > len(inside):     # a probe renders brighter than 1: cut there
        (x0, y0), (x1, y1) = inside[-1], points[len(inside)]
        inside.append((1.0, y0 + (1.0 - x0) * (y1 - y0) / (x1 - x0)))
    elif len(inside) > 1:             # brighter than any probe: extend the last slope
        (x0, y0), (x1, y1) = inside[-2], inside[-1]
        inside.append((1.0, min(1.0, y1 + (1.0 - x1) * (y1 - y0) / (x1 - x0))))
    return inside


def cycles_tint_color(look, rgb: Sequence[float]) -> Tuple[float, float, float]:
    """The color the Cycles tint is computed from for paper of color ``rgb``
    (piecewise linear in tint_response_curve, as the material's curve node)."""
    xs, ys = zip(*tint_response_curve(look))
    return tuple(float(v) for v in np.interp(np.clip(np.asarray(rgb, dtype=float), 0.0, 1.0), xs, ys))


def smoothstep(x: float, lo: float, hi: float) -> float:
    """Blender's Map Range SMOOTHSTEP to [0, 1] (clamped): t = (x-lo)/(hi-lo), t^2 (3 - 2t)."""
    if hi <= lo:
        return 1.0 if x >= hi else 0.0
    t = min(max((x - lo) / (hi - lo), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


def ramp_range(threshold: float = DEFAULT_SOLID_THRESHOLD, start: float = RAMP_START,
               width: float = RAMP_WIDTH) -> Tuple[float, float]:
    """(From Min, From Max) of the paper group's Map Range node."""
    return threshold + start, threshold + start + width


def paper_optical_depth(occupancy: float, threshold: float = DEFAULT_SOLID_THRESHOLD,
                        start: float = RAMP_START, width: float = RAMP_WIDTH,
                        solid: float = SOLID_DENSITY, loose: float = LOOSE_DENSITY) -> float:
    """Scattering optical depth per voxel of paper at this occupancy (what the node group computes)."""
    lo, hi = ramp_range(threshold, start, width)
    return solid * smoothstep(occupancy, lo, hi) + loose * occupancy


def look_optical_depth(look, occupancy: float,
                       threshold: float = DEFAULT_SOLID_THRESHOLD) -> float:
    """``paper_optical_depth`` with a look's transfer function (a PaperLook or its name)."""
    look = paper_look(look) if isinstance(look, str) else look
    return paper_optical_depth(occupancy, threshold, look.ramp_start, look.ramp_width,
                               look.solid_density, look.loose_density)


def paper_sigma_s(occupancy: float, voxel_size_m: float, **kw) -> float:
    """Cycles Volume Scatter density (per metre) of the paper."""
    return optics.per_voxel_to_density(paper_optical_depth(occupancy, **kw), voxel_size_m)


def pigment_coefficients(k: Sequence[float], s: Sequence[float], voxel_size_m: float,
                         strength: float = 1.0) -> Tuple[Tuple[float, ...], Tuple[float, ...]]:
    """(sigma_a, sigma_s) per metre of a voxel with pigment_k = k, pigment_s = s."""
    f = optics.per_voxel_to_density(strength, voxel_size_m)
    return (tuple(optics.PIGMENT_K_SCALE * f * float(c) for c in k),
            tuple(optics.PIGMENT_S_SCALE * f * float(c) for c in s))


# Blender keeps at most 63 characters of a socket description.
MAX_DESCRIPTION = 63


@dataclass(frozen=True)
class SocketSpec:
    name: str
    kind: str            # "float", "color", "vector", "shader"
    default: object = None
    min: float = None
    max: float = None
    description: str = ""


PAPER_INPUTS: List[SocketSpec] = [
    SocketSpec("Occupancy", "float", 0.0, 0.0, 1.0,
               "Paper occupancy at the shading point: pulp + talc"),
    SocketSpec("Paper Color", "color", PAPER_PRESETS[DEFAULT_PAPER] + (1.0,), None, None,
               "Reflectance of a thick stack of this paper (linear RGB)"),
    SocketSpec("Solid Threshold", "float", DEFAULT_SOLID_THRESHOLD, 0.0, 1.0,
               "Occupancy of a solid voxel (file's pencilvox_solid_threshold)"),
    SocketSpec("Ramp Start", "float", RAMP_START, -1.0, 1.0,
               "The smoothstep starts this far above the solid threshold"),
    SocketSpec("Ramp Width", "float", RAMP_WIDTH, 0.0, 1.0,
               "The smoothstep rises from 0 to 1 over this much occupancy"),
    SocketSpec("Solid Density", "float", SOLID_DENSITY, 0.0, 1000.0,
               "Scattering optical depth per voxel of solid paper"),
    SocketSpec("Loose Density", "float", LOOSE_DENSITY, 0.0, 1000.0,
               "Optical depth per voxel per unit occupancy, at any occupancy"),
    SocketSpec("Anisotropy", "float", ANISOTROPY, -1.0, 1.0,
               "Henyey-Greenstein anisotropy of the paper's scattering"),
    SocketSpec("Inverse Voxel Size", "float", 1.0, 0.0, 1e9,
               "1 / voxel size (1/m): optical depth per voxel to Cycles density"),
]
PAPER_OUTPUTS: List[SocketSpec] = [
    SocketSpec("Volume", "shader"),
    SocketSpec("Scattering", "float", description="sigma_s of the paper, per metre"),
]

PIGMENT_INPUTS: List[SocketSpec] = [
    SocketSpec("K", "vector", (0.0, 0.0, 0.0), 0.0, 1e6,
               "Kubelka-Munk absorption of the voxel: the pigment_k grid"),
    SocketSpec("S", "vector", (0.0, 0.0, 0.0), 0.0, 1e6,
               "Kubelka-Munk scattering of the voxel: the pigment_s grid"),
    SocketSpec("K Scale", "float", optics.PIGMENT_K_SCALE, 0.0, 1000.0,
               "sigma_a per voxel = K Scale x K (0.5: K = 2 sigma_a)"),
    SocketSpec("S Scale", "float", optics.PIGMENT_S_SCALE, 0.0, 1000.0,
               "sigma_s per voxel = S Scale x S (4/3: S = 3/4 sigma_s)"),
    SocketSpec("Strength", "float", 1.0, 0.0, 1000.0, "Multiplier on K and S"),
    SocketSpec("Inverse Voxel Size", "float", 1.0, 0.0, 1e9,
               "1 / voxel size (1/m): optical depth per voxel to Cycles density"),
]
PIGMENT_OUTPUTS: List[SocketSpec] = [SocketSpec("Volume", "shader")]


def input_names(specs: Sequence[SocketSpec]) -> List[str]:
    return [s.name for s in specs]
