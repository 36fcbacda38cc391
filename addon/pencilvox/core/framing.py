# SPDX-License-Identifier: GPL-3.0-or-later
"""Camera, sun and resolution math of the render presets (ARCHITECTURE 6). No bpy.

Coordinates are Blender's, in metres: the sheet covers
[0, size_x * vs] x [0, size_y * vs] in x, y with z up (voxel i spans
[i, i + 1) * vs).  The scan camera looks straight down (-z) with image-up = +y,
so scanline 0 of the image is the far edge y = max, like the native preview.
"""
import math
import re
from dataclasses import dataclass
from typing import Optional, Tuple

from . import facts

DEFAULT_WIDTH = 800          # the UI's default image width
DEFAULT_MAX_WIDTH = 1600     # batch default: 1 px per column, at most this wide

# The render presets and defaults: data/render_options.json, shared with the
# CLI and the native preview (whose default sun is the scan preset's).
_RENDER = facts.load("render_options")
_PRESET = {p["name"]: p for p in _RENDER["presets"]}
_OPTION = {o["name"]: o for o in _RENDER["options"]}
PRESETS = tuple(_PRESET)
# name, label, description of each preset (the sidebar's list)
PRESET_LABELS = [(p["name"], p["label"], p["description"]) for p in _RENDER["presets"]]
# Scanner-like key light for "scan", grazing light for "raking" (5-15 degrees).
SCAN_SUN_ELEVATION_DEG = _PRESET["scan"]["sun_elevation_deg"]
RAKING_SUN_ELEVATION_DEG = _PRESET["raking"]["sun_elevation_deg"]
# Light from the upper left of the image (-x, +y): the convention of drawings.
DEFAULT_SUN_AZIMUTH_DEG = _RENDER["sun_azimuth_deg"]

# "desk": the sheet on a desk in a small 3D scene, seen by a perspective
# camera from the front, DESK_CAMERA_ELEVATION_DEG above the desk.
DESK_SUN_ELEVATION_DEG = _PRESET["desk"]["sun_elevation_deg"]
DESK_CAMERA_ELEVATION_DEG = 40.0
DESK_LENS_MM = 50.0
DESK_SENSOR_MM = 36.0
DESK_MARGIN = 1.5            # the frame is this many sheet widths wide
# Batch renders: default Cycles samples and volume bounces (README, budget:
# the pumpkin at 800 x 600 within 120 s on 2 cores).
DEFAULT_SAMPLES = _OPTION["samples"]["default"]
VOLUME_BOUNCES = _OPTION["volume-bounces"]["default"]
# Sun irradiance on the sheet plane, as a fraction of the calibrated pi (a
# white Lambertian plane = 1.0).  At 10 degrees the sunlit flanks of fibers
# get up to ~3x the plane's irradiance: at 1.0 about half of a raking image
# of table1-1 paper (2 px per voxel, after the reconstruction filter) is
# clipped white; at 0.7, 13 %, with a mean of 0.87 sRGB (examples/paper).
PRESET_IRRADIANCE = {name: p["irradiance"] for name, p in _PRESET.items()}
MAX_SIDE = _OPTION["resolution"]["max"]


def parse_resolution(text: str) -> Tuple[int, Optional[int]]:
    """'320x240' -> (320, 240); '320' -> (320, None) (height from the sheet)."""
    m = re.fullmatch(r"\s*(\d+)\s*(?:[xX]\s*(\d+)\s*)?", str(text))
    if not m:
        raise ValueError("resolution must be WxH or W (e.g. 320x240), got %r" % (text,))
    w = int(m.group(1))
    h = int(m.group(2)) if m.group(2) is not None else None
    for v in (w, h):
        if v is not None and not (1 <= v <= MAX_SIDE):
            raise ValueError("resolution sides must be in 1..%d, got %r" % (MAX_SIDE, text))
    return w, h


def render_resolution(size_x: int, size_y: int, width: Optional[int] = None,
                      height: Optional[int] = None) -> Tuple[int, int]:
    """Image size in the sheet's aspect ratio.

    Only a width -> height = round(width * sy / sx); nothing -> one pixel per
    column, at most DEFAULT_MAX_WIDTH wide (what the CLI's ``render`` documents).
    Only a height -> width from it. Both -> as given (see ``aspect_error``).
    """
    if size_x <= 0 or size_y <= 0:
        raise ValueError("sheet size must be positive, got %r x %r" % (size_x, size_y))
    if width is not None and height is not None:
        return int(width), int(height)
    if width is None and height is not None:
        return max(1, int(round(height * size_x / size_y))), int(height)
    w = int(width) if width is not None else min(int(size_x), DEFAULT_MAX_WIDTH)
    return w, max(1, int(round(w * size_y / size_x)))


def aspect_error(size_x: int, size_y: int, res_x: int, res_y: int) -> float:
    """Relative difference between image and sheet aspect ratios."""
    return abs((res_x / res_y) / (size_x / size_y) - 1.0)


@dataclass
class CameraFraming:
    location: Tuple[float, float, float]
    rotation_euler: Tuple[float, float, float]
    ortho_scale: float
    clip_start: float
    clip_end: float
    sensor_fit: str = "HORIZONTAL"  # ortho_scale spans the image width


def scan_camera(size_x: int, size_y: int, size_z: int, voxel_size_m: float) -> CameraFraming:
    """Orthographic top-down camera: centre (W vs / 2, H vs / 2), ortho_scale = W vs.

    The camera sits one sheet-width above the top of the canvas; the clip range
    is set around it, because Blender's default clip_start (0.1 m) is larger
    than a real-size sheet (a few mm) and would clip it away.
    """
    if voxel_size_m <= 0:
        raise ValueError("voxel size must be positive")
    w = size_x * voxel_size_m
    h = size_y * voxel_size_m
    top = max(size_z, 1) * voxel_size_m
    above = max(w, h)
    z = top + above
    return CameraFraming(
        location=(w / 2.0, h / 2.0, z),
        rotation_euler=(0.0, 0.0, 0.0),
        ortho_scale=w,
        clip_start=above * 0.01,
        clip_end=z + above * 10.0,
    )


def sun_direction(elevation_deg: float, azimuth_deg: float) -> Tuple[float, float, float]:
    """Unit vector from the sheet towards the sun.

    azimuth: degrees counter-clockwise from +x seen from above (0 = light from
    the +x side, 90 = from the far edge +y); elevation above the sheet plane.
    """
    el = math.radians(elevation_deg)
    az = math.radians(azimuth_deg)
    return (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))


def sun_rotation_euler(elevation_deg: float, azimuth_deg: float) -> Tuple[float, float, float]:
    """XYZ Euler angles of a sun lamp (it shines along its local -z) for that light.

    R = Rz(az) Ry(90 deg - el) maps local +z onto ``sun_direction``.
    """
    if not (0.0 < elevation_deg <= 90.0):
        raise ValueError("sun elevation must be in (0, 90] degrees, got %r" % (elevation_deg,))
    return (0.0, math.radians(90.0 - elevation_deg), math.radians(azimuth_deg))


def sun_strength_for(elevation_deg: float, irradiance: float) -> float:
    """Sun strength giving ``irradiance`` on the sheet plane (Lambert's cosine)."""
    return irradiance / math.sin(math.radians(elevation_deg))


@dataclass
class DeskFraming:
    location: Tuple[float, float, float]
    rotation_euler: Tuple[float, float, float]
    lens_mm: float
    sensor_mm: float
    clip_start: float
    clip_end: float
    desk_size: float          # side of the desk plane, metres, centred on the sheet


def desk_camera(size_x: int, size_y: int, voxel_size_m: float,
                elevation_deg: float = DESK_CAMERA_ELEVATION_DEG,
                margin: float = DESK_MARGIN) -> DeskFraming:
    """Perspective camera in front of the sheet (-y side) looking at its centre.

    A camera with Euler (theta, 0, 0) looks along (0, sin theta, -cos theta):
    theta = 90 deg - elevation aims it down at the sheet from the front.  The
    distance fits ``margin`` sheet widths into the horizontal field of view.
    """
    if voxel_size_m <= 0:
        raise ValueError("voxel size must be positive")
    if not (0.0 < elevation_deg < 90.0):
        raise ValueError("camera elevation must be in (0, 90) degrees, got %r" % (elevation_deg,))
    w, h = size_x * voxel_size_m, size_y * voxel_size_m
    half_fov = math.atan(DESK_SENSOR_MM / 2.0 / DESK_LENS_MM)
    dist = (margin * max(w, h) / 2.0) / math.tan(half_fov)
    el = math.radians(elevation_deg)
    loc = (w / 2.0, h / 2.0 - dist * math.cos(el), dist * math.sin(el))
    return DeskFraming(location=loc, rotation_euler=(math.radians(90.0 - elevation_deg), 0.0, 0.0),
                       lens_mm=DESK_LENS_MM, sensor_mm=DESK_SENSOR_MM,
                       clip_start=dist * 0.01, clip_end=dist * 20.0, desk_size=8.0 * max(w, h))


def preset_sun_elevation(preset: str) -> float:
    if preset == "scan":
        return SCAN_SUN_ELEVATION_DEG
    if preset == "raking":
        return RAKING_SUN_ELEVATION_DEG
    if preset == "desk":
        return DESK_SUN_ELEVATION_DEG
    raise ValueError("unknown preset %r (one of: %s)" % (preset, ", ".join(PRESETS)))


def preset_irradiance(preset: str) -> float:
    """Sun irradiance factor of a preset (see PRESET_IRRADIANCE)."""
    try:
        return PRESET_IRRADIANCE[preset]
    except KeyError:
        raise ValueError("unknown preset %r (one of: %s)" % (preset, ", ".join(PRESETS)))
