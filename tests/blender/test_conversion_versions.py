"""conversion.py's version branches, driven as a user would through Blender's own operators:
edges marked sharp in Edit Mode (mesh.mark_sharp) and smooth or flat shading
(object.shade_smooth / shade_flat). Blender 3.x keeps them in MeshEdge.use_edge_sharp and
MeshPolygon.use_smooth, 4.1+ in the boolean attributes "sharp_edge" (EDGE) and "sharp_face"
(FACE); every Blender of the test matrix runs these, so each branch is tested on its side.
"""
import bmesh
import bpy
import numpy as np
import pytest

import source_files

ATTRIBUTES = tuple(bpy.app.version) >= (4, 1, 0)  # sharp edges and faces as attributes
MARKED = [0, 5, 9]  # cube edges marked sharp


@pytest.fixture(scope="module")
def conversion():
    """addon/conversion.py on its own (it needs bpy and numpy only)."""
    return source_files.load("esr_conversion_under_test", "addon/conversion.py")


def _cube():
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    return bpy.context.active_object


def _mark_sharp_in_edit_mode(obj, edge_indices):
    """Selects the edges in Edit Mode and runs Edge > Mark Sharp; returns their vertex pairs."""
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        bpy.ops.mesh.select_mode(type='EDGE')
        bpy.ops.mesh.select_all(action='DESELECT')
        bm = bmesh.from_edit_mesh(obj.data)
        bm.edges.ensure_lookup_table()
        pairs = set()
        for i in edge_indices:
            edge = bm.edges[i]
            edge.select_set(True)
            pairs.add(tuple(sorted(v.index for v in edge.verts)))
        bmesh.update_edit_mesh(obj.data)
        assert bpy.ops.mesh.mark_sharp() == {'FINISHED'}
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
    return pairs


def _as_pairs(array):
    return {tuple(sorted(p)) for p in np.asarray(array).tolist()}


def test_edges_marked_sharp_in_edit_mode_are_read(conversion):
    obj = _cube()
    expected = _mark_sharp_in_edit_mode(obj, MARKED)
    mesh = obj.data
    assert _as_pairs(conversion.read_sharp_edges(mesh)) == expected
    data = conversion.read_input(obj, bpy.context.evaluated_depsgraph_get())
    assert _as_pairs(data.feature_edges) == expected and data.sharp_edge_count == len(MARKED)
    # where Blender itself keeps the marks on this version
    attr = mesh.attributes.get(conversion.SHARP_EDGE_ATTRIBUTE)
    if ATTRIBUTES:
        assert attr is not None and (attr.domain, attr.data_type) == ('EDGE', 'BOOLEAN')
        values = np.zeros(len(mesh.edges), dtype=bool)
        attr.data.foreach_get("value", values)
        assert np.flatnonzero(values).tolist() == sorted(MARKED)
    else:
        assert attr is None
        assert [i for i, e in enumerate(mesh.edges) if e.use_edge_sharp] == sorted(MARKED)


def test_clear_sharp_in_edit_mode_clears_what_is_read(conversion):
    obj = _cube()
    _mark_sharp_in_edit_mode(obj, MARKED)
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        bpy.ops.mesh.select_all(action='SELECT')
        assert bpy.ops.mesh.mark_sharp(clear=True) == {'FINISHED'}
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
    assert len(conversion.read_sharp_edges(obj.data)) == 0


def test_write_sharp_edges_is_what_edit_mode_shows(conversion):
    """Marks written by conversion (the sample scenes, tests) are Blender's own: bmesh, which
    Edit Mode works on, sees those edges as not smooth."""
    obj = _cube()
    mask = np.zeros(len(obj.data.edges), dtype=bool)
    mask[MARKED] = True
    conversion.write_sharp_edges(obj.data, mask)
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    try:
        assert sorted(e.index for e in bm.edges if not e.smooth) == sorted(MARKED)
    finally:
        bm.free()


@pytest.mark.parametrize("operator, smooth", [("shade_smooth", True), ("shade_flat", False)])
def test_shading_set_in_the_object_menu_carries_over_to_the_result(conversion, operator, smooth):
    obj = _cube()
    obj.select_set(True)
    assert getattr(bpy.ops.object, operator)() == {'FINISHED'}
    mesh = obj.data
    assert conversion.read_smooth_mask(mesh).tolist() == [smooth] * len(mesh.polygons)
    if ATTRIBUTES:  # 4.1+: flat faces are "sharp_face", smooth ones have it false or absent
        attr = mesh.attributes.get(conversion.SHARP_FACE_ATTRIBUTE)
        values = np.zeros(len(mesh.polygons), dtype=bool)
        if attr is not None:
            attr.data.foreach_get("value", values)
        assert values.tolist() == [not smooth] * len(mesh.polygons)
    else:
        assert [p.use_smooth for p in mesh.polygons] == [smooth] * len(mesh.polygons)
    v = conversion.read_positions(mesh)
    f = conversion.read_triangles(mesh)
    new = conversion.new_object_like(obj, v, f, view_layer=bpy.context.view_layer)
    assert conversion.read_smooth_mask(new.data).tolist() == [smooth] * len(new.data.polygons)
