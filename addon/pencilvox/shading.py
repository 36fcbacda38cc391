# SPDX-License-Identifier: GPL-3.0-or-later
"""The Cycles volume material of a Pencilvox canvas (ARCHITECTURE 6).

The material is two node groups an artist can open (Tab on the group node):

* "Pencilvox Paper": the paper color transfer function of core/transfer.py.
  Occupancy (pulp + talc) -> Map Range SMOOTHSTEP from threshold + start to
  threshold + start + width -> optical depth per voxel
  tau = Solid Density * ramp + Loose Density * occupancy -> Volume Scatter
  (white, albedo 1) with sigma_s = tau / vs, plus a Volume Absorption with
  sigma_a = ratio_rgb * sigma_s that tints it to the Paper Color
  (ratio = 3/8 K/S of the color, Kubelka-Munk; core/optics.paper_absorption_ratio).
* "Pencilvox Pigment": Volume Absorption sigma_a = K Scale * Strength * K / vs
  and Volume Scatter sigma_s = S Scale * Strength * S / vs, from the pigment_k
  and pigment_s grids; each RGB vector v is fed as Density = max(v) and Color
  = v / max(v) (scatter) or 1 - v / max(v) (absorption), because Cycles gives
  sigma_s = Density * Color and sigma_a = Density * (1 - Color).

The material itself holds the Attribute nodes (every grid is read through one:
a volume whose shader references no grid is culled by Cycles), a Value node
``pv_inv_voxel_size`` (1 / voxel size in metres, fed to both groups) and the
two group nodes ``pv_paper`` and ``pv_pigment``, whose inputs carry this
canvas's settings (paper color, solid threshold from the file, ...).  The
groups are shared by every canvas of the .blend and rebuilt when their
``pencilvox_group_version`` is older than transfer.GROUP_VERSION.
"""
import bpy

from .core import optics, transfer

NODE_PREFIX = "pv_"
PAPER_NODE = NODE_PREFIX + "paper"
PIGMENT_NODE = NODE_PREFIX + "pigment"
PAPER_COLOR_NODE = NODE_PREFIX + "paper_color"        # the paper's color (an RGB node)
PAPER_RESPONSE_NODE = NODE_PREFIX + "paper_response"  # its Cycles calibration (RGB Curves)

_SOCKET_TYPES = {"float": "NodeSocketFloat", "color": "NodeSocketColor",
                 "vector": "NodeSocketVector", "shader": "NodeSocketShader"}


# ---------------------------------------------------------------- node helpers

def _link_or_set(links, src, sock):
    if src is None:
        return
    if isinstance(src, (int, float)):
        sock.default_value = float(src)
    elif isinstance(src, tuple):
        sock.default_value = src
    else:
        links.new(src, sock)


def _math(nodes, links, op, loc, a=None, b=None, label=None):
    n = nodes.new("ShaderNodeMath")
    n.operation = op
    n.location = loc
    if label:
        n.label = label
    _link_or_set(links, a, n.inputs[0])
    _link_or_set(links, b, n.inputs[1])
    return n.outputs[0]


def _vmath(nodes, links, op, loc, a=None, b=None, scale=None, label=None):
    n = nodes.new("ShaderNodeVectorMath")
    n.operation = op
    n.location = loc
    if label:
        n.label = label
    _link_or_set(links, a, n.inputs[0])
    _link_or_set(links, b, n.inputs[1])
    if scale is not None:
        _link_or_set(links, scale, n.inputs["Scale"])
    return n.outputs[0]


def _vector_max(nodes, links, vec, loc):
    x, y = loc
    sep = nodes.new("ShaderNodeSeparateXYZ")
    sep.location = (x, y)
    links.new(vec, sep.inputs[0])
    m = _math(nodes, links, 'MAXIMUM', (x + 160, y), sep.outputs[0], sep.outputs[1])
    return _math(nodes, links, 'MAXIMUM', (x + 320, y), m, sep.outputs[2], label="max(v)")


def _split(nodes, links, vec, absorption, loc):
    """(Density, Color) sockets of a Cycles volume node yielding the coefficient vector vec."""
    x, y = loc
    mx = _vector_max(nodes, links, vec, (x, y))
    inv = _math(nodes, links, 'DIVIDE', (x + 480, y), 1.0, mx)      # 1 / 0 -> 0 in Cycles
    color = _vmath(nodes, links, 'SCALE', (x + 640, y), vec, scale=inv, label="v / max(v)")
    if absorption:
        color = _vmath(nodes, links, 'SUBTRACT', (x + 800, y), (1.0, 1.0, 1.0), color,
                       label="1 - v / max(v)")
    return mx, color


def _has_interface(ng):
    """Blender 4.0+ declares a group's sockets in ``ng.interface`` (inputs / outputs are gone)."""
    return hasattr(ng, "interface")


def _sockets(ng, outputs):
    """The group's declared input (or output) sockets, in order, in either API."""
    if _has_interface(ng):
        kind = 'OUTPUT' if outputs else 'INPUT'
        return [it for it in ng.interface.items_tree
                if it.item_type == 'SOCKET' and it.in_out == kind]
    return list(ng.outputs if outputs else ng.inputs)


def _interface(ng, specs, outputs):
    for s in specs:
        if _has_interface(ng):
            sock = ng.interface.new_socket(s.name, in_out='OUTPUT' if outputs else 'INPUT',
                                           socket_type=_SOCKET_TYPES[s.kind])
        else:
            sock = (ng.outputs if outputs else ng.inputs).new(_SOCKET_TYPES[s.kind], s.name)
        if s.default is not None and hasattr(sock, "default_value"):
            sock.default_value = s.default
        if s.min is not None and hasattr(sock, "min_value"):
            sock.min_value = s.min
        if s.max is not None and hasattr(sock, "max_value"):
            sock.max_value = s.max
        if s.description and hasattr(sock, "description"):
            sock.description = s.description


def _new_group(name, inputs, outputs):
    ng = bpy.data.node_groups.get(name)
    if ng is not None and ng.bl_idname != "ShaderNodeTree":
        ng = None
    if ng is None:
        ng = bpy.data.node_groups.new(name, "ShaderNodeTree")
    ng.nodes.clear()
    if _has_interface(ng):
        ng.interface.clear()
    else:
        ng.inputs.clear()
        ng.outputs.clear()
    _interface(ng, inputs, False)
    _interface(ng, outputs, True)
    ng["pencilvox_group_version"] = transfer.GROUP_VERSION
    return ng


def _group_is_current(ng, inputs, outputs):
    return (ng is not None and ng.bl_idname == "ShaderNodeTree"
            and ng.get("pencilvox_group_version") == transfer.GROUP_VERSION
            and [s.name for s in _sockets(ng, False)] == transfer.input_names(inputs)
            and [s.name for s in _sockets(ng, True)] == transfer.input_names(outputs))


# ---------------------------------------------------------------- the groups

def _build_paper_group():
    ng = _new_group(transfer.PAPER_GROUP, transfer.PAPER_INPUTS, transfer.PAPER_OUTPUTS)
    nodes, links = ng.nodes, ng.links
    gi = nodes.new("NodeGroupInput")
    gi.location = (-900, 0)
    go = nodes.new("NodeGroupOutput")
    go.location = (1100, 0)
    i = gi.outputs

    # The ramp: from threshold + start to threshold + start + width.
    lo = _math(nodes, links, 'ADD', (-650, 250), i["Solid Threshold"], i["Ramp Start"],
               label="ramp from")
    hi = _math(nodes, links, 'ADD', (-650, 100), lo, i["Ramp Width"], label="ramp to")
    ramp = nodes.new("ShaderNodeMapRange")
    ramp.name = "Solid Ramp"
    ramp.label = "Solid ramp (smoothstep)"
    ramp.data_type = 'FLOAT'
    ramp.interpolation_type = 'SMOOTHSTEP'
    ramp.clamp = True
    ramp.location = (-450, 200)
    links.new(i["Occupancy"], ramp.inputs["Value"])
    links.new(lo, ramp.inputs["From Min"])
    links.new(hi, ramp.inputs["From Max"])
    ramp.inputs["To Min"].default_value = 0.0
    ramp.inputs["To Max"].default_value = 1.0
    solid = _math(nodes, links, 'MULTIPLY', (-250, 200), ramp.outputs["Result"],
                  i["Solid Density"], label="solid part")
    loose = _math(nodes, links, 'MULTIPLY', (-250, 0), i["Occupancy"], i["Loose Density"],
                  label="loose part")
    tau = _math(nodes, links, 'ADD', (-80, 100), solid, loose, label="optical depth / voxel")
    sigma_s = _math(nodes, links, 'MULTIPLY', (100, 100), tau, i["Inverse Voxel Size"],
                    label="sigma_s (1/m)")

    scatter = nodes.new("ShaderNodeVolumeScatter")
    scatter.name = "Paper Scatter"
    scatter.location = (600, 200)
    scatter.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    links.new(sigma_s, scatter.inputs["Density"])
    links.new(i["Anisotropy"], scatter.inputs["Anisotropy"])

    # Tint: sigma_a = ratio * sigma_s, ratio = 3/8 (1 - c)^2 / (2 c) per channel.
    c = i["Paper Color"]
    one_minus = _vmath(nodes, links, 'SUBTRACT', (-650, -250), (1.0, 1.0, 1.0), c, label="1 - c")
    sq = _vmath(nodes, links, 'MULTIPLY', (-480, -250), one_minus, one_minus, label="(1 - c)^2")
    cmin = _vmath(nodes, links, 'MAXIMUM', (-480, -400), c, (1e-4, 1e-4, 1e-4), label="max(c, 1e-4)")
    ks = _vmath(nodes, links, 'DIVIDE', (-310, -300), sq, cmin)
    ratio = _vmath(nodes, links, 'SCALE', (-150, -300), ks, scale=0.375 / 2.0,
                   label="sigma_a / sigma_s")
    r_max, r_color = _split(nodes, links, ratio, True, (0, -450))
    tint_d = _math(nodes, links, 'MULTIPLY', (600, -250), sigma_s, r_max, label="tint density")
    tint = nodes.new("ShaderNodeVolumeAbsorption")
    tint.name = "Paper Tint"
    tint.location = (800, -200)
    links.new(tint_d, tint.inputs["Density"])
    links.new(r_color, tint.inputs["Color"])

    add = nodes.new("ShaderNodeAddShader")
    add.location = (900, 100)
    links.new(scatter.outputs[0], add.inputs[0])
    links.new(tint.outputs[0], add.inputs[1])
    links.new(add.outputs[0], go.inputs["Volume"])
    links.new(sigma_s, go.inputs["Scattering"])
    return ng


def _build_pigment_group():
    ng = _new_group(transfer.PIGMENT_GROUP, transfer.PIGMENT_INPUTS, transfer.PIGMENT_OUTPUTS)
    nodes, links = ng.nodes, ng.links
    gi = nodes.new("NodeGroupInput")
    gi.location = (-900, 0)
    go = nodes.new("NodeGroupOutput")
    go.location = (1300, 0)
    i = gi.outputs
    common = _math(nodes, links, 'MULTIPLY', (-700, -300), i["Strength"], i["Inverse Voxel Size"],
                   label="strength / vs")
    k_f = _math(nodes, links, 'MULTIPLY', (-500, 250), i["K Scale"], common)
    s_f = _math(nodes, links, 'MULTIPLY', (-500, -250), i["S Scale"], common)
    sig_a = _vmath(nodes, links, 'SCALE', (-320, 250), i["K"], scale=k_f, label="sigma_a (1/m)")
    sig_s = _vmath(nodes, links, 'SCALE', (-320, -250), i["S"], scale=s_f, label="sigma_s (1/m)")
    kd, kc = _split(nodes, links, sig_a, True, (-150, 250))
    sd, sc = _split(nodes, links, sig_s, False, (-150, -250))
    absorb = nodes.new("ShaderNodeVolumeAbsorption")
    absorb.name = "Pigment Absorption"
    absorb.location = (900, 250)
    links.new(kd, absorb.inputs["Density"])
    links.new(kc, absorb.inputs["Color"])
    scat = nodes.new("ShaderNodeVolumeScatter")
    scat.name = "Pigment Scatter"
    scat.location = (900, -250)
    links.new(sd, scat.inputs["Density"])
    links.new(sc, scat.inputs["Color"])
    add = nodes.new("ShaderNodeAddShader")
    add.location = (1100, 0)
    links.new(absorb.outputs[0], add.inputs[0])
    links.new(scat.outputs[0], add.inputs[1])
    links.new(add.outputs[0], go.inputs["Volume"])
    return ng


def paper_group():
    """The shared "Pencilvox Paper" node group (built or rebuilt if needed)."""
    ng = bpy.data.node_groups.get(transfer.PAPER_GROUP)
    if not _group_is_current(ng, transfer.PAPER_INPUTS, transfer.PAPER_OUTPUTS):
        ng = _build_paper_group()
    return ng


def pigment_group():
    """The shared "Pencilvox Pigment" node group (built or rebuilt if needed)."""
    ng = bpy.data.node_groups.get(transfer.PIGMENT_GROUP)
    if not _group_is_current(ng, transfer.PIGMENT_INPUTS, transfer.PIGMENT_OUTPUTS):
        ng = _build_pigment_group()
    return ng


# ---------------------------------------------------------------- the material

def _attribute(nodes, grid, loc):
    n = nodes.new("ShaderNodeAttribute")
    n.attribute_type = 'GEOMETRY'
    n.attribute_name = grid
    n.name = NODE_PREFIX + "grid_" + grid
    n.label = grid
    n.location = loc
    return n


def _group_node(nodes, ng, name, loc):
    n = nodes.new("ShaderNodeGroup")
    n.node_tree = ng
    n.name = name
    n.label = ng.name
    n.location = loc
    n.width = 240
    return n


def build_canvas_material(name, voxel_size_m, paper=transfer.DEFAULT_PAPER,
                          paper_density=None, pigment_strength=1.0,
                          anisotropy=transfer.ANISOTROPY, solid_threshold=None,
                          ramp_start=None, ramp_width=None, loose_density=None,
                          has_pigment=True, has_paper=True, calibrated=True):
    """A new material "<name> Pencilvox" for a canvas of voxel size ``voxel_size_m``.

    ``paper``: a look of transfer.PAPER_LOOKS (data/paper_looks.json: color and
    transfer function) or a linear RGB triple (the white look's transfer
    function in that color); ``paper_density`` (Solid Density), ``ramp_start``,
    ``ramp_width``, ``loose_density``: None takes the look's value;
    ``solid_threshold``: the file's pencilvox_solid_threshold (None: 0.5);
    ``has_paper`` / ``has_pigment``: False leaves that part out (compositing
    layers: scene_setup.setup_layers); ``calibrated=False`` feeds the color to
    the tint as it is (scripts/calibrate-paper-looks.py measures that).
    """
    look = transfer.paper_look(paper if isinstance(paper, str) else transfer.DEFAULT_PAPER)
    paper_rgb = look.color if isinstance(paper, str) else tuple(float(c) for c in paper)
    if len(paper_rgb) != 3:
        raise ValueError("paper color must be 3 numbers, got %r" % (paper,))
    paper_density = look.solid_density if paper_density is None else paper_density
    ramp_start = look.ramp_start if ramp_start is None else ramp_start
    ramp_width = look.ramp_width if ramp_width is None else ramp_width
    loose_density = look.loose_density if loose_density is None else loose_density
    inv_vs = optics.per_voxel_to_density(1.0, voxel_size_m)  # 1 / vs, checks vs > 0
    threshold = transfer.DEFAULT_SOLID_THRESHOLD if solid_threshold is None \
        else float(solid_threshold)

    mat = bpy.data.materials.new(name + " Pencilvox")
    mat["pencilvox_material"] = 1
    mat["pencilvox_paper_rgb"] = list(paper_rgb)
    mat["pencilvox_paper_look"] = look.name if isinstance(paper, str) else "custom"
    # The ramp makes a surface sharper than a voxel: march it in half voxels.
    mat.cycles.volume_step_rate = transfer.VOLUME_STEP_RATE
    if bpy.app.version < (5, 0, 0):     # always on from 5.0 (use_nodes deprecated)
        mat.use_nodes = True
    nt = mat.node_tree
    nodes, links = nt.nodes, nt.links
    nodes.clear()

    out = nodes.new("ShaderNodeOutputMaterial")
    out.target = 'CYCLES'
    out.location = (900, 0)

    v_inv = nodes.new("ShaderNodeValue")
    v_inv.name = NODE_PREFIX + "inv_voxel_size"
    v_inv.label = "1 / voxel size (1/m)"
    v_inv.outputs[0].default_value = inv_vs
    v_inv.location = (-400, 350)

    # Occupancy pulp + talc: the "paper" grid of format 2 files (already the
    # sum, at render precision), or "pulp" + "talc" of format 1 files. A grid
    # a file lacks reads 0 in Cycles, so one material renders both formats.
    a_paper = _attribute(nodes, "paper", (-800, 250))
    a_pulp = _attribute(nodes, "pulp", (-800, 50))
    a_talc = _attribute(nodes, "talc", (-800, -150))
    pulp_talc = _math(nodes, links, 'ADD', (-600, 100), a_pulp.outputs["Fac"], a_talc.outputs["Fac"],
                      label="pulp + talc (format 1)")
    occ = _math(nodes, links, 'ADD', (-380, 100), a_paper.outputs["Fac"], pulp_talc, label="paper occupancy")
    g_paper = _group_node(nodes, paper_group(), PAPER_NODE, (-100, 150))
    gin = g_paper.inputs
    links.new(occ, gin["Occupancy"])
    _paper_color_nodes(nodes, links, paper_rgb, look if calibrated else None, gin["Paper Color"])
    gin["Solid Threshold"].default_value = threshold
    gin["Ramp Start"].default_value = float(ramp_start)
    gin["Ramp Width"].default_value = float(ramp_width)
    gin["Solid Density"].default_value = float(paper_density)
    gin["Loose Density"].default_value = float(loose_density)
    gin["Anisotropy"].default_value = float(anisotropy)
    links.new(v_inv.outputs[0], gin["Inverse Voxel Size"])
    result = g_paper.outputs["Volume"] if has_paper else None

    if has_pigment:
        a_k = _attribute(nodes, "pigment_k", (-600, -250))
        a_s = _attribute(nodes, "pigment_s", (-600, -450))
        g_pig = _group_node(nodes, pigment_group(), PIGMENT_NODE, (-100, -300))
        pin = g_pig.inputs
        links.new(a_k.outputs["Vector"], pin["K"])
        links.new(a_s.outputs["Vector"], pin["S"])
        pin["Strength"].default_value = float(pigment_strength)
        links.new(v_inv.outputs[0], pin["Inverse Voxel Size"])
        if result is None:
            result = g_pig.outputs["Volume"]
        else:
            add = nodes.new("ShaderNodeAddShader")
            add.location = (600, 0)
            links.new(result, add.inputs[0])
            links.new(g_pig.outputs["Volume"], add.inputs[1])
            result = add.outputs[0]

    if result is None:
        raise ValueError("a canvas material needs the paper or the pigment")
    links.new(result, out.inputs["Volume"])
    return mat


def _paper_color_nodes(nodes, links, rgb, look, socket):
    """The paper's color (node PAPER_COLOR_NODE, what the artist edits)
    through the look's Cycles tint calibration (PAPER_RESPONSE_NODE, an RGB
    Curves node whose combined curve is transfer.tint_response_curve) into
    ``socket``, the paper group's Paper Color."""
    color = nodes.new("ShaderNodeRGB")
    color.name = PAPER_COLOR_NODE
    color.label = "Paper Color"
    color.outputs[0].default_value = (*rgb, 1.0)
    color.location = (-600, 400)
    curve = nodes.new("ShaderNodeRGBCurve")
    curve.name = PAPER_RESPONSE_NODE
    curve.label = "Cycles tint calibration"
    curve.location = (-380, 400)
    points = transfer.tint_response_curve(look) if look is not None else [(0.0, 0.0), (1.0, 1.0)]
    c = curve.mapping.curves[3]     # the combined (C) curve
    while len(c.points) > 2:
        c.points.remove(c.points[-1])
    c.points[0].location = points[0]
    c.points[1].location = points[-1]
    for x, y in points[1:-1]:
        c.points.new(x, y)
    for pt in c.points:
        pt.handle_type = 'VECTOR'   # piecewise linear, as transfer.cycles_tint_color
    curve.mapping.update()
    links.new(color.outputs[0], curve.inputs["Color"])
    links.new(curve.outputs[0], socket)


def paper_color(mat):
    """The paper color of a canvas material (linear RGB); materials made
    before the calibration hold it in the paper group's input."""
    nodes = mat.node_tree.nodes
    if PAPER_COLOR_NODE in nodes:
        return tuple(nodes[PAPER_COLOR_NODE].outputs[0].default_value)[:3]
    return tuple(nodes[PAPER_NODE].inputs["Paper Color"].default_value)[:3]


def set_paper_color(mat, rgb):
    mat.node_tree.nodes[PAPER_COLOR_NODE].outputs[0].default_value = (*[float(c) for c in rgb], 1.0)


def build_pigment_material(name, voxel_size_m, strength=1.0):
    """A new pigment-only material "<name> Pencilvox Pigment" (the bake's
    pigment volume: its paper is an object of its own)."""
    mat = bpy.data.materials.new(name + " Pencilvox Pigment")
    mat["pencilvox_material"] = 1
    if bpy.app.version < (5, 0, 0):     # always on from 5.0 (use_nodes deprecated)
        mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    out.target = 'CYCLES'
    out.location = (500, 0)
    v_inv = nodes.new("ShaderNodeValue")
    v_inv.name = NODE_PREFIX + "inv_voxel_size"
    v_inv.outputs[0].default_value = optics.per_voxel_to_density(1.0, voxel_size_m)
    v_inv.location = (-400, 200)
    a_k = _attribute(nodes, "pigment_k", (-600, 0))
    a_s = _attribute(nodes, "pigment_s", (-600, -200))
    g = _group_node(nodes, pigment_group(), PIGMENT_NODE, (-100, 0))
    links.new(a_k.outputs["Vector"], g.inputs["K"])
    links.new(a_s.outputs["Vector"], g.inputs["S"])
    g.inputs["Strength"].default_value = float(strength)
    links.new(v_inv.outputs[0], g.inputs["Inverse Voxel Size"])
    links.new(g.outputs["Volume"], out.inputs["Volume"])
    return mat


def set_voxel_size(mat, voxel_size_m):
    """Update the 1 / voxel size factor of an existing canvas material."""
    mat.node_tree.nodes[NODE_PREFIX + "inv_voxel_size"].outputs[0].default_value = 1.0 / voxel_size_m


def set_paper_inputs(mat, **values):
    """Set inputs of the material's "Pencilvox Paper" node by name, e.g. Solid_Density=8."""
    node = mat.node_tree.nodes[PAPER_NODE]
    for key, v in values.items():
        node.inputs[key.replace("_", " ")].default_value = v
