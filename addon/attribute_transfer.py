# SPDX-License-Identifier: GPL-3.0-or-later
"""Carries what the input mesh holds onto the remeshed one by the core's map, with no
projection.

The core references every output vertex with its exact position on the original surface (the
paper's Section 3.2, "Back to the Original Surface"): an input triangle and barycentric
coordinates (docs/DESIGN.md#result-map). It also reports, for every output face corner, a triangle on
that face's side of any constraint curve, and the triangle each output face lies on. So every
attribute is carried exactly, by its domain (docs/DESIGN.md#carrying-attributes):

- POINT (vertex groups, shape keys, point attributes): the barycentric interpolation of the
  triangle's three vertex values at the tracked point; integers and booleans, which cannot be
  interpolated, from the corner nearest the point (largest barycentric);
- CORNER (UV maps, corner colors): the same, over the triangle's three corners (loops), at the
  corner's own point, so a corner on a UV seam reads the island its face is in;
- FACE (material index, smooth shading, face attributes): the value of the polygon the face
  lies on (the loop-triangle -> polygon table maps triangles back to the user's polygons);
- EDGE (seam, sharp, crease, bevel weight, edge attributes): the value of the original edge
  an output edge runs along, or of the marked chain it follows (edge_map.py), the default
  elsewhere.

`read_source` copies everything out of Blender into numpy (main thread, before the native
call); `carry` writes it onto the new object. The interpolation itself is numpy only.
"""
from dataclasses import dataclass, field
from typing import Optional

import bpy
import numpy as np

from . import conversion, edge_map

# The map's keys in the native result (esr_native.remesh).
MAP_KEYS = ("vertex_face", "vertex_barycentric", "corner_face", "corner_barycentric",
            "face_source")

# Generic attribute types: the foreach field, the number of components and whether values may
# be interpolated ('mix') or are taken from the nearest corner ('nearest').
ATTRIBUTE_TYPES = {
    'FLOAT': ("value", 1, 'mix'),
    'FLOAT2': ("vector", 2, 'mix'),
    'FLOAT_VECTOR': ("vector", 3, 'mix'),
    'FLOAT_COLOR': ("color", 4, 'mix'),
    'BYTE_COLOR': ("color", 4, 'mix'),
    'INT': ("value", 1, 'nearest'),
    'INT8': ("value", 1, 'nearest'),
    'BOOLEAN': ("value", 1, 'nearest'),
    'INT32_2D': ("value", 2, 'nearest'),
    'QUATERNION': ("value", 4, 'nearest'),
}
NUMPY_TYPES = {'INT': np.int32, 'INT8': np.int32, 'BOOLEAN': bool, 'INT32_2D': np.int32}

# Attributes carried by their own code below (or not at all): the positions, the shading and
# sharpness flags (conversion.py reads them on every Blender), the material index, the seams
# (MeshEdge.use_seam, an attribute "uv_seam" on 4.5+), and the result's own valence colors.
OWN_HANDLING = {"position", "material_index", conversion.SHARP_FACE_ATTRIBUTE,
                conversion.SHARP_EDGE_ATTRIBUTE, "uv_seam", conversion.VALENCE_ATTRIBUTE}
# Internal attributes (a leading dot) that are the user's data: the sculpt mask and face sets.
SCULPT_ATTRIBUTES = {".sculpt_mask", ".sculpt_face_set"}

# Edge flags kept as MeshEdge properties on Blender 3.x (generic EDGE attributes on 4.x, such
# as "crease_edge" and "bevel_weight_edge", are carried with the other attributes).
EDGE_PROPERTIES = {"use_seam": bool, "crease": np.float32, "bevel_weight": np.float32}

# Shape key settings copied as they are (the relative key is copied by name).
SHAPE_KEY_SETTINGS = ("interpolation", "mute", "vertex_group", "slider_min", "slider_max",
                      "value")


@dataclass
class Layer:
    """One generic attribute of the input: its values per element of its domain."""
    name: str
    domain: str
    data_type: str
    values: np.ndarray  # (count, components)


@dataclass
class ShapeKey:
    name: str
    offsets: np.ndarray  # (n, 3) the key's positions minus the remeshed input's positions
    settings: dict
    relative_key: str


@dataclass
class SourceAttributes:
    """The input mesh's attributes, copied out of Blender (safe on another thread)."""
    triangle_vertices: np.ndarray     # (m, 3) the loop triangles' vertices (the native faces)
    triangle_loops: np.ndarray        # (m, 3) their corners (loop indices)
    triangle_polygon: np.ndarray      # (m,) the polygon each triangle belongs to
    edges: np.ndarray                 # (e, 2) vertex pairs of mesh.edges, in edge order
    positions: np.ndarray             # (n, 3) the positions that were remeshed
    group_names: list = field(default_factory=list)
    group_weights: Optional[np.ndarray] = None  # (n, groups) float32, 0 outside a group
    shape_keys: list = field(default_factory=list)  # of ShapeKey, the reference key first
    shape_keys_relative: bool = True
    active_shape_key_index: int = 0
    uv_names: list = field(default_factory=list)
    uv_values: list = field(default_factory=list)   # (loops, 2) float32 per UV map
    uv_active: int = -1
    uv_render: int = -1
    color_active: str = ""
    color_render: str = ""
    layers: list = field(default_factory=list)      # of Layer
    material_index: Optional[np.ndarray] = None     # (polygons,) int32
    smooth: Optional[np.ndarray] = None             # (polygons,) bool
    edge_flags: dict = field(default_factory=dict)  # MeshEdge property -> (e,) values
    auto_smooth: Optional[tuple] = None             # (use_auto_smooth, angle) up to 4.0
    not_carried: list = field(default_factory=list)  # names of attributes left out, and why


# -- reading --------------------------------------------------------------------------------

def _foreach_get(collection, name, count, components, dtype):
    values = np.empty(count * components, dtype=dtype)
    collection.foreach_get(name, values)
    return values.reshape(count, components)


def _read_group_weights(mesh, group_count):
    weights = np.zeros((len(mesh.vertices), group_count), dtype=np.float32)
    if group_count == 0:
        return weights
    # Deform weights have no foreach_get: one pass over the vertices' group lists.
    for vertex in mesh.vertices:
        for element in vertex.groups:
            if element.group < group_count:
                weights[vertex.index, element.group] = element.weight
    return weights


def _read_shape_keys(obj, positions, source):
    """The object's shape keys, when its mesh data has the remeshed mesh's vertices (no
    modifier changed the topology), as offsets from the positions that were remeshed: the
    evaluated mesh already has the keys mixed in at their values, so offsets from it rebuild
    that mix on the result."""
    keys = obj.data.shape_keys if obj.type == 'MESH' else None
    if keys is None or not len(keys.key_blocks):
        return
    if len(obj.data.vertices) != len(positions):
        source.not_carried.append("shape keys (a modifier changed the vertex count)")
        return
    source.shape_keys_relative = bool(keys.use_relative)
    source.active_shape_key_index = int(obj.active_shape_key_index)
    for block in keys.key_blocks:
        co = _foreach_get(block.data, "co", len(block.data), 3, np.float32).astype(np.float64)
        settings = {name: getattr(block, name) for name in SHAPE_KEY_SETTINGS}
        relative = block.relative_key.name if block.relative_key is not None else ""
        source.shape_keys.append(ShapeKey(block.name, co - positions, settings, relative))


def _color_roles(mesh):
    colors = getattr(mesh, "color_attributes", None)
    if colors is None or not len(colors):
        return "", ""
    active = getattr(colors, "active_color", None)
    active = active.name if active is not None else ""
    index = getattr(colors, "render_color_index", -1)
    render = colors[index].name if 0 <= index < len(colors) else ""
    return active, render


def _read_layers(mesh, uv_names, source):
    for attr in mesh.attributes:
        name = attr.name
        internal = name.startswith(".") and name not in SCULPT_ATTRIBUTES
        if internal or name in OWN_HANDLING or name in uv_names:
            continue  # selection, UV pins, topology; carried on its own; or a UV map
        kind = ATTRIBUTE_TYPES.get(attr.data_type)
        if kind is None:
            source.not_carried.append(f"{name} ({attr.data_type.lower()} values)")
            continue
        if attr.domain not in ('POINT', 'CORNER', 'FACE', 'EDGE'):
            source.not_carried.append(f"{name} ({attr.domain.lower()} domain)")
            continue
        key, components, _ = kind
        dtype = NUMPY_TYPES.get(attr.data_type, np.float32)
        values = _foreach_get(attr.data, key, len(attr.data), components, dtype)
        source.layers.append(Layer(name, attr.domain, attr.data_type, values))


def read_source(obj, mesh, positions):
    """Everything `carry` writes, read from `mesh` (the mesh that was remeshed: `obj`'s
    evaluated mesh or its data, loop triangles computed) and `obj` (its vertex group names and
    shape keys). `positions` (n, 3) are the positions that were remeshed."""
    triangle_count = len(mesh.loop_triangles)
    source = SourceAttributes(
        triangle_vertices=_foreach_get(mesh.loop_triangles, "vertices", triangle_count, 3,
                                       np.int32).astype(np.int64),
        triangle_loops=_foreach_get(mesh.loop_triangles, "loops", triangle_count, 3,
                                    np.int32).astype(np.int64),
        triangle_polygon=_foreach_get(mesh.loop_triangles, "polygon_index", triangle_count, 1,
                                      np.int32).ravel().astype(np.int64),
        edges=conversion.read_edges(mesh), positions=np.asarray(positions, dtype=np.float64))
    source.group_names = [group.name for group in obj.vertex_groups]
    source.group_weights = _read_group_weights(mesh, len(source.group_names))
    _read_shape_keys(obj, positions, source)
    loop_count = len(mesh.loops)
    for index, layer in enumerate(mesh.uv_layers):
        source.uv_names.append(layer.name)
        source.uv_values.append(_foreach_get(layer.data, "uv", loop_count, 2, np.float32))
        if layer.active_render:
            source.uv_render = index
    source.uv_active = mesh.uv_layers.active_index if len(mesh.uv_layers) else -1
    source.color_active, source.color_render = _color_roles(mesh)
    _read_layers(mesh, set(source.uv_names), source)
    polygon_count = len(mesh.polygons)
    source.material_index = _foreach_get(mesh.polygons, "material_index", polygon_count, 1,
                                         np.int32).ravel()
    source.smooth = conversion.read_smooth_mask(mesh)
    if conversion.rna_has(bpy.types.Mesh, "use_auto_smooth"):  # gone in 4.1 (a modifier)
        source.auto_smooth = (bool(mesh.use_auto_smooth), float(mesh.auto_smooth_angle))
    edge_count = len(mesh.edges)
    source.edge_flags["use_edge_sharp"] = conversion.read_sharp_edge_mask(mesh)
    for name, dtype in EDGE_PROPERTIES.items():
        if conversion.rna_has(bpy.types.MeshEdge, name):
            source.edge_flags[name] = _foreach_get(mesh.edges, name, edge_count, 1, dtype).ravel()
    return source


# -- interpolation by the map (numpy only) --------------------------------------------------

def mix_at(values, element_of_corner, weights):
    """Per point: the sum over its triangle's three corners k of weights[., k] times
    values[element_of_corner[., k]]. values (count, c); element_of_corner (p, 3) indices into
    values; weights (p, 3) barycentric coordinates. Returns (p, c) float64."""
    picked = np.asarray(values, dtype=np.float64)[element_of_corner]   # (p, 3, c)
    return np.einsum("pk,pkc->pc", np.asarray(weights, dtype=np.float64), picked)


def nearest_at(values, element_of_corner, weights):
    """Per point: the value of its triangle's corner with the largest barycentric coordinate
    (for integers and booleans, which cannot be interpolated)."""
    nearest = np.argmax(weights, axis=1)
    return np.asarray(values)[element_of_corner[np.arange(len(nearest)), nearest]]


def point_values(values, source, result, how='mix'):
    """A POINT attribute of the input, (n, c), at every output vertex's tracked point."""
    corners = source.triangle_vertices[np.asarray(result["vertex_face"], dtype=np.int64)]
    weights = np.asarray(result["vertex_barycentric"], dtype=np.float64)
    return (mix_at if how == 'mix' else nearest_at)(values, corners, weights)


def corner_values(values, source, result, how='mix'):
    """A CORNER attribute of the input, (loops, c), at every output corner, in the output's
    loop order (face f's corners are loops 3f, 3f + 1, 3f + 2)."""
    faces = np.asarray(result["corner_face"], dtype=np.int64).reshape(-1)
    weights = np.asarray(result["corner_barycentric"], dtype=np.float64).reshape(-1, 3)
    return (mix_at if how == 'mix' else nearest_at)(values, source.triangle_loops[faces],
                                                    weights)


def face_polygons(source, result):
    """(m,) the input polygon each output face lies on."""
    return source.triangle_polygon[np.asarray(result["face_source"], dtype=np.int64)]


# -- writing --------------------------------------------------------------------------------

def _write_groups(obj, source, result):
    if not source.group_names:
        return
    weights = point_values(source.group_weights, source, result).astype(np.float32)
    for column, name in enumerate(source.group_names):
        group = obj.vertex_groups.new(name=name)
        carried = weights[:, column]
        inside = np.flatnonzero(carried > 0.0)  # a weight of 0 stays out of the group
        # one add() per distinct weight: deform weights have no foreach_set
        unique, inverse = np.unique(carried[inside], return_inverse=True)
        for k, weight in enumerate(unique):
            group.add(inside[inverse == k].tolist(), float(weight), 'REPLACE')


def _write_shape_keys(obj, source, result):
    if not source.shape_keys:
        return
    positions = np.asarray(result["vertices"], dtype=np.float64)
    blocks = []
    for key in source.shape_keys:
        block = obj.shape_key_add(name=key.name, from_mix=False)
        co = positions + point_values(key.offsets, source, result)
        block.data.foreach_set("co", co.astype(np.float32).ravel())
        blocks.append(block)
    # the mesh's own positions are the reference key's, as Blender keeps them
    obj.data.vertices.foreach_set("co", _foreach_get(blocks[0].data, "co", len(positions), 3,
                                                     np.float32).ravel())
    by_name = {block.name: block for block in blocks}
    for key, block in zip(source.shape_keys, blocks):
        for name in SHAPE_KEY_SETTINGS:  # the slider range before the value it bounds
            setattr(block, name, key.settings[name])
        if key.relative_key in by_name:
            block.relative_key = by_name[key.relative_key]
    obj.data.shape_keys.use_relative = source.shape_keys_relative
    obj.active_shape_key_index = min(source.active_shape_key_index, len(blocks) - 1)


def _write_uv_maps(mesh, source, result):
    for index, (name, values) in enumerate(zip(source.uv_names, source.uv_values)):
        layer = mesh.uv_layers.new(name=name)
        layer.data.foreach_set("uv", corner_values(values, source, result).astype(
            np.float32).ravel())
    if source.uv_active >= 0:
        mesh.uv_layers.active_index = source.uv_active
    if source.uv_render >= 0:
        mesh.uv_layers[source.uv_render].active_render = True


def _new_attribute(mesh, name, data_type, domain):
    old = mesh.attributes.get(name)
    if old is not None:
        if old.data_type == data_type and old.domain == domain:
            return old
        mesh.attributes.remove(old)
    return mesh.attributes.new(name, data_type, domain)


def _write_layers(mesh, source, result, polygons, edges):
    for layer in source.layers:
        key, _, how = ATTRIBUTE_TYPES[layer.data_type]
        if layer.domain == 'POINT':
            values = point_values(layer.values, source, result, how)
        elif layer.domain == 'CORNER':
            values = corner_values(layer.values, source, result, how)
        elif layer.domain == 'FACE':
            values = layer.values[polygons]
        else:
            values = edge_map.carried(edges, layer.values)
        attr = _new_attribute(mesh, layer.name, layer.data_type, layer.domain)
        attr.data.foreach_set(key, np.ascontiguousarray(values, dtype=layer.values.dtype).ravel())
    colors = getattr(mesh, "color_attributes", None)
    if colors is not None:
        conversion.set_color_roles(mesh, source.color_active, source.color_render)


def _write_faces(mesh, source, polygons):
    mesh.polygons.foreach_set("material_index", source.material_index[polygons])
    conversion.write_smooth_mask(mesh, source.smooth[polygons])
    if source.auto_smooth is not None:
        mesh.use_auto_smooth, mesh.auto_smooth_angle = source.auto_smooth


def _write_edges(mesh, source, edges):
    sharp = edge_map.carried(edges, source.edge_flags["use_edge_sharp"], False)
    conversion.write_sharp_edges(mesh, sharp)
    for name, values in source.edge_flags.items():
        if name != "use_edge_sharp" and conversion.rna_writable(bpy.types.MeshEdge, name):
            mesh.edges.foreach_set(name, edge_map.carried(edges, values))


def has_map(result):
    return all(key in result for key in MAP_KEYS)


def carry(obj, source, result):
    """Writes `source` (read_source of the input) onto `obj`, the new object made from
    `result` (esr_native.remesh's dict with its map). ValueError when the map does not fit."""
    mesh = obj.data
    m, n = len(result["faces"]), len(result["vertices"])
    if len(mesh.polygons) != m or len(mesh.vertices) != n:
        raise ValueError(f"mesh '{mesh.name}' does not hold the result ({n} vertices, {m} "
                         f"faces)")
    shapes = {"vertex_face": (n,), "vertex_barycentric": (n, 3), "corner_face": (m, 3),
              "corner_barycentric": (m, 3, 3), "face_source": (m,)}
    for key, shape in shapes.items():
        if np.shape(result[key]) != shape:
            raise ValueError(f"map '{key}' has shape {np.shape(result[key])}, expected {shape}")
    triangles = len(source.triangle_vertices)
    for key in ("vertex_face", "corner_face", "face_source"):
        index = np.asarray(result[key])
        if index.size and (index.min() < 0 or index.max() >= triangles):
            raise ValueError(f"map '{key}' names triangles outside [0, {triangles})")
    polygons = face_polygons(source, result)
    edges = edge_map.build(source.triangle_vertices, source.edges, source.positions, result,
                           conversion.read_edges(mesh))
    _write_groups(obj, source, result)
    _write_uv_maps(mesh, source, result)
    _write_layers(mesh, source, result, polygons, edges)
    _write_faces(mesh, source, polygons)
    _write_edges(mesh, source, edges)
    _write_shape_keys(obj, source, result)
    mesh.update()
