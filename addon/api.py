# SPDX-License-Identifier: GPL-3.0-or-later
"""Python API of the add-on: remesh an object into a new one.

    from explicit_remesh import api      # bl_ext.<repo>.explicit_remesh in Blender 4.2+
    new_obj = api.remesh_object(bpy.context.active_object, target_vertices=5000,
                                density_group="density", feature_angle_rad=0.6)

remesh_object runs three steps. The operator's execute() calls remesh_object itself, and its
invoke() (the UI) runs the same steps with step 2 on a worker thread, so all give identical
results:

1. `prepare(obj, settings, ...)` copies everything out of Blender into a RemeshJob and checks
   it (main thread; raises ValueError for input the user can fix);
2. `run(job, progress)` calls esr_native.remesh; it touches no bpy data;
3. `finish(job, result, ...)` writes the result as a new object beside the original.

Nothing in the scene changes before step 3, that is before the native call succeeded.
"""
import json
from dataclasses import dataclass, field

import bpy

from . import conversion, native_loader, properties

native = native_loader.load()


@dataclass
class RemeshJob:
    """The input of one native call, copied out of Blender (safe on a worker thread)."""
    object_name: str
    mesh_input: conversion.MeshInput
    options: object                              # esr_native.RemeshOptions
    settings: dict
    warnings: list = field(default_factory=list)  # from validate_mesh (isolated vertices...)


def resolve_settings(target_vertices=None, **settings):
    """All settings: the defaults, overridden by `settings` (names of ESR_PG_settings).
    `target_vertices` asks for that many output vertices (target mode COUNT)."""
    unknown = sorted(set(settings) - set(properties.ALL_SETTINGS))
    if unknown:
        raise TypeError(f"unknown setting(s) {', '.join(unknown)}; "
                        f"known: {', '.join(properties.ALL_SETTINGS)}")
    resolved = properties.default_settings()
    resolved.update(settings)
    if target_vertices is not None:
        resolved["target_mode"] = 'COUNT'
        resolved["target_vertex_count"] = int(target_vertices)
    return resolved


def prepare(obj, settings, *, depsgraph=None):
    """Reads and checks `obj` with the full `settings` dict; ValueError names the problem."""
    if obj is None:
        raise ValueError("no object given")
    if obj.type != 'MESH':
        raise ValueError(f"'{obj.name}' is a {obj.type.lower()} object, not a mesh")
    if obj.mode != 'OBJECT':
        raise ValueError(f"'{obj.name}' is in {obj.mode.replace('_', ' ').title()} Mode; "
                         "switch to Object Mode")
    if settings["apply_modifiers"] and depsgraph is None:
        depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh_input = conversion.read_input(
        obj, depsgraph, apply_modifiers=settings["apply_modifiers"],
        use_sharp_edges=settings["use_sharp_edges"],
        density_group=settings["density_group"], density_strength=settings["density_strength"])
    if len(mesh_input.faces) == 0:
        raise ValueError(f"'{obj.name}' has no faces")
    options = properties.options_from_settings(settings, mesh_input.used_vertex_count)
    report = native.validate_mesh(mesh_input.vertices, mesh_input.faces)  # ValueError if bad
    return RemeshJob(object_name=obj.name, mesh_input=mesh_input, options=options,
                     settings=dict(settings), warnings=list(report.get("warnings", [])))


def run(job, progress=None):
    """The native call; no bpy. `progress(stage, fraction) -> bool` may request cancellation,
    then esr_native.Cancelled is raised. Raises ValueError or esr_native.RemeshError."""
    if not hasattr(native, "remesh"):
        raise native.RemeshError(
            f"this build of esr_native ({getattr(native, '__version__', '?')}) has no remesh()")
    m = job.mesh_input
    return native.remesh(m.vertices, m.faces, feature_edges=m.feature_edges,
                         density_weights=m.density_weights, options=job.options,
                         progress=progress)


def finish(job, result, *, original=None, view_layer=None):
    """Writes `result` as a new object beside the job's object and returns it."""
    if original is None:
        original = bpy.data.objects.get(job.object_name)
    if original is None:
        raise ValueError(f"object '{job.object_name}' no longer exists")
    if view_layer is None:
        view_layer = bpy.context.view_layer
    new_obj = conversion.new_object_like(original, result["vertices"], result["faces"],
                                         view_layer=view_layer)
    stats = result.get("stats")
    if stats is not None:
        new_obj["esr_stats"] = json.dumps(stats, separators=(",", ":"), default=float)
    return new_obj


def stored_stats(new_obj):
    """The stats dict `finish` stored on a result object ({} if none)."""
    try:
        return json.loads(new_obj.get("esr_stats", "{}"))
    except ValueError:
        return {}


def input_warnings(stats):
    """Warnings about the input (e.g. isolated vertices dropped) found in a result's stats."""
    return list(stats.get("quality_before", {}).get("input", {}).get("warnings", []))


def summary(stats):
    """One line about a result's stats: vertex counts, irregular %, angles, time."""
    before, after = stats.get("quality_before", {}), stats.get("quality_after", {})

    def pair(key, fmt):
        a, b = before.get(key), after.get(key)
        return f"{fmt.format(a) if a is not None else '?'} -> {fmt.format(b) if b is not None else '?'}"

    line = (f"vertices {pair('vertices', '{}')}, irregular {pair('irregular_percent', '{:.1f}')} %, "
            f"min angle {pair('min_angle_deg', '{:.1f}')} deg, "
            f"mean min angle {pair('mean_min_angle_deg', '{:.1f}')} deg")
    if "seconds" in stats:
        line += f", {stats['seconds']:.2f} s"
    return line


def remesh_object(obj, target_vertices=None, *, progress=None, **settings):
    """Remeshes `obj` (a mesh object in Object Mode) into a new object "<name>_remeshed" and
    returns it; `obj` is not changed. `settings` are ESR_PG_settings names (RemeshOptions
    fields such as feature_angle_rad, and target_mode, target_ratio, use_sharp_edges,
    density_group, density_strength, apply_modifiers); the others keep their
    defaults. Raises ValueError for bad input, esr_native.RemeshError when remeshing fails and
    esr_native.Cancelled when `progress` returned True."""
    job = prepare(obj, resolve_settings(target_vertices, **settings))
    result = run(job, progress)
    return finish(job, result, original=obj)
