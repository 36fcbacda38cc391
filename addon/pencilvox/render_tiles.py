# SPDX-License-Identifier: GPL-3.0-or-later
"""A print render in region tiles, one process or render-farm job per tile,
merged exactly (ARCHITECTURE 7; the grid, fractions and merge: core/print_tiles.py).

    # a scene saved in a .blend (the add-on's drawing, or --save-blend below):
    blender -b print.blend --python render_tiles.py -- --tiles 3x2 --tile 4 --output DIR
    # a canvas, set up as batch_render.py sets it up (same options):
    blender -b --factory-startup --python render_tiles.py -- --vdb canvas.vdb \\
        [--resolution WxH --samples N ...] --tiles 3x2 --tile 4 --output DIR
    # prepare a farm job: the canvas's scene saved, nothing rendered
    blender -b --factory-startup --python render_tiles.py -- --vdb canvas.vdb [...] --save-blend print.blend
    # once every tile is there
    blender -b --factory-startup --python render_tiles.py -- --merge print.png --output DIR
    PYTHON render_tiles.py --blend print.blend ...   (the bpy module, e.g. .venvs/bpy-4.5/bin/python)

--tiles N or CxR: the grid (N: the C x R = N grid with the squarest tiles);
tile k is column k % C, row k // C from the top left.  --tile: one or more
indices, ranges (2-4) or ``all``.  Each tile is written to DIR as
tile-CxR-k.exr (every pass of every view layer, float, lossless) and
tile-CxR-k.json (what rendered it), the .json last.  --merge [IMAGE]: checks
that every tile is there and rendered alike, writes DIR/merged-CxR.exr (every
channel, each pixel as its tile has it) and, given IMAGE (.exr: float RGBA;
.png .jpg .tif: through the scene's view transform), the final image of one
view layer (--view-layer, default the first that renders): denoised here
when the scene is denoised, post-filtered when the batch options ask for it.
--tile and --merge can be given together (render some or all tiles, then merge).

What the tiles render differently from the scene as saved, so that the merge
equals one render of the whole frame (each measured: docs/RENDERING.md):
denoising off, with its albedo and normal passes stored, the merge denoising
the merged image with the same OpenImageDenoise filter; adaptive sampling
and path guiding off; the compositor, sequencer and stamp off; the scene's
own render border replaced by the tile's; output multilayer EXR, 32-bit
float, ZIP.  A scene rendered here and denoised is the scene Blender would
render with the same settings minus adaptive sampling and path guiding.

Exit status 2 for bad arguments or an incomplete or mixed set of tiles (one
line "pencilvox-tiles: error: ..." on stderr), 1 for a failure inside Blender.
"""
import os
import sys
import time

if __name__ == "__main__":      # run as a script: the package is this file's folder
    _parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if _parent not in sys.path:
        sys.path.insert(0, _parent)

from pencilvox import batch_render                       # noqa: E402
from pencilvox.batch_render import UsageError            # noqa: E402
from pencilvox.core import facts, print_tiles as pt      # noqa: E402

PROG = "pencilvox-tiles"
# batch_render options that only mean something for a canvas set up here (--vdb)
# and are not also options of the merge or of a .blend.
BLEND_OK = {"--no-denoise", "--save-blend"}
# The batch options' post-filter (core/postfilter.py, in pixels), which the
# merge applies to the final image: a scene property, saved with --save-blend.
SIGMA_KEY = "pencilvox_postfilter_sigma_px"
DENOISE_PASSES = {"RGB": (), "RGB_ALBEDO": ("Denoising Albedo",),
                  "RGB_ALBEDO_NORMAL": ("Denoising Albedo", "Denoising Normal")}


def log(msg):
    print("%s: %s" % (PROG, msg), flush=True)


def make_parser():
    p = batch_render.Parser(
        prog=PROG, description="Render a print in region tiles (one process or farm job per tile) "
                               "and merge them exactly.",
        epilog="Run as: blender -b [FILE.blend] --python render_tiles.py -- ARGS")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--blend", metavar="FILE", help="open this .blend (the bpy module has no "
                     "command line for it; with Blender's binary, blender -b FILE.blend works too)")
    src.add_argument("--vdb", metavar="FILE", help="a canvas, set up with the batch render options below")
    p.add_argument("--tiles", metavar="GRID", help="N tiles (the squarest C x R grid) or CxR")
    p.add_argument("--tile", nargs="+", metavar="K",
                   help="the tiles to render: indices from 0 (reading order), ranges 2-4, or all")
    p.add_argument("--output", metavar="DIR", help="folder of the tiles (made if missing)")
    p.add_argument("--merge", nargs="?", const="", metavar="IMAGE",
                   help="merge the tiles in DIR into merged-CxR.exr and, given IMAGE, the final image")
    p.add_argument("--view-layer", metavar="NAME",
                   help="the view layer of the final image (default: the first that renders)")
    batch_render.add_render_options(p)
    return p


def parse_args(args):
    a = make_parser().parse_args(args)
    a.denoise = not a.no_denoise
    given = {w.split("=")[0] for w in args if w.startswith("--")}
    render_only = {"--" + spec["name"] for spec in facts.load("render_options")["options"]} - BLEND_OK
    if not a.vdb and given & render_only:
        raise UsageError("%s set up a canvas given with --vdb; a .blend renders with its own settings"
                         % ", ".join(sorted(given & render_only)))
    if a.layers:
        raise UsageError("--layers: tiles render without the compositor; render the layers' passes "
                         "in tiles from a .blend and composite merged-CxR.exr")
    if a.tile is None and a.merge is None and not a.save_blend:
        raise UsageError("nothing to do: give --tile K (render), --merge (assemble) or --save-blend FILE")
    if a.tile is not None and not a.tiles:
        raise UsageError("--tile needs --tiles (the grid)")
    if (a.tile is not None or a.merge is not None) and not a.output:
        raise UsageError("--output DIR (the tiles' folder) is required")
    if a.merge:
        ext = os.path.splitext(a.merge)[1].lower()
        if ext not in batch_render.FORMATS:
            raise UsageError("--merge IMAGE must end in one of %s, got %r"
                             % (", ".join(sorted(batch_render.FORMATS)), a.merge))
        if not os.path.isdir(os.path.dirname(os.path.abspath(a.merge))):
            raise UsageError("folder of --merge IMAGE does not exist: %s" % os.path.dirname(os.path.abspath(a.merge)))
    return a


# -- the scene ---------------------------------------------------------------

def open_scene(a):
    """(scene, source, sigma): the scene to render, what it came from (for the
    manifests) and the post-filter's sigma in pixels (batch options, else 0)."""
    import bpy
    if a.vdb:
        setup = batch_render.build_scene(a, say=log)
        options = {k: v for k, v in sorted(vars(a).items())
                   if k not in ("blend", "vdb", "tiles", "tile", "output", "merge", "view_layer", "save_blend")}
        source = {"kind": "vdb", "name": os.path.basename(a.vdb),
                  "sha256": pt.file_sha256(os.path.abspath(a.vdb)), "options": options}
        # kept with the scene, so that tiles rendered from its --save-blend get it too
        setup.scene[SIGMA_KEY] = setup.sigma
        return setup.scene, source, setup.sigma
    if a.blend:
        path = os.path.abspath(a.blend)
        if not os.path.isfile(path):
            raise UsageError("no such file: %s" % path)
        bpy.ops.wm.open_mainfile(filepath=path)
    if not bpy.data.filepath:
        raise UsageError("no scene: open a .blend (blender -b FILE.blend --python render_tiles.py -- ..., "
                         "or --blend FILE) or give a canvas with --vdb FILE")
    scene = bpy.context.scene
    log("scene %r of %s" % (scene.name, bpy.data.filepath))
    source = {"kind": "blend", "name": os.path.basename(bpy.data.filepath),
              "sha256": pt.file_sha256(bpy.data.filepath), "scene": scene.name}
    return scene, source, float(scene.get(SIGMA_KEY, 0.0))


def missing_volume_files(scene):
    """[(object name, path)] of the scene's rendered volume objects whose .vdb
    is not there: a .blend keeps its canvas by path (relative to the .blend
    when saved so), and Cycles would render such a volume as empty space
    without a word."""
    import bpy
    out = []
    for ob in scene.objects:
        if ob.type != 'VOLUME' or ob.hide_render or not ob.data.filepath:
            continue
        vol = ob.data
        if getattr(vol, "is_sequence", False):
            continue        # a frame sequence: a path per frame, not checked here
        path = os.path.abspath(bpy.path.abspath(vol.filepath, library=vol.library))
        if not os.path.isfile(path):
            out.append((ob.name, path))
    return out


def effective_size(scene):
    r = scene.render
    return r.resolution_x * r.resolution_percentage // 100, r.resolution_y * r.resolution_percentage // 100


def rendered_layers(scene):
    """The names of the view layers a render of ``scene`` renders."""
    import bpy
    if scene.render.use_single_layer:
        vl = bpy.context.view_layer
        return [vl.name if vl is not None and vl.name in scene.view_layers else scene.view_layers[0].name]
    return [vl.name for vl in scene.view_layers if vl.use]


def _has_compositor(scene):
    if hasattr(scene, "compositing_node_group"):    # 5.0
        tree = scene.compositing_node_group
    else:
        tree = scene.node_tree if scene.use_nodes else None
    return tree is not None and len(tree.nodes) > 0


def prepare_tiles(scene, sigma):
    """Set the scene up to render tiles that merge exactly; returns the
    settings every tile's manifest holds (compared at the merge)."""
    import bpy
    cy, r = scene.cycles, scene.render
    if r.engine != 'CYCLES':
        raise UsageError("the scene renders with %s; tiles are for Cycles" % r.engine)
    if r.use_multiview:
        raise UsageError("the scene renders stereo / multi-view; tiles render one view")
    changed = []
    if cy.use_adaptive_sampling:
        cy.use_adaptive_sampling = False
        changed.append("adaptive sampling off (a tile's pixels would stop at other sample counts "
                       "than in the whole frame)")
    if getattr(cy, "use_guiding", False):
        cy.use_guiding = False
        changed.append("path guiding off (it learns from the pixels of the region it renders)")
    layers = rendered_layers(scene)
    denoise = None
    if cy.use_denoising:
        dn_layers = [n for n in layers if scene.view_layers[n].cycles.use_denoising]
        denoise = {"denoiser": cy.denoiser, "prefilter": cy.denoising_prefilter,
                   "quality": getattr(cy, "denoising_quality", None),
                   "input_passes": cy.denoising_input_passes, "layers": dn_layers}
        cy.use_denoising = False
        for n in dn_layers:
            scene.view_layers[n].cycles.denoising_store_passes = True
        changed.append("denoising after the merge (tiles keep the albedo and normal passes)")
        if cy.denoiser != 'OPENIMAGEDENOISE':
            changed.append("the merge denoises with OpenImageDenoise, not %s" % cy.denoiser)
    if r.use_compositing and _has_compositor(scene):
        changed.append("compositor off (it works on the whole image: composite merged-CxR.exr)")
    r.use_compositing = False
    r.use_sequencer = False
    if r.use_stamp:
        changed.append("stamp burn-in off")
        r.use_stamp = False
    if r.use_border:
        changed.append("the scene's render border replaced by the tiles'")
    r.use_border = True
    r.use_crop_to_border = True
    batch_render.set_format(r.image_settings, "OPEN_EXR_MULTILAYER", depth="32")
    r.image_settings.exr_codec = 'ZIP'
    r.use_file_extension = False
    for line in changed:
        log("for exact tiles: " + line)
    vs, ds = scene.view_settings, scene.display_settings
    return {"blender": bpy.app.version_string,
            "build": bpy.app.build_hash.decode() if isinstance(bpy.app.build_hash, bytes) else str(bpy.app.build_hash),
            "size": list(effective_size(scene)), "frame": scene.frame_current,
            "camera": scene.camera.name if scene.camera else None,
            "samples": cy.samples, "seed": cy.seed, "animated_seed": cy.use_animated_seed,
            "film_transparent": r.film_transparent, "layers": layers, "denoise": denoise,
            "postfilter_sigma_px": sigma, "changed": changed,
            "view": {"view_transform": vs.view_transform, "look": vs.look, "exposure": vs.exposure,
                     "gamma": vs.gamma, "use_curve_mapping": vs.use_curve_mapping,
                     "display_device": ds.display_device, "dither": r.dither_intensity}}


def cpu_model():
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    import platform
    return platform.processor() or platform.machine()


def render_tiles(scene, settings, source, cols, rows, indices, folder):
    import platform
    import bpy
    from pencilvox import volumes
    volumes.ensure_oiio_module()
    import OpenImageIO as oiio
    width, height = settings["size"]
    settings = dict(settings, source=source)
    tiles = pt.split(width, height, cols, rows)
    r = scene.render
    os.makedirs(folder, exist_ok=True)
    for k in indices:
        t = tiles[k]
        b = pt.border(t, width, height)
        r.border_min_x, r.border_max_x = b["min_x"], b["max_x"]
        r.border_min_y, r.border_max_y = b["min_y"], b["max_y"]
        stem = pt.tile_stem(cols, rows, k)
        image = os.path.join(folder, stem + pt.IMAGE_SUFFIX)
        manifest = os.path.join(folder, stem + pt.MANIFEST_SUFFIX)
        tmp = os.path.join(folder, ".%s.tmp-%d.exr" % (stem, os.getpid()))
        r.filepath = tmp
        log("rendering %s of %d x %d, %d samples, seed %d" % (t.describe(), width, height,
                                                                settings["samples"], settings["seed"]))
        t0 = time.time()
        try:
            try:
                result = bpy.ops.render.render(write_still=True)
            except RuntimeError as exc:
                raise RuntimeError("render of tile %d failed: %s" % (k, str(exc).strip()))
            if "FINISHED" not in result or not os.path.isfile(tmp):
                raise RuntimeError("render of tile %d failed: Blender wrote no image (%s)" % (k, ", ".join(result)))
            inp = oiio.ImageInput.open(tmp)
            got = (inp.spec().width, inp.spec().height)
            inp.close()
            if got != (t.width, t.height):
                raise RuntimeError("Blender rendered tile %d as %d x %d pixels, its rectangle is %d x %d"
                                   % ((k,) + got + (t.width, t.height)))
            dt = time.time() - t0
            if os.path.exists(manifest):
                os.remove(manifest)     # an older tile's manifest must not describe the new image
            os.replace(tmp, image)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
        machine = {"host": platform.node(), "cpu": cpu_model(), "threads": r.threads,
                   "render_seconds": round(dt, 3), "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        pt.write_json(manifest, pt.tile_manifest(t, cols, rows, width, height, settings, machine))
        log("tile %d rendered in %.2f s: %s" % (k, dt, image))


# -- the merge ---------------------------------------------------------------

def _grid_of(folder, text):
    """The grid of the tiles to merge: --tiles (CxR, or N if one grid in
    ``folder`` has N tiles), else the only grid there is."""
    grids = pt.grids_in(folder)
    found = ", ".join("%dx%d" % g for g in grids) or "none"
    if text:
        t = text.strip().lower()
        hits = [g for g in grids if ("%dx%d" % g == t.replace(" ", "") if "x" in t
                                     else t.isdigit() and g[0] * g[1] == int(t))]
        if len(hits) != 1:
            raise pt.TileError("--tiles %s: %s in %s (grids found: %s)"
                               % (text, "no such tiles" if not hits else "more than one grid", folder, found))
        return hits[0]
    if len(grids) != 1:
        raise pt.TileError("%s holds %s: say which with --tiles CxR"
                           % (folder, "no tiles" if not grids else "tiles of several grids (%s)" % found))
    return grids[0]


def merge_tiles(folder, grid_text=None, image=None, denoise=True, view_layer=None):
    """Merge the tiles in ``folder``; returns the path of merged-CxR.exr."""
    from pencilvox import volumes
    volumes.ensure_oiio_module()
    folder = os.path.abspath(folder)
    if not os.path.isdir(folder):
        raise pt.TileError("no such folder: %s" % folder)
    cols, rows = _grid_of(folder, grid_text)
    manifests = pt.read_manifests(folder, cols, rows)
    for warning in pt.check_tiles(manifests, cols, rows):
        log("warning: " + warning)
    first = manifests[0]
    width, height = first["size"]
    settings = first["settings"]
    tiles = pt.split(width, height, cols, rows)
    images = []
    for t in tiles:
        path = os.path.join(folder, manifests[t.index]["image"])
        if not os.path.isfile(path):
            raise pt.TileError("tile %d's image %s is missing (render it again with --tile %d)"
                               % (t.index, path, t.index))
        w, h, channels = pt.read_exr(path)
        if (w, h) != (t.width, t.height):
            raise pt.TileError("%s is %d x %d pixels, %s" % (path, w, h, t.describe()))
        images.append(channels)
    merged = pt.merge(width, height, tiles, images)
    out = os.path.join(folder, pt.merged_name(cols, rows))
    pt.write_exr(out, merged)
    log("merged %d tiles (%dx%d) into %s: %d x %d, %d channels"
        % (len(tiles), cols, rows, out, width, height, len(merged)))
    if image:
        final_image(merged, settings, os.path.abspath(image), denoise, view_layer)
    return out


def final_image(merged, settings, path, denoise, view_layer):
    import numpy as np
    from pencilvox.core import postfilter
    layers = settings["layers"]
    layer = view_layer or layers[0]
    if layer not in layers:
        raise UsageError("--view-layer %r: the tiles have %s" % (layer, ", ".join(layers)))
    names = pt.combined_channels(merged, layer)
    if len(names) != 4:
        raise pt.TileError("the tiles have no RGBA Combined pass of view layer %r" % layer)
    rgba = np.stack([merged[n] for n in names], axis=-1)
    dn = settings.get("denoise")
    if dn and layer in dn["layers"] and denoise:
        if pt.half_floats(rgba[..., :3]):
            log("warning: the tiles' Combined pass is in half floats: Blender's Grease Pencil render step ran "
                "over it (a Grease Pencil object in the render, such as a Pencilvox drawing's hidden guides, in "
                "Blender 4.5 and 5.0), which a single render does after its denoising and the tiles before "
                "it: the denoised print will differ from the single render by up to two half-float steps "
                "(measured 4e-4 at most); without Grease Pencil in the view layer (View Layer > Filter) it is exact")
        t0 = time.time()
        passes = {p: pt.combined_channels(merged, layer, p) for p in DENOISE_PASSES[dn["input_passes"]]}
        rgba[..., :3] = oidn_denoise(rgba, {p: np.stack([merged[n] for n in c], axis=-1)
                                            for p, c in passes.items()}, dn, settings)
        log("denoised the merged image (OpenImageDenoise, %s, prefilter %s) in %.2f s"
            % (dn["input_passes"], dn["prefilter"], time.time() - t0))
    elif dn and layer in dn["layers"]:
        log("not denoised (--no-denoise)")
    sigma = settings.get("postfilter_sigma_px") or 0.0
    if sigma > 0:
        rgba = postfilter.blur(rgba, sigma)
        log("reconstruction filter: Gaussian of %.2f px" % sigma)
    ext = os.path.splitext(path)[1].lower()
    if ext == ".exr":
        pt.write_exr(path, {c: rgba[..., i] for i, c in enumerate("RGBA")})
    else:
        scene = _merge_scene(settings)
        tmp = os.path.join(os.path.dirname(path), ".%s.tmp-%d.exr" % (os.path.basename(path), os.getpid()))
        dst = os.path.join(os.path.dirname(path), ".%s.tmp-%d%s" % (os.path.basename(path), os.getpid(), ext))
        try:
            pt.write_exr(tmp, {c: rgba[..., i] for i, c in enumerate("RGBA")})
            batch_render.filter_and_save(scene, tmp, dst, 0.0, batch_render.FORMATS[ext])
            os.replace(dst, path)
        finally:
            for p in (tmp, dst):
                if os.path.exists(p):
                    os.remove(p)
    log("wrote %s" % path)


MERGE_SCENE = "Pencilvox Merge"


def _merge_scene(settings):
    """A scene of its own for the merge's compositor and colour management,
    with the tiles' view transform, look, exposure, gamma and display."""
    import bpy
    scene = bpy.data.scenes.get(MERGE_SCENE) or bpy.data.scenes.new(MERGE_SCENE)
    r = scene.render
    r.resolution_x, r.resolution_y = settings["size"]
    r.resolution_percentage = 100
    r.use_border = False
    r.use_sequencer = False
    r.use_file_extension = False
    view = settings["view"]
    try:
        scene.display_settings.display_device = view["display_device"]
        scene.view_settings.view_transform = view["view_transform"]
        scene.view_settings.look = view["look"]
    except TypeError as exc:
        raise RuntimeError("this Blender cannot show the tiles' colours (%s, %s): %s"
                           % (view["view_transform"], view["look"], exc))
    scene.view_settings.exposure = view["exposure"]
    scene.view_settings.gamma = view["gamma"]
    # Blender's dither noise for 8-bit images: drawn differently when an image
    # is saved than when a render is written, so an 8-bit print differs from
    # the single render's by up to a level or two where it is on (measured;
    # identical with 0).
    r.dither_intensity = view.get("dither", 1.0)
    if view.get("use_curve_mapping"):
        log("warning: the scene's curve mapping is not carried to the final image")
    return scene


def _menu_value(socket, identifier):
    """A 5.0 menu socket's value for Cycles' enum identifier (ACCURATE -> Accurate)."""
    socket.default_value = identifier.replace("_", " ").title()


def oidn_denoise(rgba, guides, dn, settings):
    """RGB of the merged image denoised with OpenImageDenoise through the
    compositor's Denoise node, set as Cycles sets its own filter (HDR, the
    prefilter and quality, the same guide passes).  Measured: in 5.0.1 the
    same floats as Cycles' own denoised render of the whole frame; in 4.5.17
    the node itself differs from Cycles' call on some images, by up to 2.3e-6
    (blender_tests/test_print_tiles.py)."""
    import bpy
    from pencilvox import scene_setup
    if not scene_setup.oidn_available():
        raise RuntimeError("the tiles are to be denoised, but this Blender %s has no OpenImageDenoise: "
                           "merge with the Blender that rendered them (%s), or --no-denoise"
                           % (bpy.app.version_string, settings["blender"]))
    if bpy.app.version_string != settings["blender"]:
        log("warning: merging in Blender %s tiles of %s: its OpenImageDenoise may differ from theirs"
            % (bpy.app.version_string, settings["blender"]))
    scene = _merge_scene(settings)
    r = scene.render
    for attr, value in (("compositor_device", 'CPU'), ("compositor_denoise_device", 'CPU'),
                        ("compositor_precision", 'FULL')):
        if hasattr(r, attr):
            setattr(r, attr, value)
    if dn.get("quality") and hasattr(r, "compositor_denoise_final_quality"):
        r.compositor_denoise_final_quality = dn["quality"]
    r.use_compositing = True
    folder = bpy.app.tempdir or "/tmp"
    files, images = [], []
    tree, final = scene_setup.composite_tree(scene)
    try:
        node = tree.nodes.new("CompositorNodeDenoise")
        inputs = {"Image": rgba, "Albedo": guides.get("Denoising Albedo"), "Normal": guides.get("Denoising Normal")}
        for name, data in inputs.items():
            if data is None:
                continue
            path = os.path.join(folder, "pencilvox-denoise-%s-%d.exr" % (name.lower(), os.getpid()))
            pt.write_exr(path, {c: data[..., i] for i, c in enumerate("RGBA"[:data.shape[-1]])})
            files.append(path)
            img = bpy.data.images.load(path, check_existing=False)
            img.colorspace_settings.name = "Non-Color"      # the floats as they are
            images.append(img)
            src = tree.nodes.new("CompositorNodeImage")
            src.image = img
            tree.links.new(src.outputs["Image"], node.inputs[name])
        if "Prefilter" in node.inputs:                  # 5.0: the settings are menu sockets
            _menu_value(node.inputs["Prefilter"], dn["prefilter"])
            node.inputs["HDR"].default_value = True
        else:
            node.prefilter = dn["prefilter"]
            node.use_hdr = True
            if "HDR" in node.inputs:
                node.inputs["HDR"].default_value = True
            if hasattr(node, "quality") and dn.get("quality"):
                node.quality = dn["quality"]
        tree.links.new(node.outputs["Image"], final)
        out = os.path.join(folder, "pencilvox-denoised-%d.exr" % os.getpid())
        files.append(out)
        batch_render.set_format(r.image_settings, "OPEN_EXR", depth="32")
        r.filepath = out
        result = bpy.ops.render.render(write_still=True, scene=scene.name)
        if "FINISHED" not in result or not os.path.isfile(out):
            raise RuntimeError("the compositor's Denoise wrote no image (%s)" % ", ".join(result))
        w, h, ch = pt.read_exr(out)
        if (w, h) != rgba.shape[1::-1]:
            raise RuntimeError("the compositor's Denoise gave %d x %d pixels" % (w, h))
        import numpy as np
        return np.stack([ch[c] for c in "RGB"], axis=-1)
    finally:
        for img in images:
            bpy.data.images.remove(img)
        for path in files:
            if os.path.exists(path):
                os.remove(path)


# -- the script ----------------------------------------------------------------

def run(a):
    import bpy
    grid = None
    if a.tile is not None or a.save_blend:
        scene, source, sigma = open_scene(a)
        if a.save_blend:
            path = os.path.abspath(a.save_blend)
            bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
            log("saved scene %s" % path)
            if a.vdb:      # the tiles then come from the .blend: the same scene, identified by it
                source = {"kind": "blend", "name": os.path.basename(path), "sha256": pt.file_sha256(path),
                          "scene": scene.name}
        if a.tile is not None:
            width, height = effective_size(scene)
            try:
                cols, rows = pt.parse_grid(a.tiles, width, height)
                indices = pt.parse_tile_indices(a.tile, cols * rows)
            except pt.TileError as exc:
                raise UsageError(str(exc))
            grid = "%dx%d" % (cols, rows)
            missing = missing_volume_files(scene)
            if missing:
                raise UsageError("the scene's canvas is missing here: %s (the .blend reads its canvas files by path: every "
                                 "farm machine needs them at the same place, relative to the .blend if the path is)"
                                 % "; ".join("volume %r reads %s" % m for m in missing))
            log("%d x %d in %s tiles; rendering %s" % (width, height, grid, ", ".join(map(str, indices))))
            settings = prepare_tiles(scene, sigma)
            render_tiles(scene, settings, source, cols, rows, indices, os.path.abspath(a.output))
    if a.merge is not None:
        merge_tiles(a.output, grid or a.tiles, a.merge or None, a.denoise, a.view_layer)
    return 0


def main(argv=None):
    return batch_render.run_script(PROG, batch_render.script_args(sys.argv if argv is None else argv, script=__file__),
                                   parse_args, run, bad_input=(UsageError, pt.TileError))


if __name__ == "__main__":
    code = main()
    if code:
        sys.exit(code)
