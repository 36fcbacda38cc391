# SPDX-License-Identifier: GPL-3.0-or-later
"""Child process of test_install_extension.py: a Blender 4.2+ whose user
profile is a fresh temporary folder (the parent sets BLENDER_USER_RESOURCES
and friends) installs the extension zip with Install from Disk, and checks
it from the inside.

    PYTHON extension_child.py -- ZIP PROFILE WORKDIR PHASE RESULT_JSON
    blender -b --factory-startup --python extension_child.py -- ZIP ...

PHASE "install": install, enable, ``_pencilvox`` from the installed wheel.
PHASE "bake": the same, then new_drawing, Grease Pencil v3 strokes written
through Blender's own API on the "Pencil" layer, bake, pigment read back.
Failures are assertions (exit status 1); RESULT_JSON gets what was seen.
"""
import json
import os
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
ZIP, PROFILE, WORKDIR, PHASE, RESULT = argv[:5]
EXT_KEY = "bl_ext.user_default.pencilvox"
result = {"blender": bpy.app.version_string, "phase": PHASE}


def save():
    with open(RESULT, "w") as fh:
        json.dump(result, fh, indent=1)


def real(p):
    return os.path.realpath(p)


def under(path, folder):
    path, folder = real(path), real(folder)
    return path == folder or path.startswith(folder + os.sep)


def mapped_files():
    """Shared objects mapped into this process (/proc/self/maps)."""
    out = set()
    with open("/proc/self/maps") as fh:
        for line in fh:
            parts = line.split(None, 5)
            if len(parts) == 6 and ".so" in parts[5]:
                out.add(parts[5].strip())
    return out


def install():
    # The profile: every user folder Blender uses is inside PROFILE.
    for kind in ("CONFIG", "SCRIPTS", "EXTENSIONS", "DATAFILES"):
        path = bpy.utils.user_resource(kind)
        result["user_" + kind.lower()] = path
        assert under(path, PROFILE), "%s folder %s is not in the fresh profile %s" % (kind, path, PROFILE)
    assert EXT_KEY not in bpy.context.preferences.addons, "pencilvox enabled before the install"
    assert "_pencilvox" not in sys.modules

    r = bpy.ops.extensions.package_install_files(filepath=ZIP, repo="user_default", enable_on_install=True)
    result["install"] = sorted(r)
    assert r == {'FINISHED'}, r
    assert EXT_KEY in bpy.context.preferences.addons, sorted(bpy.context.preferences.addons.keys())
    mod = sys.modules[EXT_KEY]
    installed = os.path.dirname(mod.__file__)
    result["addon_dir"] = installed
    assert under(installed, os.path.join(bpy.utils.user_resource('EXTENSIONS'), "user_default", "pencilvox"))
    assert hasattr(bpy.types, "PENCILVOX_OT_bake") and hasattr(bpy.types.Scene, "pencilvox")

    import tomllib
    with open(os.path.join(installed, "blender_manifest.toml"), "rb") as fh:
        manifest = tomllib.load(fh)
    result["manifest_version"] = manifest["version"]

    pv = mod.native()
    assert pv is not None, "the installed extension cannot import _pencilvox"
    result["native_file"] = pv.__file__
    result["native_version"] = pv.__version__
    # Blender unpacked the bundled wheel into its extension site-packages.
    site = os.path.dirname(pv.__file__)
    assert under(site, bpy.utils.user_resource('EXTENSIONS')), pv.__file__
    assert os.path.basename(site) == "site-packages", pv.__file__
    assert pv is sys.modules["_pencilvox"], "native() should be the top-level _pencilvox"
    assert pv.__version__ == manifest["version"], (pv.__version__, manifest["version"])

    # Its shared libraries come from the wheel (pencilvox_native.libs), not from
    # the system: no Debian copy of OpenVDB, OIIO, TBB, Blosc, Boost is mapped.
    maps = mapped_files()
    libs_dir = os.path.join(site, "pencilvox_native.libs")
    from_wheel = sorted(os.path.basename(p) for p in maps if under(p, libs_dir))
    system = sorted(p for p in maps if p.startswith(("/usr/lib/", "/lib/"))
                    and os.path.basename(p).startswith(("libopenvdb", "libOpenImageIO", "libtbb",
                                                        "libblosc", "libboost", "libImath",
                                                        "libOpenEXR", "libfmt")))
    result["libs_from_wheel"] = len(from_wheel)
    result["system_solver_libs"] = system
    assert any(n.startswith("libopenvdb-") for n in from_wheel), from_wheel[:20]
    assert any(n.startswith("libOpenImageIO-") for n in from_wheel), from_wheel[:20]
    assert not system, system
    save()
    return mod, pv


def _world(scene, drawing, x, y):
    from mathutils import Matrix, Vector
    vs = scene.pencilvox.sheet.voxel_size_mm / 1000.0
    return Matrix(drawing.sheet_matrix(scene)) @ Vector((x * vs, y * vs, 7 * vs))


def draw_and_bake(mod, pv):
    import numpy as np
    scene = bpy.context.scene
    s = scene.pencilvox
    s.sheet.preset = "small"
    s.sheet.size_x, s.sheet.size_y, s.sheet.depth = 96, 64, 5
    s.sheet.seed = 11
    # Saved first, so the canvas cache goes beside the .blend.
    blend = os.path.join(WORKDIR, "drawing.blend")
    assert bpy.ops.wm.save_as_mainfile(filepath=blend) == {'FINISHED'}
    r = bpy.ops.pencilvox.new_drawing()
    result["new_drawing"] = sorted(r)
    assert r == {'FINISHED'}, r
    ob = mod.drawing.find_drawing(scene)
    assert ob is not None and ob.type == 'GREASEPENCIL', ob
    layer = ob.data.layers["Pencil"]

    # Grease Pencil v3, the raw API: a frame's drawing holds the strokes.
    vs = s.sheet.voxel_size_mm / 1000.0
    m = ob.matrix_world @ layer.matrix_local
    inv, scale = m.inverted(), m.to_scale()[0]
    frame = layer.current_frame() or layer.frames[0]
    d = frame.drawing
    n_before = len(d.strokes)
    strokes = 4
    for i in range(strokes):
        y = 10 + 5 * i
        pts = [(8, y), (48, y + 2), (88, y + 1)]
        d.add_strokes([len(pts)])
        st = d.strokes[len(d.strokes) - 1]
        for j, (x, yy) in enumerate(pts):
            p = st.points[j]
            p.position = inv @ _world(scene, mod.drawing, x, yy)
            p.radius = 3.0 * vs / scale          # 6 voxels wide
            p.opacity = 0.9
        st.material_index = ob.active_material_index
    ob.data.update_tag()
    bpy.context.view_layer.update()
    result["strokes"] = len(d.strokes) - n_before
    assert result["strokes"] == strokes

    r = bpy.ops.pencilvox.bake()
    result["bake"] = sorted(r)
    result["bake_status"] = s.bake.status
    assert r == {'FINISHED'}, (r, s.bake.status)
    assert s.bake.baked_operations == strokes, (s.bake.baked_operations, s.bake.status)

    # The pigment, read back from the file the bake wrote, by the installed
    # module (a fresh read, not the canvas kept in memory).
    cache = bpy.path.abspath(s.bake.cache_dir)
    assert under(cache, WORKDIR), cache
    canvas_path = os.path.join(cache, "canvas.vdb")
    pigment_path = os.path.join(cache, "pigment.vdb")
    assert os.path.isfile(canvas_path) and os.path.isfile(pigment_path), os.listdir(cache)
    grids = {g["name"]: g["active_voxels"] for g in pv.list_grids(pigment_path)}
    result["pigment_file_grids"] = grids
    assert grids.get("pigment_k", 0) > 0 and grids.get("pigment_s", 0) > 0, grids
    amount = np.asarray(pv.read_vdb(canvas_path).pigment())
    result["pigment_sum"] = float(amount.sum())
    result["pigment_voxels"] = int((amount > 0).sum())
    assert result["pigment_sum"] > 0 and result["pigment_voxels"] > 0, result
    pig = s.pigment_object
    assert pig is not None and pig.type == 'VOLUME'
    assert {"pigment_k", "pigment_s"} <= {g.name for g in pig.data.grids}
    save()


def main():
    mod, pv = install()
    if PHASE == "bake":
        draw_and_bake(mod, pv)
    result["ok"] = True
    save()
    print("extension_child: %s ok in Blender %s" % (PHASE, bpy.app.version_string), flush=True)


try:
    main()
except BaseException as exc:
    result["error"] = "%s: %s" % (type(exc).__name__, exc)
    save()
    raise
