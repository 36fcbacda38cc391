# SPDX-License-Identifier: GPL-3.0-or-later
"""The Cycles volume material of a Pencilvox canvas (DESIGN 6).

paper   = Volume Scatter (white, albedo 1) with sigma_s = paper_density *
          (pulp + talc) / vs, plus a weak Volume Absorption that tints it to
          the paper color (core.optics.paper_absorption_ratio);
pigment = Volume Absorption with sigma_a = k_scale * pigment_k / vs and
          Volume Scatter with sigma_s = s_scale * pigment_s / vs, each RGB
          vector split per voxel into Density = max(v) and Color = v / max(v)
          (scatter) or 1 - v / max(v) (absorption).
All scales are optical depths per voxel; see core/optics.py for the choice.
Every grid is read through an Attribute node: a volume whose shader references
no grid is culled by Cycles.  The tunable values are Value nodes named
``pv_*`` so a script or the UI can change them without rebuilding.
"""
import bpy

from .core import optics

NODE_PREFIX = "pv_"


def _value(nodes, name, label, value, loc):
    n = nodes.new("ShaderNodeValue")
    n.name = NODE_PREFIX + name
    n.label = label
    n.outputs[0].default_value = value
    n.location = loc
    return n


def _math(nodes, op, loc, a=None, b=None, links=None):
    n = nodes.new("ShaderNodeMath")
    n.operation = op
    n.location = loc
    for i, src in enumerate((a, b)):
        if src is None:
            continue
        if isinstance(src, (int, float)):
            n.inputs[i].default_value = float(src)
        else:
            links.new(src, n.inputs[i])
    return n


def _attribute(nodes, grid, loc):
    n = nodes.new("ShaderNodeAttribute")
    n.attribute_type = 'GEOMETRY'
    n.attribute_name = grid
    n.name = NODE_PREFIX + "grid_" + grid
    n.label = grid
    n.location = loc
    return n


def _vector_split(nodes, links, vec_socket, scale_socket, inv_vs_socket, absorption, x, y):
    """Per-voxel Density / Color sockets for an RGB coefficient vector (see module doc)."""
    sep = nodes.new("ShaderNodeSeparateXYZ")
    sep.location = (x, y)
    links.new(vec_socket, sep.inputs[0])
    m1 = _math(nodes, 'MAXIMUM', (x + 180, y), sep.outputs[0], sep.outputs[1], links)
    mx = _math(nodes, 'MAXIMUM', (x + 360, y), m1.outputs[0], sep.outputs[2], links)
    inv = _math(nodes, 'DIVIDE', (x + 540, y), 1.0, mx.outputs[0], links)  # safe: 1/0 -> 0
    norm = nodes.new("ShaderNodeVectorMath")
    norm.operation = 'SCALE'
    norm.location = (x + 720, y)
    links.new(vec_socket, norm.inputs[0])
    links.new(inv.outputs[0], norm.inputs["Scale"])
    color = norm.outputs[0]
    if absorption:
        sub = nodes.new("ShaderNodeVectorMath")
        sub.operation = 'SUBTRACT'
        sub.location = (x + 900, y)
        sub.inputs[0].default_value = (1.0, 1.0, 1.0)
        links.new(norm.outputs[0], sub.inputs[1])
        color = sub.outputs[0]
    d1 = _math(nodes, 'MULTIPLY', (x + 720, y - 200), mx.outputs[0], scale_socket, links)
    dens = _math(nodes, 'MULTIPLY', (x + 900, y - 200), d1.outputs[0], inv_vs_socket, links)
    return dens.outputs[0], color


def build_canvas_material(name, voxel_size_m, paper=optics.DEFAULT_PAPER,
                          paper_density=optics.PAPER_DENSITY_SCALE,
                          pigment_strength=1.0, anisotropy=optics.PAPER_ANISOTROPY,
                          has_pigment=True):
    """A new material "<name> Pencilvox" for a canvas of voxel size ``voxel_size_m``."""
    paper_rgb = optics.paper_preset(paper) if isinstance(paper, str) else tuple(paper)
    inv_vs = optics.per_voxel_to_density(1.0, voxel_size_m)  # 1 / vs, checks vs > 0
    mat = bpy.data.materials.new(name + " Pencilvox")
    mat["pencilvox_material"] = 1
    mat.use_nodes = True
    nt = mat.node_tree
    nodes, links = nt.nodes, nt.links
    nodes.clear()

    out = nodes.new("ShaderNodeOutputMaterial")
    out.target = 'CYCLES'
    out.location = (1900, 0)

    v_inv = _value(nodes, "inv_voxel_size", "1 / voxel size (1/m)", inv_vs, (-600, 300))
    v_paper = _value(nodes, "paper_density", "Paper optical depth / voxel", paper_density, (-600, 200))

    # Paper: pulp + talc.
    a_pulp = _attribute(nodes, "pulp", (-600, 0))
    a_talc = _attribute(nodes, "talc", (-600, -200))
    occ = _math(nodes, 'ADD', (-380, 0), a_pulp.outputs["Fac"], a_talc.outputs["Fac"], links)
    s1 = _math(nodes, 'MULTIPLY', (-200, 0), occ.outputs[0], v_paper.outputs[0], links)
    sig_s = _math(nodes, 'MULTIPLY', (-20, 0), s1.outputs[0], v_inv.outputs[0], links)
    scatter = nodes.new("ShaderNodeVolumeScatter")
    scatter.name = NODE_PREFIX + "paper_scatter"
    scatter.location = (700, 100)
    scatter.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    scatter.inputs["Anisotropy"].default_value = anisotropy
    links.new(sig_s.outputs[0], scatter.inputs["Density"])

    ratio = optics.paper_absorption_ratio(paper_rgb)
    r_max, r_color = optics.split_coefficients(ratio, absorption=True)
    tint = nodes.new("ShaderNodeVolumeAbsorption")
    tint.name = NODE_PREFIX + "paper_tint"
    tint.location = (700, -100)
    tint.inputs["Color"].default_value = (*r_color, 1.0)
    tint_d = _math(nodes, 'MULTIPLY', (400, -100), sig_s.outputs[0], r_max, links)
    tint_d.name = NODE_PREFIX + "paper_tint_ratio"
    links.new(tint_d.outputs[0], tint.inputs["Density"])
    mat["pencilvox_paper_rgb"] = list(paper_rgb)

    add = nodes.new("ShaderNodeAddShader")
    add.location = (1000, 0)
    links.new(scatter.outputs[0], add.inputs[0])
    links.new(tint.outputs[0], add.inputs[1])
    result = add.outputs[0]

    if has_pigment:
        v_k = _value(nodes, "pigment_k_scale", "Pigment K scale / voxel",
                     optics.PIGMENT_K_SCALE * pigment_strength, (-600, -450))
        v_s = _value(nodes, "pigment_s_scale", "Pigment S scale / voxel",
                     optics.PIGMENT_S_SCALE * pigment_strength, (-600, -550))
        a_k = _attribute(nodes, "pigment_k", (-600, -700))
        a_s = _attribute(nodes, "pigment_s", (-600, -1000))
        kd, kc = _vector_split(nodes, links, a_k.outputs["Vector"], v_k.outputs[0],
                               v_inv.outputs[0], True, -380, -700)
        sd, sc = _vector_split(nodes, links, a_s.outputs["Vector"], v_s.outputs[0],
                               v_inv.outputs[0], False, -380, -1000)
        absorb = nodes.new("ShaderNodeVolumeAbsorption")
        absorb.name = NODE_PREFIX + "pigment_absorption"
        absorb.location = (1000, -700)
        links.new(kc, absorb.inputs["Color"])
        links.new(kd, absorb.inputs["Density"])
        pscat = nodes.new("ShaderNodeVolumeScatter")
        pscat.name = NODE_PREFIX + "pigment_scatter"
        pscat.location = (1000, -1000)
        links.new(sc, pscat.inputs["Color"])
        links.new(sd, pscat.inputs["Density"])
        add2 = nodes.new("ShaderNodeAddShader")
        add2.location = (1300, -400)
        links.new(absorb.outputs[0], add2.inputs[0])
        links.new(pscat.outputs[0], add2.inputs[1])
        add3 = nodes.new("ShaderNodeAddShader")
        add3.location = (1600, 0)
        links.new(result, add3.inputs[0])
        links.new(add2.outputs[0], add3.inputs[1])
        result = add3.outputs[0]

    links.new(result, out.inputs["Volume"])
    return mat


def set_voxel_size(mat, voxel_size_m):
    """Update the 1 / voxel size factor of an existing canvas material."""
    mat.node_tree.nodes[NODE_PREFIX + "inv_voxel_size"].outputs[0].default_value = 1.0 / voxel_size_m
