# SPDX-License-Identifier: GPL-3.0-or-later
"""What a Pencilvox .vdb file says about its canvas (docs/FILE_FORMAT.md).

``read_canvas_info(path)`` opens only the metadata (no voxels) with pyopenvdb;
``canvas_info_from_metadata`` is the pure part, fed with plain dicts, so it is
testable without a file.  No bpy here.
"""
import os
import re
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

FORMAT_NAME = "pencilvox.vdb"
FORMAT_VERSION = 3   # 1: pulp, talc, density at full precision; 2: one render-precision paper grid;
                     # 3: only the render grids, the solver state drawn again from the document
FORMAT = "%s/%d" % (FORMAT_NAME, FORMAT_VERSION)

PAPER_GRIDS = ("paper",)             # format 2: pulp + talc in steps of 1/256
FORMAT1_PAPER_GRIDS = ("pulp", "talc")
PIGMENT_GRIDS = ("pigment", "pigment_k", "pigment_s")   # format 1 and 2 add pigment_soluble, pigment_binder
ALL_GRIDS = ("paper",) + PIGMENT_GRIDS


class CanvasFileError(Exception):
    """A .vdb that is not a readable Pencilvox canvas; the message says why."""


@dataclass
class CanvasInfo:
    path: str
    size_x: int
    size_y: int
    size_z: int
    voxel_size_mm: float
    paper_depth: Optional[int] = None
    solid_threshold: Optional[float] = None
    applied_operations: Optional[int] = None
    document: Optional[str] = None
    format: Optional[str] = None
    grids: List[str] = field(default_factory=list)
    # Union of the grids' active bounding boxes, inclusive index bounds, or
    # None if every grid is empty (sparse grids: usually smaller than size).
    active_bbox: Optional[Tuple[Tuple[int, int, int], Tuple[int, int, int]]] = None
    # "metadata" when the pencilvox_* keys were there, "transform" when the
    # voxel size / extent came from the grids (a file from another writer).
    source: str = "metadata"

    @property
    def voxel_size_m(self) -> float:
        """Voxel size in metres (Blender's unit), as in the grids' transform."""
        return self.voxel_size_mm / 1000.0

    @property
    def sheet_size_m(self) -> Tuple[float, float]:
        """(width, height) of the sheet in metres: size_x * vs, size_y * vs."""
        return (self.size_x * self.voxel_size_m, self.size_y * self.voxel_size_m)

    @property
    def active_dims(self) -> Tuple[int, int, int]:
        """Voxel counts of ``active_bbox`` per axis (the canvas size if unknown)."""
        if self.active_bbox is None:
            return (self.size_x, self.size_y, max(self.size_z, 1))
        lo, hi = self.active_bbox
        return tuple(max(int(h) - int(l) + 1, 1) for l, h in zip(lo, hi))

    @property
    def thickness_m(self) -> float:
        return self.size_z * self.voxel_size_m

    def describe(self) -> str:
        w, h = self.sheet_size_m
        return ("%d x %d x %d voxels of %g mm = %.3g x %.3g mm sheet"
                % (self.size_x, self.size_y, self.size_z, self.voxel_size_mm,
                   w * 1000.0, h * 1000.0))


def parse_format(value) -> int:
    """Version number of a ``pencilvox.vdb/N`` string; CanvasFileError if foreign."""
    m = re.fullmatch(r"pencilvox\.vdb/(\d+)", str(value).strip())
    if not m:
        raise CanvasFileError("not a Pencilvox canvas: pencilvox_format is %r" % (value,))
    return int(m.group(1))


def _int(meta, key):
    v = meta[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or int(v) != v:
        raise CanvasFileError("metadata %s: expected an integer, got %r" % (key, v))
    return int(v)


def _float(meta, key):
    v = meta[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise CanvasFileError("metadata %s: expected a number, got %r" % (key, v))
    return float(v)


def canvas_info_from_metadata(path: str, file_meta: Dict, grid_metas: List[Dict]) -> CanvasInfo:
    """Build a CanvasInfo from file metadata and per-grid dicts.

    ``grid_metas``: one dict per grid with ``name``, optionally ``voxel_size``
    (metres, from the transform), ``bbox_min`` / ``bbox_max`` (inclusive index
    bounds, as pyopenvdb's file_bbox_min / file_bbox_max).
    Without pencilvox_* keys, voxel size and extent fall back to the grids.
    """
    names = [g["name"] for g in grid_metas]
    boxes = [(tuple(g["bbox_min"]), tuple(g["bbox_max"])) for g in grid_metas
             if g.get("bbox_min") is not None and g.get("bbox_max") is not None
             and all(a <= b for a, b in zip(g["bbox_min"], g["bbox_max"]))]
    fmt = file_meta.get("pencilvox_format")
    if fmt is not None:
        version = parse_format(fmt)
        if version > FORMAT_VERSION:
            raise CanvasFileError(
                "%s was written in format %s; this add-on reads up to %s: update Pencilvox"
                % (os.path.basename(path), fmt, FORMAT))
        if version < 1:
            raise CanvasFileError("unknown canvas format %r" % (fmt,))
    have_keys = all(k in file_meta for k in (
        "pencilvox_size_x", "pencilvox_size_y", "pencilvox_voxel_size_mm"))
    if have_keys:
        info = CanvasInfo(
            path=path,
            size_x=_int(file_meta, "pencilvox_size_x"),
            size_y=_int(file_meta, "pencilvox_size_y"),
            size_z=_int(file_meta, "pencilvox_size_z") if "pencilvox_size_z" in file_meta else 0,
            voxel_size_mm=_float(file_meta, "pencilvox_voxel_size_mm"),
            source="metadata",
        )
    else:
        # Fall back to the grids: voxel size from the transform, extent from the
        # union of bounding boxes starting at index 0 (grids are sparse, so this
        # can underestimate an empty margin; the metadata is the real answer).
        sizes = [g.get("voxel_size") for g in grid_metas if g.get("voxel_size")]
        if not sizes or not boxes:
            raise CanvasFileError(
                "%s has no pencilvox_* metadata and no grid to take the size from"
                % os.path.basename(path))
        hi = [max(b[1][i] for b in boxes) + 1 for i in range(3)]
        info = CanvasInfo(path=path, size_x=hi[0], size_y=hi[1], size_z=hi[2],
                          voxel_size_mm=float(sizes[0]) * 1000.0, source="transform")
    if info.size_z <= 0:
        info.size_z = max([b[1][2] + 1 for b in boxes] + [1])
    if boxes:
        info.active_bbox = (tuple(min(b[0][i] for b in boxes) for i in range(3)),
                            tuple(max(b[1][i] for b in boxes) for i in range(3)))
    if info.size_x <= 0 or info.size_y <= 0:
        raise CanvasFileError("canvas size %d x %d is empty" % (info.size_x, info.size_y))
    if not (info.voxel_size_mm > 0.0) or info.voxel_size_mm == float("inf"):
        raise CanvasFileError("voxel size %r mm is not a positive number" % info.voxel_size_mm)
    for key, attr, conv in (("pencilvox_paper_depth", "paper_depth", _int),
                            ("pencilvox_solid_threshold", "solid_threshold", _float),
                            ("pencilvox_applied_operations", "applied_operations", _int)):
        if key in file_meta:
            setattr(info, attr, conv(file_meta, key))
    if "pencilvox_document" in file_meta:
        info.document = str(file_meta["pencilvox_document"])
    info.format = str(fmt) if fmt is not None else None
    info.grids = names
    return info


def missing_grids(info: CanvasInfo, required=None) -> List[str]:
    """The paper grids ``info`` lacks (none when it has those of format 2 or of
    format 1), or those of ``required``."""
    return missing_paper_grids(info.grids) if required is None else [g for g in required if g not in info.grids]


def missing_paper_grids(names) -> List[str]:
    """Paper grids missing from the grid names ``names``: [] when the file has
    format 2's ``paper`` or format 1's ``pulp`` and ``talc``."""
    names = set(names)
    if all(g in names for g in PAPER_GRIDS) or all(g in names for g in FORMAT1_PAPER_GRIDS):
        return []
    return [g for g in PAPER_GRIDS if g not in names]


def read_canvas_info(path: str) -> CanvasInfo:
    """Read a canvas's metadata with pyopenvdb (metadata only, no voxels)."""
    if not os.path.isfile(path):
        raise CanvasFileError("no such file: %s" % path)
    try:
        import pyopenvdb as vdb
    except ImportError as exc:  # pragma: no cover - depends on the machine
        raise CanvasFileError("pyopenvdb is not available (%s): install python3-openvdb" % exc)
    try:
        file_meta = dict(vdb.readMetadata(path))
        grids = vdb.readAllGridMetadata(path)
    except Exception as exc:  # pyopenvdb raises plain exceptions (IOError, KeyError...)
        raise CanvasFileError("cannot read %s as an OpenVDB file: %s" % (path, exc))
    grid_metas = []
    for g in grids:
        md = g.metadata
        try:
            vs = g.transform.voxelSize()
            vs = float(vs[0])
        except Exception:
            vs = None
        grid_metas.append({"name": g.name, "voxel_size": vs,
                           "bbox_min": md.get("file_bbox_min"),
                           "bbox_max": md.get("file_bbox_max")})
    return canvas_info_from_metadata(path, file_meta, grid_metas)
