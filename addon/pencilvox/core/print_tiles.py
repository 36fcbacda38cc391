# SPDX-License-Identifier: GPL-3.0-or-later
"""A print render split into region tiles and merged exactly (ARCHITECTURE 7). No bpy.

A W x H render is cut into a grid of C x R tiles, each rendered by Cycles on
its own (one process or farm job per tile: Blender's render border with
crop to border), and the tiles are put back together pixel for pixel.
Nothing is resampled or blended: every pixel of the merge is the float
value Cycles wrote for it in its tile, so the merge is the single render of
the same scene and seed, bit for bit (measured in Blender 3.4.1, 4.5.17 and
5.0.1: blender_tests/test_print_tiles.py).

Tiles.  Pixel rectangles in image coordinates, origin at the top left as the
image is viewed, x to the right, y down, [x0, x1) x [y0, y1).  Tile k of a
C x R grid is column k % C, row k // C (reading order); its edges are
x = floor(i W / C), y = floor(j H / R), so tile widths differ by a pixel at
most and edges fall wherever the division puts them.

Border fractions.  Blender takes a render border as fractions of the image
(``render.border_min_x`` ... ``border_max_y``, y from the bottom) and turns
each into a pixel edge as ``int(fraction * size)`` in single precision:
render_init_from_main's disprect, and Cycles' own buffer offset
(``(int)(border.left * (float)width)``).  The obvious fraction, edge / size,
is one float32 rounding away from the edge and truncates to edge - 1 about
half the time: measured on 97 x 61 in 3 x 2 tiles, 32 / 97 gave a first
tile 31 pixels wide and a second one shifted by a pixel (its pixels 0.9 off
the single render's).  The fraction of the pixel's centre, (edge + 0.5) /
size, lies half a pixel inside the rectangle and truncates to the edge for
every size Blender allows (65536 a side at most: the two float32 roundings
move it by less than 65536 x 2^-23 = 0.008 px).  ``blender_edge`` computes
what Blender makes of a fraction; ``border`` checks every fraction with it.

What must be the same for the merge to be exact: the scene, the Blender
build, the CPU kernel (its instruction set), and settings that look beyond
a pixel.  Adaptive sampling and path guiding do (a tile's pixels stop or
learn differently than in the whole frame), so tiles render without them;
OpenImageDenoise and the compositor work on the whole image, so tiles
render noisy with the denoising passes (albedo, normal) and the merge
denoises the merged image (the same OIDN filter, which gives Cycles' own
denoised render exactly in 5.0, and within 2.3e-6 in 4.5, whose compositor
Denoise node differs from Cycles' call by that on some images: measured).

Files.  ``tile_stem`` names a tile's files: ``tile-3x2-4.exr`` (every pass
of every view layer, float, lossless) and ``tile-3x2-4.json``, its manifest
(``tile_manifest``), written last: a tile whose manifest is there is
complete.  ``check_tiles`` refuses a set with a missing tile or one whose
settings differ from the others, naming them; ``merge`` assembles the
channels, checking that every pixel is covered exactly once.  EXR files
are read and written through OpenImageIO (``read_exr``, ``write_exr``).
"""
import hashlib
import json
import math
import os
import re
import struct
from typing import Dict, List, NamedTuple, Sequence, Tuple

FORMAT = "pencilvox.print_tiles/1"
MAX_SIDE = 65536         # Blender's largest resolution_x / resolution_y
MANIFEST_SUFFIX = ".json"
IMAGE_SUFFIX = ".exr"


class TileError(ValueError):
    """A bad grid, a tile that does not exist, or a set of tiles that cannot be merged."""


class Tile(NamedTuple):
    index: int
    col: int
    row: int
    x0: int
    y0: int
    x1: int
    y1: int

    @property
    def width(self) -> int:
        return self.x1 - self.x0

    @property
    def height(self) -> int:
        return self.y1 - self.y0

    def describe(self) -> str:
        return "tile %d (column %d, row %d): x %d-%d, y %d-%d (%d x %d px)" % (
            self.index, self.col, self.row, self.x0, self.x1, self.y0, self.y1, self.width, self.height)


# -- the grid ----------------------------------------------------------------

def near_square_grid(n: int, width: int, height: int) -> Tuple[int, int]:
    """(columns, rows) with columns x rows = n whose tiles are closest to square.

    Ties go to more columns.  A prime n gives n strips along the longer side."""
    if n < 1:
        raise TileError("the number of tiles must be >= 1, got %d" % n)
    best = None
    for cols in range(1, n + 1):
        if n % cols:
            continue
        rows = n // cols
        if cols > width or rows > height:
            continue
        aspect = abs(math.log((width / cols) / (height / rows)))
        key = (round(aspect, 12), -cols)
        if best is None or key < best[0]:
            best = (key, (cols, rows))
    if best is None:
        raise TileError("%d tiles do not fit in %d x %d pixels" % (n, width, height))
    return best[1]


def parse_grid(text: str, width: int, height: int) -> Tuple[int, int]:
    """'3x2' -> (3, 2); '6' -> near_square_grid(6, width, height)."""
    m = re.fullmatch(r"\s*(\d+)\s*(?:[xX]\s*(\d+)\s*)?", str(text))
    if not m:
        raise TileError("--tiles must be N or CxR (columns x rows), e.g. 4 or 3x2, got %r" % (text,))
    if m.group(2) is None:
        return near_square_grid(int(m.group(1)), width, height)
    cols, rows = int(m.group(1)), int(m.group(2))
    check_grid(cols, rows, width, height)
    return cols, rows


def check_grid(cols: int, rows: int, width: int, height: int) -> None:
    if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
        raise TileError("image size must be 1 to %d pixels a side, got %d x %d" % (MAX_SIDE, width, height))
    if cols < 1 or rows < 1:
        raise TileError("a grid needs at least one column and one row, got %d x %d" % (cols, rows))
    if cols > width or rows > height:
        raise TileError("a %d x %d grid has tiles under a pixel in %d x %d pixels" % (cols, rows, width, height))


def edges(size: int, parts: int) -> List[int]:
    """The parts + 1 pixel edges floor(i size / parts), 0 to size."""
    return [(i * size) // parts for i in range(parts + 1)]


def split(width: int, height: int, cols: int, rows: int) -> List[Tile]:
    """Every tile of the grid, in index order (reading order from the top left)."""
    check_grid(cols, rows, width, height)
    xs, ys = edges(width, cols), edges(height, rows)
    return [Tile(r * cols + c, c, r, xs[c], ys[r], xs[c + 1], ys[r + 1])
            for r in range(rows) for c in range(cols)]


def parse_tile_indices(words: Sequence[str], count: int) -> List[int]:
    """'all', or indices and ranges ('0', '2-4'), each in [0, count): sorted, unique."""
    out = set()
    for word in words:
        for part in str(word).split(","):
            part = part.strip()
            if part == "all":
                out.update(range(count))
                continue
            m = re.fullmatch(r"(\d+)(?:-(\d+))?", part)
            if not m:
                raise TileError("--tile takes indices (0 to %d), ranges like 2-4 or 'all', got %r"
                                % (count - 1, part))
            lo = int(m.group(1))
            hi = int(m.group(2)) if m.group(2) is not None else lo
            if lo > hi or hi >= count:
                raise TileError("tile %s does not exist: the grid has tiles 0 to %d" % (part, count - 1))
            out.update(range(lo, hi + 1))
    if not out:
        raise TileError("no tile given")
    return sorted(out)


# -- Blender's render border -------------------------------------------------

def _f32(x: float) -> float:
    return struct.unpack("<f", struct.pack("<f", x))[0]


def blender_edge(fraction: float, size: int) -> int:
    """The pixel edge Blender and Cycles make of a border fraction: the
    fraction is stored as a float32 and ``int(fraction * size)`` is computed
    in float32 (the product of two float32 is exact in a double, then
    rounded once, as the float32 multiply rounds it)."""
    return int(_f32(_f32(fraction) * _f32(float(size))))


def fraction(edge: int, size: int) -> float:
    """The border fraction Blender turns into ``edge``: 0 and 1 at the image's
    sides, else the centre of the pixel just inside, (edge + 0.5) / size."""
    if edge <= 0:
        return 0.0
    if edge >= size:
        return 1.0
    return (edge + 0.5) / size


def border(tile: Tile, width: int, height: int) -> Dict[str, float]:
    """The tile's render border: Blender's ``border_min_x`` ... ``border_max_y``
    (y from the bottom of the image), checked to give back its pixels."""
    b = {"min_x": fraction(tile.x0, width), "max_x": fraction(tile.x1, width),
         "min_y": fraction(height - tile.y1, height), "max_y": fraction(height - tile.y0, height)}
    got = (blender_edge(b["min_x"], width), blender_edge(b["max_x"], width),
           height - blender_edge(b["max_y"], height), height - blender_edge(b["min_y"], height))
    want = (tile.x0, tile.x1, tile.y0, tile.y1)
    if got != want:     # cannot happen up to MAX_SIDE; a guard for the reasoning above
        raise TileError("border fractions of %s give x %d-%d, y %d-%d" % ((tile.describe(),) + got))
    return b


# -- files -------------------------------------------------------------------

def tile_stem(cols: int, rows: int, index: int) -> str:
    """'tile-3x2-4': the name of a tile's files without the suffix (the index
    zero-padded to the width of the largest, so names sort in tile order)."""
    digits = len(str(cols * rows - 1))
    return "tile-%dx%d-%0*d" % (cols, rows, digits, index)


def merged_name(cols: int, rows: int) -> str:
    return "merged-%dx%d.exr" % (cols, rows)


def grids_in(folder: str) -> List[Tuple[int, int]]:
    """The grids of the tile manifests in ``folder``, sorted."""
    found = set()
    for name in os.listdir(folder):
        m = re.fullmatch(r"tile-(\d+)x(\d+)-\d+\.json", name)
        if m:
            found.add((int(m.group(1)), int(m.group(2))))
    return sorted(found)


def file_sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def tile_manifest(tile: Tile, cols: int, rows: int, width: int, height: int,
                  settings: dict, machine: dict) -> dict:
    """What a tile's .json holds.  ``settings``: everything that must be the
    same for every tile (scene, Blender build, samples, seed, passes,
    denoising and colour settings, as JSON values); ``machine``: where it
    rendered (host, CPU, threads, time), compared only to warn."""
    return {"format": FORMAT, "grid": [cols, rows], "size": [width, height],
            "tile": {"index": tile.index, "col": tile.col, "row": tile.row,
                     "x0": tile.x0, "y0": tile.y0, "x1": tile.x1, "y1": tile.y1,
                     "border": border(tile, width, height)},
            "image": tile_stem(cols, rows, tile.index) + IMAGE_SUFFIX,
            "settings": settings, "machine": machine}


def write_json(path: str, data: dict) -> None:
    tmp = "%s.tmp-%d" % (path, os.getpid())
    with open(tmp, "w", encoding="utf-8") as fh:
        json.dump(data, fh, indent=1, sort_keys=True)
        fh.write("\n")
    os.replace(tmp, path)


def read_manifests(folder: str, cols: int, rows: int) -> Dict[int, dict]:
    """{index: manifest} of the grid's tiles found in ``folder`` (any may be missing)."""
    out = {}
    for tile in range(cols * rows):
        path = os.path.join(folder, tile_stem(cols, rows, tile) + MANIFEST_SUFFIX)
        if not os.path.isfile(path):
            continue
        with open(path, encoding="utf-8") as fh:
            try:
                m = json.load(fh)
            except ValueError as exc:
                raise TileError("%s: not a tile manifest (%s)" % (path, exc))
        if m.get("format") != FORMAT:
            raise TileError("%s: format %r, expected %r" % (path, m.get("format"), FORMAT))
        out[tile] = m
    return out


def _differences(a, b, prefix=""):
    """Dotted keys where the JSON values a and b differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += _differences(a.get(k), b.get(k), "%s%s." % (prefix, k))
        return out
    return [] if a == b else [prefix.rstrip(".")]


def check_tiles(manifests: Dict[int, dict], cols: int, rows: int) -> List[str]:
    """Check that the manifests make one whole render; returns warnings.

    Raises TileError naming the missing tiles, or the settings in which a
    tile differs from tile 0 (or the first found)."""
    count = cols * rows
    missing = [k for k in range(count) if k not in manifests]
    if missing:
        raise TileError("%d of %d tiles of the %dx%d grid missing: %s (render them with --tile %s)"
                        % (len(missing), count, cols, rows, ", ".join(map(str, missing)),
                           " ".join(map(str, missing))))
    first = manifests[0]
    width, height = first["size"]
    tiles = split(width, height, cols, rows)
    warnings = []
    for k in range(count):
        m = manifests[k]
        if m.get("grid") != [cols, rows] or m.get("size") != [width, height]:
            raise TileError("tile %d is of a %s grid of %s pixels, tile 0 of %dx%d in %d x %d"
                            % (k, "x".join(map(str, m.get("grid", []))), "x".join(map(str, m.get("size", []))),
                               cols, rows, width, height))
        t = tiles[k]
        rect = m["tile"]
        if (rect["x0"], rect["y0"], rect["x1"], rect["y1"]) != (t.x0, t.y0, t.x1, t.y1):
            raise TileError("tile %d's rectangle is not the grid's: %s" % (k, t.describe()))
        diff = _differences(first["settings"], m["settings"])
        if diff:
            raise TileError("tile %d was rendered with other settings than tile 0 (%s): the merge would not "
                            "be one render" % (k, ", ".join(diff)))
        for key in ("cpu",):
            if m["machine"].get(key) != first["machine"].get(key):
                warnings.append("tile %d rendered on another CPU (%s) than tile 0 (%s): bit-exact only with "
                                "the same CPU kernel" % (k, m["machine"].get(key), first["machine"].get(key)))
    return warnings


def merge(width: int, height: int, tiles: Sequence[Tile], images: Sequence[Dict[str, "object"]]):
    """The whole image from each tile's channels: {channel: (height, width) float32}.

    ``images[i]`` maps channel names to (tile height, tile width) arrays of
    ``tiles[i]``.  Every tile must have the same channels, each of its own
    size, and the tiles must cover every pixel exactly once."""
    import numpy as np
    if not tiles:
        raise TileError("no tiles to merge")
    names = list(images[0])
    out = {n: np.zeros((height, width), np.float32) for n in names}
    cover = np.zeros((height, width), np.uint8)
    for tile, image in zip(tiles, images):
        if sorted(image) != sorted(names):
            raise TileError("tile %d has channels %s, tile %d %s"
                            % (tile.index, ", ".join(image), tiles[0].index, ", ".join(names)))
        for n in names:
            a = np.asarray(image[n], dtype=np.float32)
            if a.shape != (tile.height, tile.width):
                raise TileError("tile %d's %s is %d x %d pixels, its rectangle %d x %d"
                                % (tile.index, n, a.shape[1] if a.ndim > 1 else 0, a.shape[0],
                                   tile.width, tile.height))
            out[n][tile.y0:tile.y1, tile.x0:tile.x1] = a
        cover[tile.y0:tile.y1, tile.x0:tile.x1] += 1
    if not (cover == 1).all():
        ys, xs = np.nonzero(cover != 1)
        raise TileError("the tiles cover pixel (%d, %d) %d times (and %d pixels in all not once)"
                        % (xs[0], ys[0], cover[ys[0], xs[0]], len(xs)))
    return out


# -- EXR through OpenImageIO -------------------------------------------------

def read_exr(path: str):
    """(width, height, {channel: (height, width) float32}) of every part of an
    EXR (Blender 5.0 writes a multilayer EXR as one part per pass)."""
    import OpenImageIO as oiio
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise TileError("cannot read %s: %s" % (path, oiio.geterror()))
    channels, size = {}, None
    try:
        part = 0
        while inp.seek_subimage(part, 0):
            spec = inp.spec()
            if size is None:
                size = (spec.width, spec.height)
            elif size != (spec.width, spec.height):
                raise TileError("%s: its parts differ in size" % path)
            px = inp.read_image(part, 0, 0, spec.nchannels, oiio.FLOAT)
            if px is None:
                raise TileError("cannot read %s: %s" % (path, inp.geterror()))
            px = px.reshape(spec.height, spec.width, spec.nchannels)
            for i, name in enumerate(spec.channelnames):
                channels[name] = px[..., i].copy()
            part += 1
    finally:
        inp.close()
    return size[0], size[1], channels


def write_exr(path: str, channels: Dict[str, "object"]) -> None:
    """One float32 EXR (ZIP, lossless) of the channels, in their order; written
    to a temporary name and renamed."""
    import numpy as np
    import OpenImageIO as oiio
    names = list(channels)
    data = np.ascontiguousarray(np.stack([np.asarray(channels[n], np.float32) for n in names], axis=-1))
    h, w = data.shape[:2]
    spec = oiio.ImageSpec(w, h, len(names), oiio.FLOAT)
    spec.channelnames = tuple(names)
    spec.attribute("compression", "zip")
    alpha = [i for i, n in enumerate(names) if n == "A" or n.endswith(".A")]
    spec.alpha_channel = alpha[0] if len(alpha) == 1 else -1
    root, ext = os.path.splitext(path)
    tmp = "%s.tmp-%d%s" % (root, os.getpid(), ext)
    out = oiio.ImageOutput.create(tmp)
    if out is None or not out.open(tmp, spec):
        raise TileError("cannot write %s: %s" % (path, oiio.geterror()))
    try:
        ok = out.write_image(data)
        err = out.geterror()
    finally:
        out.close()
    if not ok:
        _remove(tmp)
        raise TileError("cannot write %s: %s" % (path, err))
    os.replace(tmp, path)


def _remove(path):
    try:
        os.remove(path)
    except OSError:
        pass


def combined_channels(channels: Dict[str, "object"], layer: str, pass_name: str = "Combined"):
    """The names of ``layer.pass.R/G/B/A`` (or X/Y/Z) of a merged image, in that order."""
    prefix = "%s.%s." % (layer, pass_name)
    found = {n[len(prefix):]: n for n in channels if n.startswith(prefix)}
    for order in ("RGBA", "RGB", "XYZ"):
        if all(c in found for c in order):
            return [found[c] for c in order]
    return []


def half_floats(a) -> bool:
    """Whether every value of ``a`` is a half float (and some are not 0 or 1):
    the mark of Blender's Grease Pencil render step, which writes the Combined
    pass back in half floats."""
    import numpy as np
    a = np.asarray(a, np.float32)
    if a.size == 0 or np.isin(a, (0.0, 1.0)).all():
        return False
    with np.errstate(over="ignore"):
        return bool((a.astype(np.float16).astype(np.float32) == a).all())


def layers_of(channels: Dict[str, "object"]) -> List[str]:
    """The view layers of a merged image's channel names ('Layer.Pass.C'), in order."""
    out = []
    for n in channels:
        parts = n.rsplit(".", 2)
        if len(parts) == 3 and parts[0] not in out:
            out.append(parts[0])
    return out
