# SPDX-License-Identifier: GPL-3.0-or-later
import math

import pytest

from pencilvox.core import framing


def test_parse_resolution():
    assert framing.parse_resolution("320x240") == (320, 240)
    assert framing.parse_resolution(" 320 X 240 ") == (320, 240)
    assert framing.parse_resolution("320") == (320, None)
    for bad in ("", "x240", "320x", "0x10", "-3x4", "3.5x2", "99999x2", "wide"):
        with pytest.raises(ValueError):
            framing.parse_resolution(bad)


def test_render_resolution_keeps_sheet_aspect():
    assert framing.render_resolution(256, 192) == (256, 192)        # 1 px per column
    assert framing.render_resolution(2048, 1536) == (1600, 1200)    # ... up to 1600
    assert framing.render_resolution(256, 192, 160) == (160, 120)
    assert framing.render_resolution(2048, 1536, 320) == (320, 240)
    assert framing.render_resolution(256, 192, None, 60) == (80, 60)
    assert framing.render_resolution(100, 300, 50) == (50, 150)
    assert framing.render_resolution(256, 192, 100, 100) == (100, 100)
    assert framing.aspect_error(256, 192, 160, 120) == pytest.approx(0.0)
    assert framing.aspect_error(256, 192, 100, 100) == pytest.approx(0.25)
    with pytest.raises(ValueError):
        framing.render_resolution(0, 10)


def test_scan_camera():
    vs = 2e-5
    f = framing.scan_camera(256, 192, 6, vs)
    assert f.location[0] == pytest.approx(256 * vs / 2)
    assert f.location[1] == pytest.approx(192 * vs / 2)
    assert f.ortho_scale == pytest.approx(256 * vs)
    assert f.rotation_euler == (0.0, 0.0, 0.0)
    assert f.sensor_fit == "HORIZONTAL"
    top = 6 * vs
    assert f.clip_start < f.location[2] - top      # the sheet is inside the clip range
    assert f.clip_end > f.location[2]
    assert f.clip_start < 0.1                      # Blender's default would clip a 5 mm sheet


def _rotate(euler, v):
    """XYZ Euler rotation (Blender's R = Rz Ry Rx) of vector v."""
    rx, ry, rz = euler
    x, y, z = v
    y, z = y * math.cos(rx) - z * math.sin(rx), y * math.sin(rx) + z * math.cos(rx)
    x, z = x * math.cos(ry) + z * math.sin(ry), -x * math.sin(ry) + z * math.cos(ry)
    x, y = x * math.cos(rz) - y * math.sin(rz), x * math.sin(rz) + y * math.cos(rz)
    return (x, y, z)


@pytest.mark.parametrize("el, az", [(10, 135), (45, 0), (5, 270), (90, 33)])
def test_sun_rotation_points_local_z_at_the_sun(el, az):
    d = framing.sun_direction(el, az)
    assert sum(c * c for c in d) == pytest.approx(1.0)
    assert d[2] == pytest.approx(math.sin(math.radians(el)))
    assert _rotate(framing.sun_rotation_euler(el, az), (0, 0, 1)) == pytest.approx(d, abs=1e-12)


def test_sun_azimuth_convention():
    # 135 degrees: light from the upper left of the image (-x, +y).
    x, y, _ = framing.sun_direction(10, 135)
    assert x < 0 and y > 0


def test_sun_strength_and_presets():
    assert framing.sun_strength_for(90, math.pi) == pytest.approx(math.pi)
    assert framing.sun_strength_for(10, 1.0) == pytest.approx(1 / math.sin(math.radians(10)))
    assert framing.preset_sun_elevation("raking") == 10.0
    assert 5 <= framing.RAKING_SUN_ELEVATION_DEG <= 15
    with pytest.raises(ValueError):
        framing.preset_sun_elevation("studio")
    with pytest.raises(ValueError):
        framing.sun_rotation_euler(0, 0)


def test_preset_irradiance():
    from pencilvox.core import framing
    assert framing.preset_irradiance("scan") == 1.0
    assert 0.5 < framing.preset_irradiance("raking") < 1.0
    with pytest.raises(ValueError):
        framing.preset_irradiance("studio")


def test_desk_camera_looks_at_the_sheet():
    f = framing.desk_camera(2480, 1536, 2e-5)
    w, h = 2480 * 2e-5, 1536 * 2e-5
    theta = f.rotation_euler[0]
    view = (0.0, math.sin(theta), -math.cos(theta))
    to_centre = [w / 2 - f.location[0], h / 2 - f.location[1], -f.location[2]]
    n = math.sqrt(sum(c * c for c in to_centre))
    assert sum(a * b / n for a, b in zip(view, to_centre)) == pytest.approx(1.0)
    assert f.location[1] < 0 < f.location[2]          # in front of the sheet, above the desk
    # The sheet's width fits the frame with the margin.
    half = math.atan(f.sensor_mm / 2 / f.lens_mm)
    assert 2 * n * math.tan(half) == pytest.approx(framing.DESK_MARGIN * w)
    assert f.clip_start < n < f.clip_end and f.desk_size > w
    with pytest.raises(ValueError):
        framing.desk_camera(10, 10, 2e-5, elevation_deg=90)


def test_the_desk_preset_has_a_sun():
    assert "desk" in framing.PRESETS and framing.preset_sun_elevation("desk") > 0


