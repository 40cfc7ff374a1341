# SPDX-License-Identifier: GPL-3.0-or-later
"""OBJECT_OT_esr_remesh (bpy.ops.object.explicit_remesh).

execute() is synchronous (scripts, `blender -b`, redo) and calls api.remesh_object with the
scene's settings. invoke() in the UI runs the same native call on a worker thread, with a modal
timer showing progress; Esc asks the native side to stop through the progress callback. The
worker thread never touches bpy: it gets numpy arrays and RemeshOptions and hands back a dict.
Nothing in the scene changes until the native call has succeeded; the result is a new object.
"""
import threading
import time

import bpy

from . import api, native_loader, properties

native = native_loader.load()

# Events passed on to Blender while a remesh runs (view navigation); the others are eaten so
# the scene cannot change under the running job (undo, delete, mode switches...).
_PASS_THROUGH = {
    'MOUSEMOVE', 'INBETWEEN_MOUSEMOVE', 'MIDDLEMOUSE', 'WHEELUPMOUSE', 'WHEELDOWNMOUSE',
    'TRACKPADPAN', 'TRACKPADZOOM', 'MOUSEROTATE', 'NDOF_MOTION', 'WINDOW_DEACTIVATE',
}


class RemeshWorker:
    """Runs api.run(job) on a thread. The progress callback (called by the native side with the
    GIL held) records the stage and fraction and returns the cancel flag."""

    def __init__(self, job, run=api.run):
        self.job = job
        self.stage = "starting"
        self.fraction = 0.0
        self.result = None
        self.error = None
        self.started = time.monotonic()
        self._cancel = threading.Event()
        self._run = run
        self._thread = threading.Thread(target=self._main, name="esr-remesh", daemon=True)

    def start(self):
        self._thread.start()
        return self

    def cancel(self):
        self._cancel.set()

    @property
    def cancel_requested(self):
        return self._cancel.is_set()

    def done(self):
        return not self._thread.is_alive()

    def join(self, timeout=None):
        self._thread.join(timeout)
        return self.done()

    def progress(self, stage, fraction):
        self.stage, self.fraction = str(stage), float(fraction)
        return self._cancel.is_set()

    def _main(self):
        try:
            self.result = self._run(self.job, self.progress)
        except BaseException as exc:  # handed to the main thread, which reports it
            self.error = exc


def report_error(operator, object_name, exc):
    """ERROR report for a failed remesh; returns the operator's result set."""
    if isinstance(exc, native.Cancelled):
        operator.report({'WARNING'}, f"Remeshing '{object_name}' was cancelled")
    elif isinstance(exc, ValueError):
        operator.report({'ERROR'}, f"Cannot remesh '{object_name}': {exc}")
    elif isinstance(exc, native.RemeshError):
        operator.report({'ERROR'}, f"Remeshing '{object_name}' failed: {exc}")
    else:
        operator.report({'ERROR'},
                        f"Remeshing '{object_name}' failed: {type(exc).__name__}: {exc}")
    return {'CANCELLED'}


class OBJECT_OT_esr_remesh(bpy.types.Operator):
    """Remesh the active mesh into a new object with near-equilateral triangles and almost
    all vertices of valence 6 (Surazhsky & Gotsman 2003)"""
    bl_idname = "object.explicit_remesh"
    bl_label = "Explicit Remesh"
    bl_options = {'REGISTER', 'UNDO'}

    _running = None  # the RemeshWorker of the modal run in progress (one at a time)

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None:
            cls.poll_message_set("Needs an active mesh object")
            return False
        if obj.type != 'MESH':
            cls.poll_message_set(f"Needs an active mesh object ('{obj.name}' is a "
                                 f"{obj.type.lower()})")
            return False
        if context.mode != 'OBJECT':
            cls.poll_message_set("Works in Object Mode only (switch out of "
                                 f"{context.mode.replace('_', ' ').title()})")
            return False
        if OBJECT_OT_esr_remesh._running is not None:
            cls.poll_message_set("A remesh is already running (Esc cancels it)")
            return False
        return True

    # -- synchronous -----------------------------------------------------------------------

    def execute(self, context):
        obj = context.active_object
        settings = properties.settings_from_group(context.scene.esr_settings)
        try:
            new_obj = api.remesh_object(obj, **settings)
        except Exception as exc:
            return report_error(self, getattr(obj, "name", "?"), exc)
        self._report_done(obj.name, new_obj)
        return {'FINISHED'}

    # -- modal, on a worker thread ----------------------------------------------------------

    def invoke(self, context, event):
        if context.window is None:  # blender -b, or called without a window
            return self.execute(context)
        obj = context.active_object
        settings = properties.settings_from_group(context.scene.esr_settings)
        try:
            job = api.prepare(obj, settings, depsgraph=context.evaluated_depsgraph_get())
        except Exception as exc:
            return report_error(self, getattr(obj, "name", "?"), exc)
        self._worker = RemeshWorker(job).start()
        OBJECT_OT_esr_remesh._running = self._worker
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        self._status(context, f"Remeshing '{job.object_name}'...")
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        worker = self._worker
        if event.type == 'ESC' and event.value == 'PRESS' and not worker.cancel_requested:
            worker.cancel()
        if event.type == 'TIMER':
            if not worker.done():
                context.window_manager.progress_update(int(100 * worker.fraction))
                what = "Cancelling" if worker.cancel_requested else "Remeshing"
                self._status(context, f"{what} '{worker.job.object_name}': {worker.stage} "
                                      f"{100 * worker.fraction:.0f}%  (Esc to cancel)")
                return {'RUNNING_MODAL'}
            self._end(context)
            return self._complete(context, worker)
        return {'PASS_THROUGH'} if event.type in _PASS_THROUGH else {'RUNNING_MODAL'}

    def cancel(self, context):
        # Blender ends the modal run (file load, window closed): stop the native side too.
        worker = getattr(self, "_worker", None)
        if worker is not None:
            worker.cancel()
            worker.join(timeout=10.0)
        self._end(context)

    def _complete(self, context, worker):
        name = worker.job.object_name
        if worker.error is not None:
            return report_error(self, name, worker.error)
        if worker.cancel_requested:  # finished before it saw the request: keep nothing
            return report_error(self, name, native.Cancelled("cancelled"))
        try:
            new_obj = api.finish(worker.job, worker.result, view_layer=context.view_layer)
        except Exception as exc:
            return report_error(self, name, exc)
        self._report_done(name, new_obj)
        return {'FINISHED'}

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
        for warning in api.input_warnings(stats):
            self.report({'WARNING'}, f"'{name}': {warning}")
        self.report({'INFO'}, f"Remeshed '{name}' into '{new_obj.name}': {api.summary(stats)}")


_classes = (OBJECT_OT_esr_remesh,)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
