# SPDX-License-Identifier: GPL-3.0-or-later
"""Python API of the add-on: remesh objects into new ones.

    import explicit_remesh                 # bl_ext.<repo>.explicit_remesh in Blender 4.2+
    new_obj = explicit_remesh.remesh_object(bpy.context.active_object, target_vertices=5000,
                                            density_group="density",
                                            feature_angle=math.radians(40))

The keywords are those of bpy.ops.object.explicit_remesh (settings.py lists them; angles in
radians). remesh_object runs three steps; the operator runs the same steps for each selected
object, with step 2 on a worker thread in the UI, so all give identical results:

1. `prepare(obj, settings, ...)` copies everything out of Blender into a RemeshJob and checks
   it (main thread; raises ValueError for input the user can fix);
2. `run(job, progress)` calls esr_native.remesh; it touches no bpy data;
3. `finish(job, result, ...)` writes the result as a new object beside the original, with the
   input's attributes carried by the core's map (attribute_transfer.py) when Keep Attributes
   is on, and `hide_original` hides the original (the setting Hide Original, on by default;
   docs/DESIGN.md#hidden-original).

Nothing in the scene changes before step 3, that is before the native call succeeded. For
several objects, `prepare_all`, `run_all` and `finish_all` do the same: an object with bad
input is set aside with its error and the others go on; the new objects are made only once
every native call has ended, all of them or (when one cannot be made) none, and the originals
are hidden only then.

A setting that names data of an object (the density group) may be None in the settings given
to `prepare_all`: each object then uses its own (Object.esr_settings, what the sidebar shows).
"""
import inspect
import json
from dataclasses import dataclass, field

import bpy
import numpy as np

from . import (attribute_borders, attribute_transfer, conversion, native_loader, object_links,
               properties, settings as spec)

native = native_loader.load()


@dataclass
class RemeshJob:
    """The input of one native call, copied out of Blender (safe on a worker thread)."""
    object_name: str
    mesh_input: conversion.MeshInput
    options: object                              # esr_native.RemeshOptions
    settings: dict
    warnings: list = field(default_factory=list)  # from validate_mesh (isolated vertices...)
    constraint_edges: object = None              # (k, 2) int64 input vertex pairs, or None
    border_warning: str = ""                     # why the borders are not kept, if they are not


def resolve_settings(base=None, **given):
    """Every setting: `base` (default: the defaults) overridden by `given` (keywords of
    settings.py). A target value given alone (target_vertices, target_ratio or
    target_edge_length) chooses its target mode."""
    unknown = sorted(set(given) - set(properties.KEYWORDS))
    if unknown:
        raise TypeError(f"unknown setting(s) {', '.join(unknown)}; "
                        f"known: {', '.join(properties.KEYWORDS)}")
    resolved = dict(properties.default_settings() if base is None else base)
    resolved.update(given)
    mode = spec.target_mode_of(given, given.get("target_mode"))
    if mode is not None:
        resolved["target_mode"] = mode
    return resolved


def own_settings(obj, settings):
    """`settings` with each None among the object's own settings (properties.OBJECT_KEYWORDS:
    the density group) replaced by the value `obj` keeps."""
    return {keyword: (getattr(obj.esr_settings, keyword)
                      if value is None and keyword in properties.OBJECT_KEYWORDS else value)
            for keyword, value in settings.items()}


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
        density_group=settings["density_group"], density_strength=settings["density_strength"],
        read_attributes=_attribute_reader(settings))
    if len(mesh_input.faces) == 0:
        raise ValueError(f"'{obj.name}' has no faces")
    source = mesh_input.attributes
    constraints = None
    if source is not None and settings["keep_borders"]:
        constraints = attribute_borders.constraint_edges(source)
        if len(constraints) == 0:
            constraints = None
    area = 0.0
    if settings["target_mode"] == 'EDGE_LENGTH':
        area = conversion.surface_area(mesh_input.vertices, mesh_input.faces,
                                       np.array(obj.matrix_world))
    options = properties.options_from_settings(settings, mesh_input.used_vertex_count, area)
    report = native.validate_mesh(mesh_input.vertices, mesh_input.faces)  # ValueError if bad
    border_warning = ""
    if constraints is not None and not _accepts_keyword(getattr(native, "remesh", None),
                                                      "constraint_edges"):
        border_warning = ("UV islands and material borders not kept: this build of esr_native "
                          "takes no constraint_edges")
        constraints = None
    return RemeshJob(object_name=obj.name, mesh_input=mesh_input, options=options,
                     settings=dict(settings), warnings=list(report.get("warnings", [])),
                     constraint_edges=constraints, border_warning=border_warning)


def _attribute_reader(settings):
    """What read_input calls to copy the attributes out, or None when they are not kept (both
    options need them: the borders are found from the UV maps, colors and materials)."""
    if not (settings["keep_attributes"] or settings["keep_borders"]):
        return None
    return attribute_transfer.read_source


def run(job, progress=None):
    """The native call; no bpy. `progress(stage, fraction) -> bool` may request cancellation,
    then esr_native.Cancelled is raised. Raises ValueError or esr_native.RemeshError."""
    if not hasattr(native, "remesh"):
        raise native.RemeshError(
            f"this build of esr_native ({getattr(native, '__version__', '?')}) has no remesh()")
    m = job.mesh_input
    extra = {}
    if job.constraint_edges is not None:
        extra["constraint_edges"] = job.constraint_edges
    return native.remesh(m.vertices, m.faces, feature_edges=m.feature_edges,
                         density_weights=m.density_weights, options=job.options,
                         progress=progress, **extra)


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
    try:
        lost = _keep(job, result, original, new_obj)
    except BaseException:
        mesh = new_obj.data
        bpy.data.objects.remove(new_obj)
        bpy.data.meshes.remove(mesh)
        raise
    stats = result.get("stats")
    if job.border_warning:
        lost.insert(0, job.border_warning)
    if stats is not None:
        if lost:
            stats = dict(stats, kept_warnings=lost)
        new_obj["esr_stats"] = json.dumps(stats, separators=(",", ":"), default=float)
    return new_obj


def _keep(job, result, original, new_obj):
    """With Keep Attributes: the input's attributes carried by the core's map, the parent and
    (when they were not applied) the modifiers copied. Returns what could not be kept."""
    source = job.mesh_input.attributes
    if not job.settings["keep_attributes"] or source is None:
        return []
    if not attribute_transfer.has_map(result):
        return ["attributes not carried: this build of esr_native reports no map"]
    attribute_transfer.carry(new_obj, source, result)
    object_links.copy_parent(original, new_obj)
    lost = [f"not carried: {', '.join(source.not_carried)}"] if source.not_carried else []
    if not job.settings["apply_modifiers"]:
        skipped = object_links.copy_modifiers(original, new_obj)
        if skipped:
            lost.append("modifier settings not copied: " + ", ".join(skipped))
    return lost


def _accepts_keyword(function, keyword):
    """Whether `function` takes `keyword` (a pybind11 function names it in its docstring)."""
    try:
        parameters = inspect.signature(function).parameters.values()
    except (TypeError, ValueError):
        return f"{keyword}:" in (getattr(function, "__doc__", None) or "")
    return any(p.name == keyword or p.kind == p.VAR_KEYWORD for p in parameters)


# -- several objects ------------------------------------------------------------------------

def prepare_all(objects, settings, *, depsgraph=None):
    """A RemeshJob for each object that can be remeshed, and (name, error) for the others. A
    None among the object settings is each object's own (`own_settings`)."""
    jobs, failures = [], []
    for obj in objects:
        try:
            jobs.append(prepare(obj, own_settings(obj, settings), depsgraph=depsgraph))
        except ValueError as exc:
            failures.append((getattr(obj, "name", "?"), exc))
    return jobs, failures


def run_all(jobs, progress=None):
    """Runs the jobs in order: one result dict, or the ValueError or RemeshError it raised,
    per job (a failed one does not stop the next). `progress(index, stage, fraction) -> bool`
    is `run`'s progress for job `index`; True stops them all with esr_native.Cancelled."""
    outcomes = []
    for index, job in enumerate(jobs):
        step = None
        if progress is not None:
            step = lambda stage, fraction, index=index: progress(index, stage, fraction)  # noqa: E731
        try:
            outcomes.append(run(job, step))
        except native.Cancelled:
            raise
        except (ValueError, native.RemeshError) as exc:
            outcomes.append(exc)
    return outcomes


def hide_original(original, settings, *, view_layer=None):
    """Hides `original` in the view layer (as H does; the outliner's eye shows it again) when
    `settings` ask for it (Hide Original): the result lies exactly on the original, and with
    both shown the viewport mixes the two meshes."""
    if not settings.get("hide_original", False):
        return
    try:
        original.hide_set(True, view_layer=view_layer or bpy.context.view_layer)
    except RuntimeError:  # not in this view layer: nothing shows it here
        pass


def finish_all(jobs, outcomes, *, view_layer=None):
    """The new objects of the jobs that succeeded, all selected, the first one active, and
    their originals hidden when the settings ask for it. If one cannot be made, the ones made
    are removed and the error raised: all or nothing, the originals as they were."""
    made = []
    try:
        for job, outcome in zip(jobs, outcomes):
            if not isinstance(outcome, Exception):
                made.append(finish(job, outcome, view_layer=view_layer))
    except BaseException:
        for obj in made:
            mesh = obj.data
            bpy.data.objects.remove(obj)
            bpy.data.meshes.remove(mesh)
        raise
    layer = view_layer or bpy.context.view_layer
    if len(made) > 1:
        for obj in made:
            try:
                obj.select_set(True, view_layer=layer)
            except RuntimeError:  # its collections are excluded from this view layer
                pass
        layer.objects.active = made[0]
    done = [job for job, outcome in zip(jobs, outcomes) if not isinstance(outcome, Exception)]
    for job in done:
        original = bpy.data.objects.get(job.object_name)
        if original is not None:
            hide_original(original, job.settings, view_layer=layer)
    return made


# -- reading results ------------------------------------------------------------------------

def stored_stats(new_obj):
    """The stats dict `finish` stored on a result object ({} if none)."""
    try:
        return json.loads(new_obj.get("esr_stats", "{}"))
    except ValueError:
        return {}


def input_warnings(stats):
    """Warnings about the input (e.g. isolated vertices dropped) and about what the result
    could not keep of it, found in a result's stats."""
    return (list(stats.get("quality_before", {}).get("input", {}).get("warnings", []))
            + list(stats.get("kept_warnings", [])))


def run_warnings(stats):
    """What the run had to give up to return its result (e.g. the surface-fidelity test relaxed
    to reach the vertex count), found in a result's stats."""
    return list(stats.get("warnings", []))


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


def remesh_object(obj, *, progress=None, **settings):
    """Remeshes `obj` (a mesh object in Object Mode) into a new object "<name>_remeshed" and
    returns it; `obj`'s data is not changed, and it is hidden unless hide_original=False.
    `settings` are the keywords of bpy.ops.object.explicit_remesh (settings.py:
    target_vertices, target_ratio, target_edge_length, feature_angle in radians,
    density_group, ...); the others keep their defaults, and a target value given alone
    chooses its target mode. Raises ValueError for bad input, esr_native.RemeshError when
    remeshing fails and esr_native.Cancelled when `progress(stage, fraction)` returned True."""
    job = prepare(obj, resolve_settings(**settings))
    result = run(job, progress)
    new_obj = finish(job, result, original=obj)
    hide_original(obj, job.settings)
    return new_obj
