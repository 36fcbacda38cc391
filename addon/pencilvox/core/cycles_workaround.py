# SPDX-License-Identifier: GPL-3.0-or-later
"""Work around Cycles' "face overlap avoidance" offset for real-size volumes. No bpy.

Cycles (3.x, intern/cycles/scene/volume.cpp, GeometryManager::create_volume_mesh)
builds a bounding mesh around a volume's active leaf nodes and then shifts all
its vertices by

    point_offset = face_overlap_avoidance / dim          (object-space units)
    face_overlap_avoidance = 0.1 * hash_uint_to_float(hash_string(volume name))

where ``dim`` is the active-voxel bounding box in voxels (per axis).  The
offset is meant to be a tiny fraction of the volume, but it is in object units,
not voxels: for a Pencilvox sheet (voxel 2e-5 m, 8 voxels thick, a bounding
mesh with one leaf = 8 voxels of margin) the offset in z is up to 0.1 / 10 m =
10 mm, 60 times the sheet's thickness, and the mesh no longer encloses the
voxels: Cycles renders nothing (a black or background-only image).  At
1 mm voxels the same names work; it is purely a scale problem.

The offset depends only on the name of the Volume datablock (Cycles'
geometry name), so the add-on gives a canvas's Volume datablock a name whose
hash makes the offset a small fraction of a voxel: ``safe_volume_name``.  The
object keeps its plain name.  The file format and the real size stay as they
are.  Renaming the Volume datablock by hand brings the problem back.
"""
import re
from typing import Iterable, Sequence

_M = 0xFFFFFFFF
MAX_ID_NAME = 63          # Blender ID names hold 63 bytes
DEFAULT_TOLERANCE_VOXELS = 0.05


def _rot(x, k):
    return ((x << k) | (x >> (32 - k))) & _M


def hash_uint(kx: int) -> int:
    """Cycles util/hash.h hash_uint (Jenkins lookup3 'final' of one word)."""
    a = b = c = (0xdeadbeef + (1 << 2) + 13) & _M
    a = (a + kx) & _M
    c ^= b; c = (c - _rot(b, 14)) & _M  # noqa: E702
    a ^= c; a = (a - _rot(c, 11)) & _M  # noqa: E702
    b ^= a; b = (b - _rot(a, 25)) & _M  # noqa: E702
    c ^= b; c = (c - _rot(b, 16)) & _M  # noqa: E702
    a ^= c; a = (a - _rot(c, 4)) & _M   # noqa: E702
    b ^= a; b = (b - _rot(a, 14)) & _M  # noqa: E702
    c ^= b; c = (c - _rot(b, 24)) & _M  # noqa: E702
    return c


def hash_string(name: str) -> int:
    """Cycles hash_string: i = i * 37 + c over the UTF-8 bytes (as signed char)."""
    i = 0
    for byte in name.encode("utf-8"):
        c = byte if byte < 0x80 else (byte - 0x100) & _M  # char is signed on x86
        i = (i * 37 + c) & _M
    return i


def face_overlap_avoidance(name: str) -> float:
    return 0.1 * (hash_uint(hash_string(name)) / float(_M))


def max_offset_voxels(name: str, voxel_size_m: float, dims: Sequence[int]) -> float:
    """Largest per-axis shift of Cycles' bounding mesh, in voxels."""
    f = face_overlap_avoidance(name)
    return max(f / max(int(d), 1) for d in dims) / voxel_size_m


def base_name(name: str) -> str:
    """``name`` without a ``.pvN`` suffix added by ``safe_volume_name``."""
    return re.sub(r"\.pv\d+$", "", name)


def safe_volume_name(base: str, voxel_size_m: float, dims: Sequence[int],
                     taken: Iterable[str] = (), tolerance_voxels=DEFAULT_TOLERANCE_VOXELS,
                     max_tries=2_000_000) -> str:
    """``base`` itself if its offset is below ``tolerance_voxels``, else
    ``base.pvN`` for the first N that is (and not in ``taken``).

    ``dims``: the volume's active bounding box in voxels (a lower bound is
    safe: smaller dims mean larger offsets).  Raises ValueError if no name is
    found (only possible for absurd tolerances).
    """
    taken = set(taken)
    base = base_name(base)
    while len(base.encode("utf-8")) > MAX_ID_NAME - 12:  # room for ".pvNNNNNNN"
        base = base[:-1]
    if base not in taken and max_offset_voxels(base, voxel_size_m, dims) <= tolerance_voxels:
        return base
    # Offsets are uniform in [0, 0.1 / min(dim)): the expected number of tries
    # is 0.1 / (min(dim) * vs * tolerance), ~1e4 for a 0.02 mm sheet.
    for n in range(max_tries):
        name = "%s.pv%d" % (base, n)
        if name not in taken and max_offset_voxels(name, voxel_size_m, dims) <= tolerance_voxels:
            return name
    raise ValueError("no volume name with a Cycles mesh offset below %g voxels" % tolerance_voxels)
