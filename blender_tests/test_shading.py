# SPDX-License-Identifier: GPL-3.0-or-later
"""(e) The material's node groups "Pencilvox Paper" and "Pencilvox Pigment".

Their interfaces are the ones documented in core/transfer.py (PAPER_INPUTS,
PIGMENT_INPUTS); the per-canvas settings sit on the group nodes of the
material (pv_paper, pv_pigment).
"""
import bpy
import pytest

import helpers  # noqa: F401  (makes pyopenvdb importable in bpy 4.5 / 5.0)
import standin_canvas


from pencilvox import shading  # noqa: E402


def _import(path, **kw):
    from pencilvox import volumes
    return volumes.import_canvas(path, **kw)


def _link_source(sock):
    assert sock.is_linked, sock.name
    link = sock.links[0]
    return link.from_node, link.from_socket


def _group_nodes(mat):
    return {n.node_tree.name: n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeGroup"}


def test_material_has_the_documented_node_groups(addon, canvas):
    from pencilvox.core import transfer
    ob, info = _import(canvas.path)
    mat = ob.data.materials[0]
    groups = _group_nodes(mat)
    assert set(groups) == {"Pencilvox Paper", "Pencilvox Pigment"}
    paper, pigment = groups["Pencilvox Paper"], groups["Pencilvox Pigment"]
    assert paper.name == "pv_paper" and pigment.name == "pv_pigment"
    for node, ins, outs in ((paper, transfer.PAPER_INPUTS, transfer.PAPER_OUTPUTS),
                            (pigment, transfer.PIGMENT_INPUTS, transfer.PIGMENT_OUTPUTS)):
        ng = node.node_tree
        # 4.0+: the sockets are declared in ng.interface (ng.inputs / outputs are gone).
        declared_in, declared_out = shading._sockets(ng, False), shading._sockets(ng, True)
        assert hasattr(ng, "interface") == (bpy.app.version >= (4, 0, 0))
        assert [s.name for s in declared_in] == transfer.input_names(ins)
        assert [s.name for s in declared_out] == transfer.input_names(outs)
        assert [s.name for s in node.inputs] == transfer.input_names(ins)
        for spec, sock in zip(ins, declared_in):
            assert sock.description == spec.description
        assert ng["pencilvox_group_version"] == transfer.GROUP_VERSION

    # Paper: occupancy = paper (format 2) + (pulp + talc) (format 1; a file has
    # one or the other, a missing grid reads 0), threshold from the file,
    # preset color, 1 / vs.
    add, _ = _link_source(paper.inputs["Occupancy"])
    assert add.bl_idname == "ShaderNodeMath" and add.operation == 'ADD'
    a_paper, pulp_talc = (_link_source(i)[0] for i in add.inputs[:2])
    assert a_paper.bl_idname == "ShaderNodeAttribute" and a_paper.attribute_name == "paper"
    assert pulp_talc.bl_idname == "ShaderNodeMath" and pulp_talc.operation == 'ADD'
    grids = sorted(_link_source(i)[0].attribute_name for i in pulp_talc.inputs[:2])
    assert grids == ["pulp", "talc"]
    assert paper.inputs["Solid Threshold"].default_value == pytest.approx(info.solid_threshold)
    # The color reaches the group through the look's Cycles tint calibration.
    curve, _ = _link_source(paper.inputs["Paper Color"])
    assert curve.name == shading.PAPER_RESPONSE_NODE and curve.bl_idname == "ShaderNodeRGBCurve"
    assert _link_source(curve.inputs["Color"])[0].name == shading.PAPER_COLOR_NODE
    mat = ob.data.materials[0]
    assert shading.paper_color(mat) == pytest.approx(transfer.paper_preset("white"))
    pts = [tuple(p.location) for p in curve.mapping.curves[3].points]
    assert pts == [pytest.approx(p, abs=1e-5) for p in transfer.tint_response_curve(transfer.paper_look("white"))]
    assert paper.inputs["Solid Density"].default_value == pytest.approx(transfer.SOLID_DENSITY)
    assert paper.inputs["Ramp Width"].default_value == pytest.approx(transfer.RAMP_WIDTH)
    inv, _ = _link_source(paper.inputs["Inverse Voxel Size"])
    assert inv.name == "pv_inv_voxel_size"
    assert _link_source(pigment.inputs["Inverse Voxel Size"])[0] == inv
    assert inv.outputs[0].default_value == pytest.approx(1.0 / info.voxel_size_m, rel=1e-6)

    # Pigment: K and S straight from the grids.
    for name, grid in (("K", "pigment_k"), ("S", "pigment_s")):
        src, sock = _link_source(pigment.inputs[name])
        assert src.bl_idname == "ShaderNodeAttribute" and src.attribute_name == grid
        assert sock.name == "Vector"
    assert pigment.inputs["K Scale"].default_value == pytest.approx(0.5)
    assert pigment.inputs["S Scale"].default_value == pytest.approx(4.0 / 3.0)

    # Both groups end in the material's volume output.
    out = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    add, _ = _link_source(out.inputs["Volume"])
    assert {_link_source(i)[0].name for i in add.inputs[:2]} == {"pv_paper", "pv_pigment"}
    assert mat.cycles.volume_step_rate == pytest.approx(transfer.VOLUME_STEP_RATE)


def test_paper_group_inside(addon, canvas):
    """The transfer function is a Map Range SMOOTHSTEP from threshold + start."""
    ob, _ = _import(canvas.path)
    ng = bpy.data.node_groups["Pencilvox Paper"]
    ramp = ng.nodes["Solid Ramp"]
    assert ramp.bl_idname == "ShaderNodeMapRange"
    assert ramp.interpolation_type == 'SMOOTHSTEP' and ramp.clamp
    lo, _ = _link_source(ramp.inputs["From Min"])
    hi, _ = _link_source(ramp.inputs["From Max"])
    gi = next(n for n in ng.nodes if n.bl_idname == "NodeGroupInput")
    assert {_link_source(s)[1].name for s in lo.inputs[:2]} == {"Solid Threshold", "Ramp Start"}
    assert _link_source(hi.inputs[0])[0] == lo
    assert _link_source(hi.inputs[1])[1].name == "Ramp Width"
    assert _link_source(ramp.inputs["Value"]) == (gi, gi.outputs["Occupancy"])
    kinds = {n.bl_idname for n in ng.nodes}
    assert {"ShaderNodeVolumeScatter", "ShaderNodeVolumeAbsorption"} <= kinds


def test_groups_are_shared_and_rebuilt_when_stale(addon, canvas):
    from pencilvox.core import transfer
    a, _ = _import(canvas.path, name="a")
    b, _ = _import(canvas.path, name="b", paper="brown")
    names = sorted(g.name for g in bpy.data.node_groups)
    assert names == ["Pencilvox Paper", "Pencilvox Pigment"], names
    pa = a.data.materials[0].node_tree.nodes["pv_paper"]
    pb = b.data.materials[0].node_tree.nodes["pv_paper"]
    assert pa.node_tree == pb.node_tree
    assert shading.paper_color(b.data.materials[0]) == pytest.approx(transfer.paper_preset("brown"))
    # A group from an older add-on version is rebuilt in place, not duplicated.
    ng = bpy.data.node_groups["Pencilvox Paper"]
    ng["pencilvox_group_version"] = transfer.GROUP_VERSION - 1
    ng.nodes.remove(ng.nodes["Solid Ramp"])
    c, _ = _import(canvas.path, name="c")
    assert sorted(g.name for g in bpy.data.node_groups) == names
    assert "Solid Ramp" in ng.nodes and ng["pencilvox_group_version"] == transfer.GROUP_VERSION
    assert c.data.materials[0].node_tree.nodes["pv_paper"].node_tree == ng


def test_solid_threshold_comes_from_the_file(addon, tmp_path):
    path = str(tmp_path / "t.vdb")
    standin_canvas.write_canvas(path, size=(32, 24), seed=1, solid_threshold=0.4)
    ob, info = _import(path)
    assert info.solid_threshold == pytest.approx(0.4)
    node = ob.data.materials[0].node_tree.nodes["pv_paper"]
    assert node.inputs["Solid Threshold"].default_value == pytest.approx(0.4)
    assert ob.data["pencilvox_solid_threshold"] == pytest.approx(0.4)
    # Reloading a file written with another threshold updates the material.
    from pencilvox import volumes
    standin_canvas.write_canvas(path, size=(32, 24), seed=1, solid_threshold=0.6)
    volumes.reload_canvas(ob)
    assert node.inputs["Solid Threshold"].default_value == pytest.approx(0.6)


def test_unknown_paper_color_is_an_error(addon, canvas):
    with pytest.raises(ValueError, match="papyrus"):
        _import(canvas.path, paper="papyrus")
    # A custom RGB works.
    ob, _ = _import(canvas.path, paper=(0.5, 0.6, 0.7))
    assert shading.paper_color(ob.data.materials[0]) == pytest.approx((0.5, 0.6, 0.7))
