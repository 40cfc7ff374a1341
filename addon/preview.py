# SPDX-License-Identifier: GPL-3.0-or-later
"""What the sidebar shows before a run: the input's vertex count and the count the settings ask
for, for the active object.

The count is settings.target_vertex_count of two numbers of the mesh the remesher would read
(modifiers applied or not): its used vertex count and its world-space area. Those take a pass
over every face, and the panel redraws whenever the mouse moves over it, so they are kept per
object and Apply Modifiers until the depsgraph reports a change of geometry or transform, or a
file is loaded; the count itself is arithmetic on them, done at each redraw, so it follows
every change of the settings at once. No native call is made. The remesher reaches the count it is
asked for up to its last set of independent edge operations (+0.2 to +0.5 % on the three
samples, tests/blender/test_samples.py), so the panel says "about"
(docs/DESIGN.md#count-before-a-run).
"""
from dataclasses import dataclass

import bpy
import numpy as np

from . import conversion, settings as spec


@dataclass(frozen=True)
class InputMeasure:
    vertex_count: int  # vertices used by a face, as the remesher counts them
    area: float        # world space, object scale applied


# (object name, its mesh's name, apply_modifiers) -> InputMeasure; emptied by the handlers.
_measures = {}


def measure(obj, depsgraph, apply_modifiers):
    """The InputMeasure of `obj` (a mesh object), from the cache when it is there."""
    key = (obj.name, obj.data.name, bool(apply_modifiers))
    cached = _measures.get(key)
    if cached is None:
        cached = _measure_now(obj, depsgraph, apply_modifiers)
        _measures[key] = cached
    return cached


def _measure_now(obj, depsgraph, apply_modifiers):
    evaluated = obj.evaluated_get(depsgraph) if apply_modifiers else None
    mesh = evaluated.to_mesh() if evaluated is not None else obj.data
    try:
        faces = conversion.read_triangles(mesh)
        vertices = conversion.read_positions(mesh)
    finally:
        if evaluated is not None:
            evaluated.to_mesh_clear()
    used = int(np.count_nonzero(np.bincount(faces.ravel(), minlength=len(vertices))))
    area = conversion.surface_area(vertices, faces, np.array(obj.matrix_world)) if used else 0.0
    return InputMeasure(vertex_count=used, area=area)


def expected_vertex_count(settings, input_measure):
    """The count the settings ask for (the input's own when the target is 0)."""
    target = spec.target_vertex_count(settings, input_measure.vertex_count, input_measure.area)
    return target if target > 0 else input_measure.vertex_count


@bpy.app.handlers.persistent
def _forget_changed(scene, depsgraph):
    if any(u.is_updated_geometry or u.is_updated_transform for u in depsgraph.updates):
        _measures.clear()


@bpy.app.handlers.persistent
def _forget_all(*_args):
    _measures.clear()


_HANDLERS = ((bpy.app.handlers.depsgraph_update_post, _forget_changed),
             (bpy.app.handlers.load_post, _forget_all))


def register():
    for handlers, function in _HANDLERS:
        if function not in handlers:
            handlers.append(function)


def unregister():
    for handlers, function in _HANDLERS:
        if function in handlers:
            handlers.remove(function)
    _measures.clear()
