"""Attributes carried by the core's map (attribute_transfer.py, attribute_borders.py).

Two kinds of map: a midpoint subdivision of the input, whose map the test knows exactly (a
stand-in for esr_native.remesh returns it), and the real core's on the cow and the fandisk.
Expected values are computed here from the original object's own data, through bpy: for every
output vertex and corner, the barycentric interpolation of the original triangle's values at
the reported point.
"""
import functools
import importlib.util
import math

import bpy
import numpy as np
import pytest

import test_addon_inprocess as base
from test_addon_inprocess import _open_sample
from test_samples import addon  # noqa: F401  (the staged add-on, reused when registered)

# Carried values against the interpolation at the reported point. Measured with the real map
# (Blender 3.4): at most 3.0e-8 for the weights, 5.7e-8 for UVs, 4.3e-8 for the shape keys'
# offsets on the cow and the fandisk: the float32 Blender stores.
EXACT = 1e-6
# Posed distance to the posed original over the rest-pose distance (both Hausdorff over the
# bbox diagonal). Measured on the rigged limb (986 -> 2007 vertices, the lower bone turned
# 60 degrees): 2.40e-3 at rest, 3.43e-3 posed, a ratio of 1.43.
RIG_ERROR_RATIO = 1.5
# The fandisk's sharp edges carried: their total length against the original's, and how far
# an output sharp edge's midpoint may lie from a marked edge (a chord of a curved chain, on the
# PN surface), over the bbox diagonal. Measured (Blender 3.4): 705 sharp edges of total length
# 13.0351 against 706 of 13.0396 (-0.04 %), midpoints within 1.4e-3; 72 edges when only an
# output edge with both ends on one input edge is marked.
# The textured cow's irregular share with Keep Island Borders on against off, in points, mean
# over seeds 1-3 (bench/island_borders_cost.py). Measured (Blender 3.4): 10.07 % on, 10.08 %
# off with the cylindrical map's seam; Smart UV Project's 347 islands cost 15.1 points.
BORDER_IRREGULAR_POINTS = 1.5
BORDER_SEEDS = (1, 2, 3)
SHARP_LENGTH_TOLERANCE = 0.05
SHARP_MIDPOINT_TOLERANCE = 0.01


def _load_make_samples():
    """blend_samples/make_samples.py, for the UV projection the samples use."""
    spec = importlib.util.spec_from_file_location("esr_make_samples",
                                                  base.SAMPLES / "make_samples.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


make_samples = _load_make_samples()

REMESH_DOC = getattr(base.esr_native, "remesh", None).__doc__ or ""
requires_map = pytest.mark.skipif("'vertex_face'" not in REMESH_DOC,
                                  reason="esr_native.remesh() reports no map yet")
requires_constraints = pytest.mark.skipif("constraint_edges:" not in REMESH_DOC,
                                          reason="esr_native.remesh() takes no constraint_edges")


# -- the original's data, read through bpy --------------------------------------------------

def loop_triangles(mesh):
    mesh.calc_loop_triangles()
    tris = np.array([t.vertices[:] for t in mesh.loop_triangles], dtype=np.int64)
    loops = np.array([t.loops[:] for t in mesh.loop_triangles], dtype=np.int64)
    polygons = np.array([t.polygon_index for t in mesh.loop_triangles], dtype=np.int64)
    return tris, loops, polygons


def group_weights(obj, mesh, name):
    index = obj.vertex_groups[name].index
    weights = np.zeros(len(mesh.vertices))
    inside = np.zeros(len(mesh.vertices), dtype=bool)
    for vertex in mesh.vertices:
        for element in vertex.groups:
            if element.group == index:
                weights[vertex.index], inside[vertex.index] = element.weight, True
    return weights, inside


def uv_values(mesh, name):
    return np.array([d.uv[:] for d in mesh.uv_layers[name].data], dtype=np.float64)


def key_positions(obj, name):
    return np.array([d.co[:] for d in obj.data.shape_keys.key_blocks[name].data])


def interpolate(values, corners, weights):
    """sum_k weights[:, k] * values[corners[:, k]]"""
    values = np.asarray(values, dtype=np.float64)
    return sum(weights[:, k, None] * values[corners[:, k]].reshape(len(corners), -1)
               for k in range(3))


# -- a mesh with something of every kind ----------------------------------------------------

def decorated_sphere(conversion):
    """A UV sphere (quads and pole fans, a UV map with a seam) with a second UV map, vertex
    groups of a smooth field that is 0 on part of the surface, a shape key, a point float, a
    point int, a corner color, two materials by side, half of it flat, marked seams and sharp
    edges."""
    bpy.ops.mesh.primitive_uv_sphere_add(segments=16, ring_count=8, radius=1.0)
    obj = bpy.context.active_object
    mesh = obj.data
    co = np.array([v.co[:] for v in mesh.vertices])
    field = np.clip(np.sin(2.0 * co[:, 0] + co[:, 2]), 0.0, 1.0)
    group = obj.vertex_groups.new(name="field")
    for i, w in enumerate(field):
        if w > 0:
            group.add([i], float(w), 'REPLACE')
    top = obj.vertex_groups.new(name="top")
    top.add([i for i in range(len(co)) if co[i, 2] > 0.3], 1.0, 'REPLACE')
    planar = mesh.uv_layers.new(name="Planar")
    loop_vertex = np.array([loop.vertex_index for loop in mesh.loops])
    planar.data.foreach_set("uv", (0.5 + 0.5 * co[loop_vertex][:, :2]).astype(np.float32).ravel())
    mesh.uv_layers.active_index = 0
    planar.active_render = True
    temperature = mesh.attributes.new("temperature", 'FLOAT', 'POINT')
    temperature.data.foreach_set("value", (co[:, 0] * 3 + co[:, 1] ** 2).astype(np.float32))
    label = mesh.attributes.new("label", 'INT', 'POINT')
    label.data.foreach_set("value", np.arange(len(co), dtype=np.int32) % 7)
    mask = mesh.attributes.new(".sculpt_mask", 'FLOAT', 'POINT')
    mask.data.foreach_set("value", np.clip(co[:, 1], 0.0, 1.0).astype(np.float32))
    face_sets = mesh.attributes.new(".sculpt_face_set", 'INT', 'FACE')
    face_sets.data.foreach_set("value", 1 + np.arange(len(mesh.polygons), dtype=np.int32) % 3)
    paint = mesh.attributes.new("paint", 'FLOAT_COLOR', 'CORNER')
    rgba = np.column_stack([0.5 + 0.5 * co[loop_vertex], np.ones(len(loop_vertex))])
    paint.data.foreach_set("color", rgba.astype(np.float32).ravel())
    shade = mesh.attributes.new("shade", 'BYTE_COLOR', 'POINT')
    shade.data.foreach_set("color", np.tile([0.2, 0.4, 0.6, 1.0], len(co)).astype(np.float32))
    conversion.set_color_roles(mesh, "paint", "shade")
    for name in ("left", "right"):
        obj.data.materials.append(bpy.data.materials.new(name))
    centres = np.array([p.center[:] for p in mesh.polygons])
    mesh.polygons.foreach_set("material_index", (centres[:, 0] > 0).astype(np.int32))
    base_co = co.copy()
    obj.shape_key_add(name="Basis", from_mix=False)
    bulge = obj.shape_key_add(name="Bulge", from_mix=False)
    bulge.data.foreach_set("co", (base_co * (1.0 + 0.3 * base_co[:, [2]])).astype(
        np.float32).ravel())
    bulge.slider_min, bulge.slider_max, bulge.value = -1.0, 2.0, 0.25
    edges = np.array([e.vertices[:] for e in mesh.edges])
    mid = 0.5 * (co[edges[:, 0]] + co[edges[:, 1]])
    seam = (np.abs(mid[:, 1]) < 1e-6) & (mid[:, 0] < 0)  # a meridian on the -x side
    mesh.edges.foreach_set("use_seam", seam)
    conversion.write_sharp_edges(mesh, np.abs(mid[:, 2]) < 1e-6)  # the equator
    crease = np.where(mid[:, 2] > 0.9, 0.75, 0.0).astype(np.float32)  # around the top pole
    if "crease" in bpy.types.MeshEdge.bl_rna.properties:  # 3.x
        mesh.edges.foreach_set("crease", crease)
    else:                                                # 4.0+: an EDGE attribute
        mesh.attributes.new("crease_edge", 'FLOAT', 'EDGE').data.foreach_set("value", crease)
    smooth = centres[:, 2] > 0
    conversion.write_smooth_mask(mesh, smooth)
    if hasattr(mesh, "use_auto_smooth"):  # up to 4.0
        mesh.use_auto_smooth, mesh.auto_smooth_angle = True, math.radians(35)
    mesh.update()
    return obj


# -- a map the test knows exactly: midpoint subdivision -------------------------------------

CORNER_POINTS = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1],
                          [.5, .5, 0], [0, .5, .5], [.5, 0, .5]])  # a, b, c, ab, bc, ca
CHILDREN = np.array([[0, 3, 5], [3, 1, 4], [5, 4, 2], [3, 4, 5]])  # four per triangle


def subdivided_result(vertices, faces, native):
    """Each triangle split in four at its edges' midpoints, with the map of that subdivision:
    what esr_native.remesh returns, for an output whose map the test knows."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    m, n = len(f), len(v)
    a, b = f.ravel(), f[:, [1, 2, 0]].ravel()
    keys = np.minimum(a, b) * n + np.maximum(a, b)
    unique, first, edge_of_use = np.unique(keys, return_index=True, return_inverse=True)
    points = np.concatenate([f, n + edge_of_use.reshape(m, 3)], axis=1)  # (m, 6) a..ca
    faces_out = points[:, CHILDREN].reshape(-1, 3)
    vertex_face = np.zeros(n + len(unique), dtype=np.int32)
    vertex_bary = np.zeros((n + len(unique), 3))
    vertex_face[f.ravel()] = np.repeat(np.arange(m), 3)
    vertex_bary[f.ravel()] = np.tile(np.eye(3), (m, 1))
    use_triangle, use_corner = first // 3, first % 3
    vertex_face[n:] = use_triangle
    vertex_bary[n:] = CORNER_POINTS[3 + use_corner]
    corner_bary = np.tile(CORNER_POINTS[CHILDREN], (m, 1, 1))
    positions = np.zeros((n + len(unique), 3))
    positions[:] = np.einsum("pk,pkc->pc", vertex_bary, v[f[vertex_face]])
    stats = native.mesh_stats(positions, faces_out)
    return {"vertices": positions, "faces": faces_out,
            "stats": {"quality_before": stats, "quality_after": stats, "seconds": 0.0},
            "vertex_face": vertex_face, "vertex_barycentric": vertex_bary,
            "corner_face": np.repeat(np.arange(m, dtype=np.int32), 4 * 3).reshape(-1, 3),
            "corner_barycentric": corner_bary,
            "face_source": np.repeat(np.arange(m, dtype=np.int32), 4)}


@pytest.fixture
def subdividing_remesh(native, monkeypatch):
    """Stands in for esr_native.remesh with subdivided_result; records each call's input and
    result."""
    calls = []

    def remesh(vertices, faces, *, feature_edges=None, density_weights=None, options=None,
               progress=None, constraint_edges=None):
        result = subdivided_result(vertices, faces, native)
        calls.append(dict(vertices=vertices, faces=faces, constraint_edges=constraint_edges,
                          result=result))
        return result

    monkeypatch.setattr(native, "remesh", remesh, raising=False)
    return calls


def check_exact(original, new_obj, result):
    """Every carried value equals the interpolation at the reported point, to EXACT."""
    mesh = original.data
    tris, loops, polygons = loop_triangles(mesh)
    corners = tris[result["vertex_face"]]
    weights = result["vertex_barycentric"]
    for group in original.vertex_groups:
        expected = interpolate(group_weights(original, mesh, group.name)[0], corners,
                               weights).ravel()
        carried, inside = group_weights(new_obj, new_obj.data, group.name)
        assert np.abs(carried - expected).max() < EXACT, group.name
        assert np.array_equal(inside, expected > 0), f"{group.name}: weight 0 is in the group"
    corner_tris = loops[result["corner_face"].reshape(-1)]
    corner_weights = result["corner_barycentric"].reshape(-1, 3)
    for layer in mesh.uv_layers:
        expected = interpolate(uv_values(mesh, layer.name), corner_tris, corner_weights)
        assert np.abs(uv_values(new_obj.data, layer.name) - expected).max() < EXACT, layer.name
    if mesh.shape_keys is not None:
        basis = key_positions(original, mesh.shape_keys.key_blocks[0].name)
        new_basis = key_positions(new_obj, mesh.shape_keys.key_blocks[0].name)
        for block in mesh.shape_keys.key_blocks[1:]:
            expected = interpolate(key_positions(original, block.name) - basis, corners, weights)
            carried = key_positions(new_obj, block.name) - new_basis
            assert np.abs(carried - expected).max() < EXACT, block.name
    source_polygon = polygons[result["face_source"]]
    material = np.array([p.material_index for p in mesh.polygons])
    carried_material = np.array([p.material_index for p in new_obj.data.polygons])
    assert np.array_equal(carried_material, material[source_polygon])
    assert [s.material for s in new_obj.material_slots] == \
        [s.material for s in original.material_slots]


# -- with the subdivision's map -------------------------------------------------------------

def test_subdivision_map_carries_every_attribute_exactly(addon, api, conversion,
                                                         subdividing_remesh):
    obj = decorated_sphere(conversion)
    new_obj = api.remesh_object(obj)  # the evaluated mesh: the shape key mixed in at 0.25
    result = subdividing_remesh[0]["result"]
    check_exact(obj, new_obj, result)
    mesh, new_mesh = obj.data, new_obj.data
    assert [layer.name for layer in new_mesh.uv_layers] == ["UVMap", "Planar"]
    assert new_mesh.uv_layers.active.name == "UVMap"
    assert [layer.active_render for layer in new_mesh.uv_layers] == [False, True]
    tris, loops, polygons = loop_triangles(mesh)
    corners, weights = tris[result["vertex_face"]], result["vertex_barycentric"]
    for name in ("temperature", ".sculpt_mask"):
        values = np.array([d.value for d in mesh.attributes[name].data])
        carried = np.array([d.value for d in new_mesh.attributes[name].data])
        assert np.abs(carried - interpolate(values, corners, weights).ravel()).max() < EXACT
    face_sets = np.array([d.value for d in mesh.attributes[".sculpt_face_set"].data])
    carried = np.array([d.value for d in new_mesh.attributes[".sculpt_face_set"].data])
    assert np.array_equal(carried, face_sets[polygons[result["face_source"]]])
    # an int cannot be interpolated: each vertex takes one of its triangle's corners' values
    label = np.array([d.value for d in mesh.attributes["label"].data])
    carried = np.array([d.value for d in new_mesh.attributes["label"].data])
    nearest = weights == weights.max(axis=1, keepdims=True)
    assert all(carried[i] in label[corners[i][nearest[i]]] for i in range(len(carried)))
    paint = np.array([d.color[:] for d in mesh.attributes["paint"].data])
    carried = np.array([d.color[:] for d in new_mesh.attributes["paint"].data])
    expected = interpolate(paint, loops[result["corner_face"].reshape(-1)],
                           result["corner_barycentric"].reshape(-1, 3))
    assert np.abs(carried - expected).max() < EXACT
    colors = new_mesh.color_attributes
    assert colors.active_color.name == "paint"
    assert colors[colors.render_color_index].name == "shade"
    smooth = conversion.read_smooth_mask(mesh)[polygons[result["face_source"]]]
    assert np.array_equal(conversion.read_smooth_mask(new_mesh), smooth)
    if hasattr(mesh, "use_auto_smooth"):
        assert new_mesh.use_auto_smooth
        assert new_mesh.auto_smooth_angle == pytest.approx(math.radians(35))
    assert new_mesh.shape_keys.key_blocks["Bulge"].value == pytest.approx(0.25)
    assert new_mesh.shape_keys.key_blocks["Bulge"].slider_max == pytest.approx(2.0)
    assert new_mesh.shape_keys.key_blocks["Bulge"].relative_key.name == "Basis"


def output_edges_along(result, input_edges, vertex_count, tris):
    """The output edges that are halves of `input_edges` (a set of sorted vertex pairs): each
    midpoint of the subdivision is output vertex n + j, between its triangle's two corners of
    barycentric 0.5."""
    halves = set()
    for i in range(vertex_count, len(result["vertices"])):
        ends = tris[result["vertex_face"][i]][result["vertex_barycentric"][i] == 0.5]
        pair = tuple(sorted(int(x) for x in ends))
        if pair in input_edges:
            halves.add(tuple(sorted((pair[0], i))))
            halves.add(tuple(sorted((pair[1], i))))
    return halves


def edge_creases(mesh):
    if "crease" in bpy.types.MeshEdge.bl_rna.properties:
        return np.array([e.crease for e in mesh.edges])
    return np.array([d.value for d in mesh.attributes["crease_edge"].data])


def test_seams_sharp_edges_and_creases_carried_on_the_halves_of_their_edges(addon, api, conversion,
                                                                    subdividing_remesh):
    obj = decorated_sphere(conversion)
    new_obj = api.remesh_object(obj, apply_modifiers=False)
    result = subdividing_remesh[0]["result"]
    mesh, new_mesh = obj.data, new_obj.data
    tris, _, _ = loop_triangles(mesh)
    pairs = [tuple(sorted(e.vertices[:])) for e in mesh.edges]
    new_pairs = [tuple(sorted(e.vertices[:])) for e in new_mesh.edges]
    seams = {p for p, e in zip(pairs, mesh.edges) if e.use_seam}
    sharp = {p for p, s in zip(pairs, conversion.read_sharp_edge_mask(mesh)) if s}
    assert seams and sharp
    n = len(mesh.vertices)
    carried_seams = {p for p, e in zip(new_pairs, new_mesh.edges) if e.use_seam}
    carried_sharp = {p for p, s in zip(new_pairs, conversion.read_sharp_edge_mask(new_mesh)) if s}
    assert carried_seams == output_edges_along(result, seams, n, tris)
    assert carried_sharp == output_edges_along(result, sharp, n, tris)
    creased = {p for p, c in zip(pairs, edge_creases(mesh)) if c > 0}
    carried = dict(zip(new_pairs, edge_creases(new_mesh)))
    halves = output_edges_along(result, creased, n, tris)
    assert creased and all(carried[p] == pytest.approx(0.75) for p in halves)
    assert all(c == 0.0 for p, c in carried.items() if p not in halves)


def test_constraint_edges_are_uv_islands_color_jumps_seams_and_material_borders(
        addon, api, conversion, subdividing_remesh):
    obj = decorated_sphere(conversion)
    api.remesh_object(obj, apply_modifiers=False)
    sent = {tuple(p) for p in np.asarray(subdividing_remesh[0]["constraint_edges"]).tolist()}
    # the same borders found another way: per polygon edge, its two faces' corners
    import bmesh
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    uv_layers = list(bm.loops.layers.uv.values())
    expected = set()
    for edge in bm.edges:
        if len(edge.link_faces) != 2:
            continue
        f0, f1 = edge.link_faces
        corner = lambda face, vert: next(l for l in face.loops if l.vert == vert)  # noqa: E731
        jump = any((corner(f0, v)[uv].uv - corner(f1, v)[uv].uv).length > 1e-6
                   for v in edge.verts for uv in uv_layers)
        if jump or edge.seam or f0.material_index != f1.material_index:
            expected.add(tuple(sorted(v.index for v in edge.verts)))
    bm.free()
    assert len(expected) > 16  # the UV seam, the meridian marked, the material border
    assert sent == expected


def test_keep_attributes_off_carries_nothing(addon, api, conversion, subdividing_remesh):
    obj = decorated_sphere(conversion)
    new_obj = api.remesh_object(obj, apply_modifiers=False, keep_attributes=False,
                                keep_borders=False)
    assert len(new_obj.data.uv_layers) == 0 and len(new_obj.vertex_groups) == 0
    assert new_obj.data.shape_keys is None
    assert subdividing_remesh[0]["constraint_edges"] is None


def test_parent_and_modifiers_copied_when_not_applied(addon, api, conversion, subdividing_remesh):
    obj = decorated_sphere(conversion)
    bpy.ops.object.armature_add(location=(0.0, 0.0, 0.0))
    rig = bpy.context.active_object
    obj.parent = rig
    armature = obj.modifiers.new("Armature", 'ARMATURE')
    armature.object = rig
    obj.modifiers.new("Smooth", 'SMOOTH').factor = 0.25
    new_obj = api.remesh_object(obj, apply_modifiers=False)
    assert new_obj.parent == rig
    assert [(m.name, m.type) for m in new_obj.modifiers] == [("Armature", 'ARMATURE'),
                                                              ("Smooth", 'SMOOTH')]
    assert new_obj.modifiers["Armature"].object == rig
    assert new_obj.modifiers["Smooth"].factor == pytest.approx(0.25)
    applied = api.remesh_object(obj, apply_modifiers=True)
    assert applied.parent == rig and len(applied.modifiers) == 0


# -- with the real core's map ---------------------------------------------------------------

def decorate_model(obj):
    """A cylindrical UV map (unless it has one), a smooth field in a vertex group (0 over
    part), a shape key and a second material, on a sample model."""
    mesh = obj.data
    co = np.array([v.co[:] for v in mesh.vertices])
    axis = int(np.argmax(np.ptp(co, axis=0)))
    if not len(mesh.uv_layers):
        make_samples.cylindrical_uvs(obj, axis)
    size = float(np.linalg.norm(np.ptp(co, axis=0)))
    field = np.clip(np.sin(6.0 * (co[:, axis] - co[:, axis].min()) / size), 0.0, 1.0) \
        * np.clip(1.0 + co[:, (axis + 1) % 3] / size, 0.0, 1.0)
    group = obj.vertex_groups.new(name="field")
    for i, w in enumerate(field):
        if w > 0:
            group.add([i], float(w), 'REPLACE')
    obj.shape_key_add(name="Basis", from_mix=False)
    key = obj.shape_key_add(name="Stretch", from_mix=False)
    key.data.foreach_set("co", (co + 0.1 * size * np.sin(co * 4.0 / size)).astype(
        np.float32).ravel())
    while len(mesh.materials) < 2:
        mesh.materials.append(bpy.data.materials.new(f"side {len(mesh.materials)}"))
    centres = np.array([p.center[:] for p in mesh.polygons])
    middle = float(np.median(centres[:, axis]))
    mesh.polygons.foreach_set("material_index", (centres[:, axis] > middle).astype(np.int32))
    mesh.update()


def triangle_islands(mesh):
    """Per loop triangle: its UV island and material as one label, the triangles joined across
    edges where no UV jumps and the material is the same."""
    tris, loops, polygons = loop_triangles(mesh)
    uv = np.vstack([uv_values(mesh, layer.name).T for layer in mesh.uv_layers]).T
    material = np.array([p.material_index for p in mesh.polygons])[polygons]
    parent = list(range(len(tris)))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    uses = {}
    for t, (tri, loop) in enumerate(zip(tris, loops)):
        for k in range(3):
            a, b = int(tri[k]), int(tri[(k + 1) % 3])
            uses.setdefault((min(a, b), max(a, b)), []).append(
                (t, {a: loop[k], b: loop[(k + 1) % 3]}))
    for (a, b), both in uses.items():
        if len(both) != 2:
            continue
        (s, ls), (t, lt) = both
        same = material[s] == material[t] and all(
            np.abs(uv[ls[x]] - uv[lt[x]]).max() <= 1e-6 for x in (a, b))
        if same:
            parent[root(s)] = root(t)
    return np.array([root(t) for t in range(len(tris))])


def recorded_remesh(native, monkeypatch):
    """The real esr_native.remesh, recording each result."""
    real = native.remesh
    results = []

    @functools.wraps(real)  # the add-on reads which keywords it takes from its docstring
    def remesh(*args, **kwargs):
        results.append(real(*args, **kwargs))
        return results[-1]

    monkeypatch.setattr(native, "remesh", remesh)
    return results


def remesh_decorated(sample, name, api, native, monkeypatch):
    _open_sample(sample)
    obj = bpy.data.objects[name]
    decorate_model(obj)
    results = recorded_remesh(native, monkeypatch)
    new_obj = api.remesh_object(obj, apply_modifiers=False)
    return obj, new_obj, results[0]


SAMPLES = [("textured_cow", "cow"), ("fandisk", "fandisk")]


@requires_map
@pytest.mark.parametrize("sample, name", SAMPLES)
def test_real_map_carries_uvs_weights_and_shape_keys_exactly(addon, api, native, monkeypatch,
                                                             sample, name):
    obj, new_obj, result = remesh_decorated(sample, name, api, native, monkeypatch)
    check_exact(obj, new_obj, result)


@requires_constraints
@pytest.mark.parametrize("sample, name", SAMPLES)
def test_real_map_keeps_every_face_in_one_uv_island_and_material(addon, api, native,
                                                                 monkeypatch, sample, name):
    obj, new_obj, result = remesh_decorated(sample, name, api, native, monkeypatch)
    island = triangle_islands(obj.data)
    face_islands = island[np.asarray(result["corner_face"])]
    assert np.all(face_islands == face_islands[:, :1]), "a face has corners in two islands"
    assert np.all(island[np.asarray(result["face_source"])] == face_islands[:, 0])


@requires_constraints
def test_keeping_the_cylindrical_seam_costs_little_regularity(addon, api):
    """The seam of a few-island UV map as a constraint curve: the irregular share within
    BORDER_IRREGULAR_POINTS of the same runs without it."""
    irregular = {}
    for keep_borders in (True, False):
        shares = []
        for seed in BORDER_SEEDS:
            _open_sample("textured_cow")
            obj = bpy.data.objects["cow"]
            new_obj = api.remesh_object(obj, apply_modifiers=False, keep_borders=keep_borders,
                                        random_seed=seed)
            shares.append(api.stored_stats(new_obj)["quality_after"]["irregular_percent"])
        irregular[keep_borders] = float(np.mean(shares))
    assert abs(irregular[True] - irregular[False]) <= BORDER_IRREGULAR_POINTS, irregular


def evaluated_triangles(obj):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        positions = np.array([v.co[:] for v in mesh.vertices])
        mesh.calc_loop_triangles()
        faces = np.array([t.vertices[:] for t in mesh.loop_triangles], dtype=np.int64)
    finally:
        evaluated.to_mesh_clear()
    return positions, faces


@requires_map
def test_rig_deforms_the_result_like_the_original(addon, api, native):
    _open_sample("rigged_limb")
    obj, rig = bpy.data.objects["limb"], bpy.data.objects["rig"]
    for other in list(bpy.context.view_layer.objects.selected):
        other.select_set(False)
    bpy.context.view_layer.objects.active = obj
    new_obj = api.remesh_object(obj, apply_modifiers=False)
    rest = native.mesh_stats(*evaluated_triangles(obj), *evaluated_triangles(new_obj))
    rest_error = rest["distance"]["hausdorff_over_bbox_diag"]
    rig.pose.bones["lower"].rotation_mode = 'XYZ'
    rig.pose.bones["lower"].rotation_euler = (0.0, 0.0, math.radians(60))
    bpy.context.view_layer.update()
    posed_original, posed_result = evaluated_triangles(obj), evaluated_triangles(new_obj)
    assert np.ptp(posed_original[0][:, 1]) > 1.0  # the pose does bend the limb
    posed = native.mesh_stats(*posed_original, *posed_result)
    assert posed["distance"]["hausdorff_over_bbox_diag"] <= RIG_ERROR_RATIO * max(rest_error, 1e-6)


def test_a_core_without_the_map_is_said_not_hidden(addon, api, conversion, native, monkeypatch):
    """An esr_native that reports no map and takes no constraint_edges: the result is made,
    without attributes, and its stats say what was not kept."""
    def remesh(vertices, faces, *, feature_edges=None, density_weights=None, options=None,
               progress=None):
        result = base.fake_result(vertices, faces, native)
        return {key: result[key] for key in ("vertices", "faces", "stats")}

    monkeypatch.setattr(native, "remesh", remesh)
    obj = decorated_sphere(conversion)
    new_obj = api.remesh_object(obj)
    assert len(new_obj.data.uv_layers) == 0 and len(new_obj.vertex_groups) == 0
    warnings = api.input_warnings(api.stored_stats(new_obj))
    assert any("takes no constraint_edges" in w for w in warnings)
    assert any("reports no map" in w for w in warnings)


def test_a_map_of_the_wrong_size_is_refused_and_leaves_no_object(addon, api, conversion, native,
                                                                  monkeypatch):
    def remesh(vertices, faces, **kwargs):
        result = subdivided_result(vertices, faces, native)
        result["vertex_face"] = result["vertex_face"][:-1]
        return result

    monkeypatch.setattr(native, "remesh", remesh)
    obj = decorated_sphere(conversion)
    before = base._scene_snapshot()
    with pytest.raises(ValueError, match="map 'vertex_face' has shape"):
        api.remesh_object(obj)
    assert base._scene_snapshot() == before


def test_operator_takes_the_keep_settings(addon, conversion, subdividing_remesh):
    """bpy.ops.object.explicit_remesh carries attributes by default and not with
    keep_attributes=False; keep_borders=False sends no constraint edges."""
    obj = decorated_sphere(conversion)
    bpy.ops.object.explicit_remesh()
    kept = bpy.context.active_object
    assert kept != obj and [layer.name for layer in kept.data.uv_layers] == ["UVMap", "Planar"]
    assert subdividing_remesh[-1]["constraint_edges"] is not None
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.object.explicit_remesh(keep_attributes=False, keep_borders=False)
    bare = bpy.context.active_object
    assert bare not in (obj, kept) and len(bare.data.uv_layers) == 0
    assert subdividing_remesh[-1]["constraint_edges"] is None


def edge_lengths(mesh, mask):
    co = np.array([v.co[:] for v in mesh.vertices])
    pairs = np.array([e.vertices[:] for e in mesh.edges])[mask]
    return float(np.linalg.norm(co[pairs[:, 0]] - co[pairs[:, 1]], axis=1).sum())


@requires_map
def test_real_map_keeps_the_fandisk_sharp_edges_along_their_curves(addon, api, conversion,
                                                                   native):
    """The fandisk's marked sharp edges: the result's sharp edges have about their total
    length, and each lies on a marked curve of the original (its midpoint on a marked edge)."""
    _open_sample("fandisk")
    obj = bpy.data.objects["fandisk"]
    new_obj = api.remesh_object(obj, apply_modifiers=False)
    marked = conversion.read_sharp_edge_mask(obj.data)
    carried = conversion.read_sharp_edge_mask(new_obj.data)
    before, after = edge_lengths(obj.data, marked), edge_lengths(new_obj.data, carried)
    assert after == pytest.approx(before, rel=SHARP_LENGTH_TOLERANCE)
    co = np.array([v.co[:] for v in obj.data.vertices])
    pairs = np.array([e.vertices[:] for e in obj.data.edges])[marked]
    p, q = co[pairs[:, 0]], co[pairs[:, 1]]
    new_co = np.array([v.co[:] for v in new_obj.data.vertices])
    new_pairs = np.array([e.vertices[:] for e in new_obj.data.edges])[carried]
    middles = 0.5 * (new_co[new_pairs[:, 0]] + new_co[new_pairs[:, 1]])
    d = q - p
    t = np.clip(np.einsum("mkc,kc->mk", middles[:, None, :] - p[None], d)
                / np.einsum("kc,kc->k", d, d), 0.0, 1.0)
    nearest = np.linalg.norm(middles[:, None, :] - (p[None] + t[..., None] * d[None]),
                             axis=2).min(axis=1)
    diagonal = float(np.linalg.norm(np.ptp(co, axis=0)))
    assert nearest.max() <= SHARP_MIDPOINT_TOLERANCE * diagonal
