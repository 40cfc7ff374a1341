# SPDX-License-Identifier: GPL-3.0-or-later
"""OBJECT_OT_esr_remesh (bpy.ops.object.explicit_remesh): each selected mesh object remeshed
into a new object beside it.

The settings are the operator's own properties (made from settings.py, like the sidebar's),
so the redo panel (Adjust Last Operation, F9) shows them and runs again, and scripts pass
them as keywords:

    bpy.ops.object.explicit_remesh(target_vertices=5000, density_group="detail",
                                   feature_angle=math.radians(60))

Angles are radians, as in all of Blender's Python API. A setting the caller did not pass is
taken from the sidebar's (Scene.esr_settings), in invoke() and in execute() alike; one it
passed is used as given. A setting that names data of an object (the density group) and was
not passed is each object's own (Object.esr_settings, which the sidebar shows for the active
object). A target value passed alone (target_vertices, target_ratio, target_edge_length)
chooses its target mode.

execute() is synchronous (scripts, `blender -b`, redo). invoke() in the UI runs the same native
calls on a worker thread, with a modal timer showing progress over all objects; Esc stops the
native call in progress. The worker thread never touches bpy: it gets numpy arrays and
RemeshOptions and hands back dicts. The new objects are made only when every native call has
ended, so a cancelled or failed run leaves the scene as it was; an object with bad input is
reported by name and the others are remeshed.
"""
import threading
import time

import bpy

from . import api, native_loader, panels, properties, settings as spec

native = native_loader.load()

# Events passed on to Blender while a remesh runs (view navigation); the others are eaten so
# the scene cannot change under the running job (undo, delete, mode switches...).
_PASS_THROUGH = {
    'MOUSEMOVE', 'INBETWEEN_MOUSEMOVE', 'MIDDLEMOUSE', 'WHEELUPMOUSE', 'WHEELDOWNMOUSE',
    'TRACKPADPAN', 'TRACKPADZOOM', 'MOUSEROTATE', 'NDOF_MOTION', 'WINDOW_DEACTIVATE',
}


def remesh_targets(context):
    """The selected mesh objects, the active one first; the active object alone when no mesh
    is selected (a script that only set the active object)."""
    active = context.active_object
    selected = [o for o in context.selected_objects if o.type == 'MESH']
    if not selected:
        return [active] if active is not None and active.type == 'MESH' else []
    if active in selected:
        selected.remove(active)
        selected.insert(0, active)
    return selected


class RemeshWorker:
    """Runs api.run_all(jobs) on a thread. The progress callback (called by the native side with
    the GIL held) records which job, the stage and the fraction, and returns the cancel flag."""

    def __init__(self, jobs, run_all=api.run_all):
        self.jobs = list(jobs)
        self.index = 0
        self.stage = "starting"
        self.fraction = 0.0   # over all jobs
        self.outcomes = None  # one result dict or exception per job, once done
        self.error = None     # esr_native.Cancelled, or what stopped them all
        self.started = time.monotonic()
        self._cancel = threading.Event()
        self._run_all = run_all
        self._thread = threading.Thread(target=self._main, name="esr-remesh", daemon=True)

    def start(self):
        self._thread.start()
        return self

    def cancel(self):
        self._cancel.set()

    @property
    def cancel_requested(self):
        return self._cancel.is_set()

    @property
    def object_name(self):
        return self.jobs[min(self.index, len(self.jobs) - 1)].object_name

    def done(self):
        return not self._thread.is_alive()

    def join(self, timeout=None):
        self._thread.join(timeout)
        return self.done()

    def progress(self, index, stage, fraction):
        self.index, self.stage = index, str(stage)
        self.fraction = (index + float(fraction)) / len(self.jobs)
        return self._cancel.is_set()

    def _main(self):
        try:
            self.outcomes = self._run_all(self.jobs, self.progress)
        except BaseException as exc:  # handed to the main thread, which reports it
            self.error = exc


def report_error(operator, object_name, exc, level='ERROR'):
    """A report for a failed remesh of one object; returns the operator's result set."""
    if isinstance(exc, native.Cancelled):
        operator.report({'WARNING'}, f"Remeshing '{object_name}' was cancelled")
    elif isinstance(exc, ValueError):
        operator.report({level}, f"Cannot remesh '{object_name}': {exc}")
    elif isinstance(exc, native.RemeshError):
        operator.report({level}, f"Remeshing '{object_name}' failed: {exc}")
    else:
        operator.report({level}, f"Remeshing '{object_name}' failed: {type(exc).__name__}: {exc}")
    return {'CANCELLED'}


class OBJECT_OT_esr_remesh(bpy.types.Operator):
    """Remesh the selected meshes into new objects with near-equilateral triangles and almost
    all vertices of valence 6 (Surazhsky & Gotsman 2003)"""
    bl_idname = "object.explicit_remesh"
    bl_label = "Explicit Remesh"
    bl_options = {'REGISTER', 'UNDO'}

    __annotations__ = properties.operator_annotations()

    _running = None  # the RemeshWorker of the modal run in progress (one at a time)

    @classmethod
    def poll(cls, context):
        if not remesh_targets(context):
            obj = context.active_object
            what = f" ('{obj.name}' is a {obj.type.lower()})" if obj is not None else ""
            cls.poll_message_set(f"Needs a selected mesh object{what}")
            return False
        if context.mode != 'OBJECT':
            cls.poll_message_set("Works in Object Mode only (switch out of "
                                 f"{context.mode.replace('_', ' ').title()})")
            return False
        if OBJECT_OT_esr_remesh._running is not None:
            cls.poll_message_set("A remesh is already running (Esc cancels it)")
            return False
        return True

    def draw(self, context):
        panels.draw_settings(self.layout, self, advanced=True)

    def settings(self, context):
        """Every setting: as the caller passed it, else the sidebar's. A target value passed
        alone chooses its mode. Filled into the properties, so that redo runs the same; an
        object's own setting only when every object has the same value (then redo, and the
        redo panel, show it), else it is None: each object's own (api.prepare_all)."""
        given = {k for k in properties.KEYWORDS if self.properties.is_property_set(k)}
        mode = spec.target_mode_of(given, self.target_mode if "target_mode" in given else None)
        scene = context.scene.esr_settings
        for keyword in properties.SCENE_KEYWORDS:
            if keyword not in given:
                setattr(self, keyword, getattr(scene, keyword))
        each_own = []
        for keyword in properties.OBJECT_KEYWORDS:
            if keyword in given:
                continue
            values = {getattr(obj.esr_settings, keyword) for obj in remesh_targets(context)}
            if len(values) == 1:
                setattr(self, keyword, values.pop())
            else:
                each_own.append(keyword)
        if mode is not None:
            self.target_mode = mode
        return {**properties.settings_from(self), **dict.fromkeys(each_own)}

    def _prepare(self, context):
        """The jobs, or None after reporting why there are none."""
        try:
            settings = properties.checked_settings(self.settings(context))
        except ValueError as exc:
            self.report({'ERROR'}, str(exc))
            return None
        jobs, self._failures = api.prepare_all(remesh_targets(context), settings,
                                               depsgraph=context.evaluated_depsgraph_get())
        if not jobs:
            for name, exc in self._failures:
                report_error(self, name, exc)
            return None
        return jobs

    # -- synchronous -----------------------------------------------------------------------

    def execute(self, context):
        jobs = self._prepare(context)
        if jobs is None:
            return {'CANCELLED'}
        return self._complete(context, jobs, api.run_all(jobs))

    # -- modal, on a worker thread ----------------------------------------------------------

    def invoke(self, context, event):
        if context.window is None:  # blender -b, or called without a window
            return self.execute(context)
        jobs = self._prepare(context)
        if jobs is None:
            return {'CANCELLED'}
        self._worker = RemeshWorker(jobs).start()
        OBJECT_OT_esr_remesh._running = self._worker
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        self._status(context, f"Remeshing '{jobs[0].object_name}'...")
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        worker = self._worker
        if event.type == 'ESC' and event.value == 'PRESS' and not worker.cancel_requested:
            worker.cancel()
        if event.type == 'TIMER':
            if not worker.done():
                context.window_manager.progress_update(int(100 * worker.fraction))
                what = "Cancelling" if worker.cancel_requested else "Remeshing"
                of = f" ({worker.index + 1} of {len(worker.jobs)})" if len(worker.jobs) > 1 else ""
                self._status(context, f"{what} '{worker.object_name}'{of}: {worker.stage} "
                                      f"{100 * worker.fraction:.0f}%  (Esc to cancel)")
                return {'RUNNING_MODAL'}
            self._end(context)
            if worker.error is not None:
                return report_error(self, worker.object_name, worker.error)
            if worker.cancel_requested:  # finished before it saw the request: keep nothing
                return report_error(self, worker.object_name, native.Cancelled("cancelled"))
            return self._complete(context, worker.jobs, worker.outcomes)
        return {'PASS_THROUGH'} if event.type in _PASS_THROUGH else {'RUNNING_MODAL'}

    def cancel(self, context):
        # Blender ends the modal run (file load, window closed): stop the native side too.
        worker = getattr(self, "_worker", None)
        if worker is not None:
            worker.cancel()
            worker.join(timeout=10.0)
        self._end(context)

    def _complete(self, context, jobs, outcomes):
        """Makes the new objects (all or none) and reports on each object. A failed object is
        an error when nothing was made, else a warning beside the others' results."""
        failures = list(self._failures)
        failures += [(job.object_name, out) for job, out in zip(jobs, outcomes)
                     if isinstance(out, Exception)]
        try:
            made = api.finish_all(jobs, outcomes, view_layer=context.view_layer)
        except Exception as exc:
            self.report({'ERROR'}, "Adding the remeshed objects failed, none was added: "
                                   f"{type(exc).__name__}: {exc}")
            return {'CANCELLED'}
        level = 'WARNING' if made else 'ERROR'
        for name, exc in failures:
            report_error(self, name, exc, level)
        done = [job for job, out in zip(jobs, outcomes) if not isinstance(out, Exception)]
        for job, new_obj in zip(done, made):
            self._report_done(job.object_name, new_obj)
        return {'FINISHED'} if made else {'CANCELLED'}

    def _end(self, context):
        timer = getattr(self, "_timer", None)
        if timer is not None:
            context.window_manager.event_timer_remove(timer)
            self._timer = None
            context.window_manager.progress_end()
            self._status(context, None)
        OBJECT_OT_esr_remesh._running = None

    @staticmethod
    def _status(context, text):
        workspace = getattr(context, "workspace", None)
        if workspace is not None:
            workspace.status_text_set(text)

    def _report_done(self, name, new_obj):
        stats = api.stored_stats(new_obj)
        for warning in api.input_warnings(stats) + api.run_warnings(stats):
            self.report({'WARNING'}, f"'{name}': {warning}")
        self.report({'INFO'}, f"Remeshed '{name}' into '{new_obj.name}': {api.summary(stats)}")


_classes = (OBJECT_OT_esr_remesh,)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
