# SPDX-License-Identifier: GPL-3.0-or-later
"""Blender meshes <-> numpy arrays, and every Blender 3.x/4.x API difference of the add-on.

Reading: positions, loop triangles (so quads and n-gons are fine), sharp edges as vertex pairs,
vertex-group weights per vertex (0 outside the group), from the evaluated mesh (modifiers
applied) or from the object's own data. Writing: a result as a new object beside the original,
with a color attribute marking irregular vertices as in the paper's Fig. 5.

Nothing here calls bpy.ops, and nothing writes to an existing object or mesh except
`write_sharp_edges` (used to build sample scenes and test meshes).

Version differences kept here:
- sharp edges: `MeshEdge.use_edge_sharp` (3.x; still readable in 4.0) vs the boolean EDGE
  attribute "sharp_edge" (4.1+, where the RNA property is gone);
- smooth shading: `MeshPolygon.use_smooth` vs the boolean FACE attribute "sharp_face";
- polygon sizes: `MeshPolygon.loop_total` must be written in 3.x and is read-only in 4.x;
- the active/render color attribute of `Mesh.color_attributes` (3.2+ API, names differ).
"""
from dataclasses import dataclass
from typing import Optional

import bpy
import numpy as np

SHARP_EDGE_ATTRIBUTE = "sharp_edge"   # 4.x
SHARP_FACE_ATTRIBUTE = "sharp_face"   # 4.x
VALENCE_ATTRIBUTE = "esr_valence"     # the color attribute of a result

# Fig. 5 of the paper: black below the optimal valence, white above, regular vertices neutral.
VALENCE_COLOR_LOW = (0.0, 0.0, 0.0, 1.0)
VALENCE_COLOR_HIGH = (1.0, 1.0, 1.0, 1.0)
VALENCE_COLOR_REGULAR = (0.18, 0.18, 0.18, 1.0)  # linear; mid grey on screen


# -- Blender version differences ------------------------------------------------------------

def _rna_has(bl_type, name):
    return name in bl_type.bl_rna.properties


def _rna_writable(bl_type, name):
    return _rna_has(bl_type, name) and not bl_type.bl_rna.properties[name].is_readonly


def _bool_attribute(mesh, name, domain):
    attr = mesh.attributes.get(name)
    if attr is not None and attr.domain == domain and attr.data_type == 'BOOLEAN':
        return attr
    return None


def read_sharp_edge_mask(mesh):
    """(e,) bool: which of `mesh.edges` are marked sharp."""
    mask = np.zeros(len(mesh.edges), dtype=bool)
    if _rna_has(bpy.types.MeshEdge, "use_edge_sharp"):  # 3.x, 4.0
        mesh.edges.foreach_get("use_edge_sharp", mask)
    else:  # 4.1+: a generic attribute, absent when no edge is sharp
        attr = _bool_attribute(mesh, SHARP_EDGE_ATTRIBUTE, 'EDGE')
        if attr is not None:
            attr.data.foreach_get("value", mask)
    return mask


def write_sharp_edges(mesh, mask):
    """Marks `mesh.edges` sharp where `mask` (e,) is true and clears the others."""
    mask = np.ascontiguousarray(mask, dtype=bool)
    if mask.shape != (len(mesh.edges),):
        raise ValueError(f"mask must have shape ({len(mesh.edges)},), got {mask.shape}")
    if _rna_writable(bpy.types.MeshEdge, "use_edge_sharp"):
        mesh.edges.foreach_set("use_edge_sharp", mask)
    else:
        attr = _bool_attribute(mesh, SHARP_EDGE_ATTRIBUTE, 'EDGE')
        if attr is None:
            attr = mesh.attributes.new(SHARP_EDGE_ATTRIBUTE, 'BOOLEAN', 'EDGE')
        attr.data.foreach_set("value", mask)
    mesh.update()


def read_smooth_mask(mesh):
    """(f,) bool: which polygons are shaded smooth."""
    mask = np.zeros(len(mesh.polygons), dtype=bool)
    if _rna_has(bpy.types.MeshPolygon, "use_smooth"):
        mesh.polygons.foreach_get("use_smooth", mask)
    else:
        attr = _bool_attribute(mesh, SHARP_FACE_ATTRIBUTE, 'FACE')
        if attr is None:
            mask[:] = True  # no "sharp_face" attribute: every face is smooth
        else:
            attr.data.foreach_get("value", mask)
            mask = ~mask
    return mask


def _write_smooth(mesh, smooth):
    if _rna_writable(bpy.types.MeshPolygon, "use_smooth"):
        mesh.polygons.foreach_set("use_smooth", np.full(len(mesh.polygons), smooth, dtype=bool))
        return
    attr = _bool_attribute(mesh, SHARP_FACE_ATTRIBUTE, 'FACE')
    if smooth:
        if attr is not None:
            mesh.attributes.remove(attr)
    else:
        if attr is None:
            attr = mesh.attributes.new(SHARP_FACE_ATTRIBUTE, 'BOOLEAN', 'FACE')
        attr.data.foreach_set("value", np.ones(len(mesh.polygons), dtype=bool))


def _set_active_color(mesh, attr):
    """Makes `attr` the color attribute shown in the viewport and used for rendering."""
    colors = mesh.color_attributes
    if hasattr(colors, "active_color"):          # 3.2+ pointer
        colors.active_color = attr
    elif hasattr(colors, "active_color_name"):
        colors.active_color_name = attr.name
    if hasattr(colors, "render_color_index") and hasattr(colors, "active_color_index"):
        colors.render_color_index = colors.active_color_index


def _calc_loop_triangles(mesh):
    if hasattr(mesh, "calc_loop_triangles"):
        mesh.calc_loop_triangles()


# -- reading --------------------------------------------------------------------------------

def read_positions(mesh):
    """(n, 3) float64 vertex positions in object space."""
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def read_triangles(mesh):
    """(m, 3) int64 vertex indices of the loop triangles (quads and n-gons triangulated)."""
    _calc_loop_triangles(mesh)
    tris = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tris)
    return tris.reshape(-1, 3).astype(np.int64)


def read_edges(mesh):
    """(e, 2) int64 vertex pairs of `mesh.edges`, in edge order."""
    pairs = np.empty(len(mesh.edges) * 2, dtype=np.int32)
    mesh.edges.foreach_get("vertices", pairs)
    return pairs.reshape(-1, 2).astype(np.int64)


def read_sharp_edges(mesh):
    """(k, 2) int64 vertex pairs of the edges marked sharp."""
    return read_edges(mesh)[read_sharp_edge_mask(mesh)]


def read_vertex_weights(obj, mesh, group_name):
    """(n,) float64 weight of every vertex of `mesh` in `obj`'s vertex group `group_name`;
    0 for vertices outside the group. ValueError if the object has no such group."""
    group = obj.vertex_groups.get(group_name)
    if group is None:
        raise ValueError(f"object '{obj.name}' has no vertex group '{group_name}'")
    index = group.index
    weights = np.zeros(len(mesh.vertices), dtype=np.float64)
    # Deform weights have no foreach_get: one pass over the vertices' group lists.
    for vertex in mesh.vertices:
        for element in vertex.groups:
            if element.group == index:
                weights[vertex.index] = element.weight
                break
    return weights


def surface_area(vertices, faces, matrix_world=None):
    """Total area of the triangles, in world space when `matrix_world` (4x4) is given (so the
    object's scale counts, non-uniform scale too)."""
    v = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    if matrix_world is not None:
        m = np.asarray(matrix_world, dtype=np.float64)
        v = v @ m[:3, :3].T + m[:3, 3]
    t = v[np.asarray(faces, dtype=np.int64).reshape(-1, 3)]
    return 0.5 * float(np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1).sum())


def unique_pairs(pairs):
    """(k, 2) int64 vertex pairs, each sorted, unique, in lexicographic order."""
    p = np.sort(np.asarray(pairs, dtype=np.int64).reshape(-1, 2), axis=1)
    if len(p) == 0:
        return p
    n = int(p[:, 1].max()) + 1  # one int64 key per pair, as in triangle_edges
    keys = np.unique(p[:, 0] * n + p[:, 1])
    return np.column_stack([keys // n, keys % n])


def triangle_edges(triangles):
    """Unique undirected edges (e, 2), sorted pairs in lexicographic order, and how many
    triangles use each."""
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    a = t.ravel()
    b = t[:, [1, 2, 0]].ravel()
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    # one int64 key per edge: np.unique(axis=0) on the pairs took 6.7 s for the 4.8 million
    # edge uses of 1.6 million faces, this 0.76 s (indices stay below 3e9, so n * n fits)
    n = int(hi.max()) + 1 if len(hi) else 1
    keys, counts = np.unique(lo * n + hi, return_counts=True)
    return np.column_stack([keys // n, keys % n]), counts


def boundary_edges(triangles):
    """(b, 2) vertex pairs of the edges used by exactly one triangle."""
    edges, counts = triangle_edges(triangles)
    return edges[counts == 1]


def _keep_triangle_edges(pairs, edges, vertex_count):
    """The pairs that are among `edges` (the triangles' edges: drops loose edges), sorted and
    unique."""
    if len(pairs) == 0:
        return np.empty((0, 2), dtype=np.int64)
    key = lambda p: p[:, 0] * vertex_count + p[:, 1]  # noqa: E731
    pairs = unique_pairs(pairs)
    return pairs[np.isin(key(pairs), key(edges))]


@dataclass
class MeshInput:
    """What the remesher needs, copied out of Blender (safe to use on another thread)."""
    vertices: np.ndarray                 # (n, 3) float64, object space
    faces: np.ndarray                    # (m, 3) int64
    feature_edges: Optional[np.ndarray]  # (k, 2) int64, or None when there are none
    density_weights: Optional[np.ndarray]  # (n,) float64 in [0, 1], or None
    sharp_edge_count: int = 0
    boundary_edge_count: int = 0

    @property
    def used_vertex_count(self):
        if len(self.faces) == 0:
            return 0
        return int(np.count_nonzero(np.bincount(np.asarray(self.faces).ravel())))


def read_input(obj, depsgraph=None, *, apply_modifiers=True, use_sharp_edges=True,
               boundary_as_features=True, density_group="", density_strength=1.0):
    """Reads `obj` (a mesh object) into a MeshInput. With `apply_modifiers`, the evaluated mesh
    of `depsgraph` is read (modifiers applied), else the object's own mesh data."""
    if obj.type != 'MESH':
        raise ValueError(f"'{obj.name}' is a {obj.type.lower()} object, not a mesh")
    evaluated = None
    if apply_modifiers:
        if depsgraph is None:
            raise ValueError("apply_modifiers needs a depsgraph")
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh(preserve_all_data_layers=True, depsgraph=depsgraph)
    else:
        mesh = obj.data
    try:
        vertices = read_positions(mesh)
        faces = read_triangles(mesh)
        n = len(vertices)
        pieces = []
        sharp = np.empty((0, 2), dtype=np.int64)
        edges, uses = triangle_edges(faces)
        if use_sharp_edges:
            sharp = _keep_triangle_edges(read_sharp_edges(mesh), edges, n)
            pieces.append(sharp)
        boundary = edges[uses == 1]
        if boundary_as_features:  # the remesher treats them as features anyway
            pieces.append(boundary)
        features = None
        if pieces and sum(len(p) for p in pieces):
            features = unique_pairs(np.concatenate(pieces))
        weights = None
        if density_group:
            weights = read_vertex_weights(obj, mesh, density_group)
            weights = np.clip(weights * float(density_strength), 0.0, 1.0)
    finally:
        if evaluated is not None:
            evaluated.to_mesh_clear()
    return MeshInput(vertices=vertices, faces=faces, feature_edges=features,
                     density_weights=weights, sharp_edge_count=len(sharp),
                     boundary_edge_count=len(boundary))


# -- writing --------------------------------------------------------------------------------

def write_mesh(mesh, vertices, faces):
    """Fills an empty `mesh` with triangles `faces` (m, 3) over `vertices` (n, 3)."""
    v = np.ascontiguousarray(vertices, dtype=np.float32).reshape(-1, 3)
    f = np.ascontiguousarray(faces, dtype=np.int32).reshape(-1, 3)
    if len(mesh.vertices) or len(mesh.polygons):
        raise ValueError(f"mesh '{mesh.name}' is not empty")
    if len(f) and (f.min() < 0 or f.max() >= len(v)):
        raise ValueError(f"face indices must be in [0, {len(v)}), got [{f.min()}, {f.max()}]")
    mesh.vertices.add(len(v))
    mesh.vertices.foreach_set("co", v.ravel())
    mesh.loops.add(3 * len(f))
    mesh.loops.foreach_set("vertex_index", f.ravel())
    mesh.polygons.add(len(f))
    mesh.polygons.foreach_set("loop_start", np.arange(0, 3 * len(f), 3, dtype=np.int32))
    if _rna_writable(bpy.types.MeshPolygon, "loop_total"):  # 3.x; derived in 4.x
        mesh.polygons.foreach_set("loop_total", np.full(len(f), 3, dtype=np.int32))
    mesh.update(calc_edges=True)


def vertex_valence_classes(vertex_count, faces):
    """Per vertex: -1 valence below optimal, +1 above, 0 regular (optimal: 6 inside, 4 on a
    boundary; the paper's Fig. 5), for vertices of `faces`; unused vertices are 0."""
    edges, counts = triangle_edges(faces)
    valence = np.bincount(edges.ravel(), minlength=vertex_count)
    on_boundary = np.zeros(vertex_count, dtype=bool)
    on_boundary[edges[counts == 1].ravel()] = True
    optimal = np.where(on_boundary, 4, 6)
    used = valence > 0
    return np.where(used, np.sign(valence - optimal), 0).astype(np.int8)


def add_valence_colors(mesh, faces=None):
    """Adds (or replaces) the POINT color attribute VALENCE_ATTRIBUTE of `mesh` and makes it the
    active one: black for valence < optimal, white for > optimal, grey for regular."""
    if faces is None:
        faces = read_triangles(mesh)
    classes = vertex_valence_classes(len(mesh.vertices), faces)
    palette = np.array([VALENCE_COLOR_LOW, VALENCE_COLOR_REGULAR, VALENCE_COLOR_HIGH],
                       dtype=np.float32)
    rgba = palette[classes + 1]
    old = mesh.color_attributes.get(VALENCE_ATTRIBUTE)
    if old is not None:
        mesh.color_attributes.remove(old)
    attr = mesh.color_attributes.new(VALENCE_ATTRIBUTE, 'BYTE_COLOR', 'POINT')
    attr.data.foreach_set("color", rgba.ravel())
    _set_active_color(mesh, attr)
    return attr


def read_color_attribute(mesh, name):
    """(n, 4) float colors of a POINT color attribute (for tests and stats)."""
    attr = mesh.color_attributes[name]
    rgba = np.empty(len(attr.data) * 4, dtype=np.float32)
    attr.data.foreach_get("color", rgba)
    return rgba.reshape(-1, 4)


def new_object_like(original, vertices, faces, *, view_layer, name=None):
    """A new mesh object "<name>_remeshed" holding the triangles, beside `original`: in the
    same collections, with its matrix_world, material slots and shading, made active and the
    only selected object of `view_layer`. `original` itself is not changed."""
    name = name or f"{original.name}_remeshed"
    mesh = bpy.data.meshes.new(name)
    try:
        write_mesh(mesh, vertices, faces)
        source = original.data if original.type == 'MESH' else None
        for slot in original.material_slots:
            mesh.materials.append(slot.material)
        if source is not None and len(source.polygons):
            _write_smooth(mesh, bool(read_smooth_mask(source).mean() >= 0.5))
        add_valence_colors(mesh, faces)
        obj = bpy.data.objects.new(name, mesh)
    except BaseException:
        bpy.data.meshes.remove(mesh)
        raise
    collections = list(original.users_collection) or [view_layer.active_layer_collection.collection]
    for collection in collections:
        collection.objects.link(obj)
    obj.matrix_world = original.matrix_world.copy()
    try:
        obj.select_set(True, view_layer=view_layer)
    except RuntimeError:  # its collections are excluded from this view layer
        return obj
    for other in list(view_layer.objects.selected):
        if other != obj:
            other.select_set(False, view_layer=view_layer)
    view_layer.objects.active = obj
    return obj
