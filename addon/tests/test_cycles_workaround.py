# SPDX-License-Identifier: GPL-3.0-or-later

from pencilvox.core import cycles_workaround as cw


def test_hash_string_is_cycles_multiplicative_hash():
    assert cw.hash_string("") == 0
    assert cw.hash_string("a") == 97
    assert cw.hash_string("ab") == 97 * 37 + 98
    assert cw.hash_string("x" * 40) < 2 ** 32
    # Bytes >= 0x80 are signed chars in Cycles (x86): 0xC3 -> 0xFFFFFFC3.
    assert cw.hash_string("\u00c4") == ((0xFFFFFFC3 * 37) + 0xFFFFFF84) & 0xFFFFFFFF


def test_offset_range():
    for name in ("paper", "standin", "Canvas", "pigment"):
        assert 0.0 <= cw.face_overlap_avoidance(name) < 0.1


def test_safe_name_for_a_real_size_sheet():
    vs, dims = 2e-5, (256, 192, 8)
    # The plain name moves the bounding mesh by hundreds of voxels ...
    assert cw.max_offset_voxels("standin", vs, dims) > 100
    name = cw.safe_volume_name("standin", vs, dims)
    assert name.startswith("standin.pv")
    assert cw.max_offset_voxels(name, vs, dims) <= cw.DEFAULT_TOLERANCE_VOXELS
    assert cw.safe_volume_name("standin", vs, dims) == name          # deterministic
    other = cw.safe_volume_name("standin", vs, dims, taken={name})
    assert other != name and cw.max_offset_voxels(other, vs, dims) <= cw.DEFAULT_TOLERANCE_VOXELS
    assert cw.safe_volume_name(name, vs, dims) == name                # already safe: kept
    assert cw.base_name(name) == "standin"


def test_large_voxels_keep_their_name():
    assert cw.safe_volume_name("x", 1.0, (10, 10, 10)) == "x"


def test_long_and_unicode_names_fit_blender_ids():
    name = cw.safe_volume_name("\u00e9" * 60, 2e-5, (64, 64, 6))
    assert len(name.encode("utf-8")) <= cw.MAX_ID_NAME
