"""What a newcomer does in Blender's window, run inside a Blender with a window (under Xvfb) by
test_window.py, which asserts on the JSON report this writes:

    blender [--factory-startup] -P tests/blender/window_session.py -- REPORT.json \\
        --zip ZIP [--install] [--pictures DIR]

With --install, the zip is installed and enabled as a user would (scripts/blender_install.py);
else it already is, in the profile Blender started with. Then, for each sample: open it, note
what the window shows (the object selected, active, framed; the tab the sidebar opens on),
click another sidebar tab and the Remesh tab again, click Explicit Remesh, wait for the modal
run, note the scene and the reports, toggle the irregular vertices on and off, undo and redo
with the keyboard. Last, a long run on the cow cancelled by Esc. Input is real X input
(scripts/blender_window.py); nothing here asserts, it notes what it saw, and a step that
cannot go on (a timeout, an exception) ends the session with the error in the report.

--pictures DIR writes the README's screenshots of the cow there: before, during and after a
run (the window's 3D view, with the sidebar; during, the whole window, for the status bar),
at PICTURE_BITS bits per channel, which keeps them under half their size at 8 bits.
"""
import argparse
import json
import pathlib
import sys
import time
import traceback

import bpy
import gpu
import numpy as np
from bpy_extras import view3d_utils
from mathutils import Vector

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import blender_install  # noqa: E402
import blender_window  # noqa: E402
import screen_capture  # noqa: E402
from blender_window import Until  # noqa: E402

SAMPLES = {"cow": "cow", "fandisk": "fandisk", "open_mushroom": "mushroom"}
PICTURE_SAMPLE = "cow"
# Bits per channel of the pictures: they hold 5800-6500 colours, mostly the viewport's shading
# and antialiased grid, and took 175-231 kB each at 8 bits, 101-140 kB at 6.
PICTURE_BITS = 6
REMESH_COMMAND = "bpy.ops.object.explicit_remesh("
TOGGLE_COMMAND = "bpy.ops.view3d.esr_show_irregular("
RUN_TIMEOUT_S = 300     # one remesh of a sample, on 2 busy cores with software OpenGL
LOAD_TIMEOUT_S = 60
UNDO_TIMEOUT_S = 30
# The cancelled run: a target the cow takes seconds to reach (esr-remesh used 11 s of CPU time
# for 50 000 vertices), so that Esc, pressed once the native side has called back, comes
# during the run.
LONG_RUN_TARGET = 50_000
STARTED_TIMEOUT_S = 60
CANCEL_TIMEOUT_S = 30


def scene_state(window):
    """The objects (name, data), which are hidden and selected, and the active one."""
    layer = window.window.view_layer
    objects = sorted(layer.objects, key=lambda o: o.name)
    active = layer.objects.active
    return {"objects": [[o.name, o.data.name if o.data else None] for o in objects],
            "hidden": [o.name for o in objects if o.hide_get(view_layer=layer)],
            "selected": [o.name for o in objects if o.select_get(view_layer=layer)],
            "active": active.name if active is not None else None}


def framed_fraction(window, obj):
    """How much of the 3D view's height and width the object's bounding box spans, and
    whether all its corners are inside the view (the part the sidebar does not cover)."""
    area = window.area('VIEW_3D')
    region = window.region(area, 'WINDOW')
    sidebar = window.region(area, 'UI')
    space = area.spaces.active
    corners = [obj.matrix_world @ Vector(corner) for corner in obj.bound_box]
    points = [view3d_utils.location_3d_to_region_2d(region, space.region_3d, c) for c in corners]
    if any(p is None for p in points):
        return {"inside": False, "height": 0.0, "width": 0.0}
    xs, ys = [p.x for p in points], [p.y for p in points]
    visible_width = region.width - (sidebar.width if space.show_region_ui else 0)
    return {"inside": min(xs) >= 0 and max(xs) <= visible_width
            and min(ys) >= 0 and max(ys) <= region.height,
            "height": (max(ys) - min(ys)) / region.height,
            "width": (max(xs) - min(xs)) / visible_width}


def read_reports(window):
    """The reports Blender showed since the last call (their texts, in order), read as a user
    would: the Info editor's reports selected and copied (then deleted, so the next call sees
    only newer ones). The timeline becomes an Info editor for that moment."""
    area = window.area('DOPESHEET_EDITOR')
    kind = area.type
    area.type = 'INFO'
    try:
        region = window.region(area, 'WINDOW')
        bpy.context.window_manager.clipboard = ""
        with window.context(area, region):
            bpy.ops.info.select_all(action='SELECT')
            bpy.ops.info.report_copy()
            bpy.ops.info.report_delete()
        return [line for line in bpy.context.window_manager.clipboard.splitlines() if line]
    finally:
        area.type = kind


def running(package):
    return package.operators.OBJECT_OT_esr_remesh._running


def save_picture(window, rgb, path):
    """The 3D view's area of a window capture, to `path`."""
    area = window.area('VIEW_3D')
    screen_capture.write_png(path, window.crop(rgb, area.x, area.y, area.width, area.height),
                             bits=PICTURE_BITS)


def loaded(path):
    """Waits until `path` is open and its 3D view has been drawn (and its sidebar, when the
    file shows it)."""
    name = pathlib.Path(path).name
    after = (blender_window.draws("VIEW_3D WINDOW"), blender_window.draws("VIEW_3D UI"))

    def drawn():
        if pathlib.Path(bpy.data.filepath).name != name:
            return False
        space = blender_window.Window().area('VIEW_3D').spaces.active
        return (blender_window.draws("VIEW_3D WINDOW") > after[0]
                and (blender_window.draws("VIEW_3D UI") > after[1] or not space.show_region_ui))

    yield Until(drawn, LOAD_TIMEOUT_S, f"{name} opened and drawn")
    return blender_window.Window()


def click_and_sync(window, point, what):
    window.click(*point)
    yield from window.sync(what)
    yield from window.redrawn("VIEW_3D UI", what)


def sample_steps(package, sample, note, pictures, hints):
    path = ROOT / "blend_samples" / f"{sample}.blend"
    bpy.ops.wm.open_mainfile(filepath=str(path))
    window = yield from loaded(path)
    area = window.area('VIEW_3D')
    sidebar = window.region(area, 'UI')
    obj_name = SAMPLES[sample]
    note["at_open"] = scene_state(window)
    note["sidebar_shown"] = area.spaces.active.show_region_ui
    note["framed"] = framed_fraction(window, bpy.data.objects[obj_name])
    note["category"] = getattr(sidebar, "active_panel_category", None)  # 4.1+ only

    # The tab it opens on, and the button, found as a user finds them: by looking.
    if not note["sidebar_shown"]:
        return  # no tab to click: test_window.py says so
    tabs = window.tabs(sidebar)
    note["tabs"] = [list(t) for t in tabs]
    button = yield from window.find_button(sidebar, REMESH_COMMAND, hint=hints.get("remesh"))
    note["button_at_open"] = button
    hints["remesh"] = button
    if button is None or not any(t[3] for t in tabs):
        return  # nothing to click: test_window.py says which
    remesh_tab = next(t for t in tabs if t[3])
    if pictures and sample == PICTURE_SAMPLE:
        window.move(*window.region_center(window.region(area, 'WINDOW')))
        yield from window.sync("moving the mouse away from the sidebar")
        save_picture(window, window.pixels(), pictures / "panel_before.png")

    # Another tab, then the Remesh tab again: the button goes and comes back.
    other = next(t for t in tabs if not t[3])
    yield from click_and_sync(window, blender_window.tab_center(other), "clicking another tab")
    note["button_on_other_tab"] = yield from window.button_under(*button)
    yield from click_and_sync(window, blender_window.tab_center(remesh_tab),
                              "clicking the Remesh tab")
    note["button_on_remesh_tab"] = yield from window.button_under(*button)
    read_reports(window)  # from here on, the reports of the run
    note["input_vertices"] = len(bpy.data.objects[obj_name].data.vertices)
    before = scene_state(window)
    note["before_run"] = before

    # The button: a modal run, which eats the marker key; wait on the scene instead.
    result_name = f"{obj_name}_remeshed"
    started = time.monotonic()
    window.click(*button)
    yield Until(lambda: result_name in bpy.data.objects and running(package) is None,
                RUN_TIMEOUT_S, f"the remesh of '{obj_name}' finished")
    note["run_seconds"] = round(time.monotonic() - started, 1)
    yield from window.sync("the end of the run")
    note["after_run"] = scene_state(window)
    note["result_vertices"] = len(bpy.data.objects[result_name].data.vertices)
    note["reports"] = read_reports(window)

    # The irregular vertices: on, and off again.
    yield from window.redrawn("VIEW_3D UI", "the run")
    toggle = yield from window.find_button(sidebar, TOGGLE_COMMAND, hint=hints.get("toggle"),
                                           below=button[1])
    hints["toggle"] = toggle
    note["toggle_found"] = toggle is not None
    shading = area.spaces.active.shading
    note["shading_before"] = [shading.type, shading.color_type]
    if toggle is not None:
        yield from click_and_sync(window, toggle, "showing the irregular vertices")
        note["shading_shown"] = [shading.type, shading.color_type]
        if pictures and sample == PICTURE_SAMPLE:
            window.move(*window.region_center(window.region(area, 'WINDOW')))
            yield from window.sync("moving the mouse away from the sidebar")
            yield from window.redrawn("VIEW_3D WINDOW", "the irregular vertices shown")
            save_picture(window, window.pixels(), pictures / "panel_after.png")
        yield from click_and_sync(window, toggle, "hiding the irregular vertices")
        note["shading_back"] = [shading.type, shading.color_type]

    # Undo and redo, with the mouse over the viewport.
    window.move(*window.region_center(window.region(area, 'WINDOW')))
    window.keys("ctrl+z")
    yield from window.sync("ctrl+z")
    yield Until(lambda: result_name not in bpy.data.objects, UNDO_TIMEOUT_S,
                f"undo removing '{result_name}'")
    note["after_undo"] = scene_state(blender_window.Window())
    window.keys("ctrl+shift+z")
    yield from window.sync("ctrl+shift+z")
    yield Until(lambda: result_name in bpy.data.objects, UNDO_TIMEOUT_S,
                f"redo bringing '{result_name}' back")
    note["after_redo"] = scene_state(blender_window.Window())
    note["reports_after_undo"] = read_reports(blender_window.Window())


def status_bar_changed(window):
    """A condition: the status bar differs from how it looked at the condition's first look.

    Asked from a wait that begins once the run's stage is known: each pass of Blender's event
    loop handles the modal operator's tick (which sets the status text from the stage, each
    0.1 s) before this script's timer and draws after it, and a wait's first look comes at a
    later pass than the one that saw the stage. So the first look shows texts set before it,
    and a change is a text set after the stage was known, with the stage."""
    first = []

    def changed():
        now = window.status_bar(window.pixels())
        if not first:
            first.append(now)
            return False
        return not np.array_equal(now, first[0])
    return changed


def cancel_steps(package, note, pictures, hints):
    """A long run on the cow, cancelled by Esc once it shows progress."""
    path = ROOT / "blend_samples" / "cow.blend"
    bpy.ops.wm.open_mainfile(filepath=str(path))
    window = yield from loaded(path)
    settings = window.window.scene.esr_settings
    settings.target_mode = 'COUNT'
    settings.target_vertices = LONG_RUN_TARGET
    area = window.area('VIEW_3D')
    sidebar = window.region(area, 'UI')
    note["sidebar_shown"] = area.spaces.active.show_region_ui
    if not note["sidebar_shown"]:
        return
    sidebar.tag_redraw()  # a setting changed from Python redraws nothing by itself
    yield from window.redrawn("VIEW_3D UI", "setting a large target")
    button = yield from window.find_button(sidebar, REMESH_COMMAND, hint=hints.get("remesh"))
    note["button"] = button
    if button is None:
        return
    read_reports(window)
    note["before"] = scene_state(window)
    window.click(*button)
    # Started: the native side has called back once (it does within 50 ms of starting).
    yield Until(lambda: running(package) is not None and running(package).stage != "starting",
                STARTED_TIMEOUT_S, "the long run starting")
    if pictures:  # the whole window: the status bar shows the stage
        yield Until(status_bar_changed(window), STARTED_TIMEOUT_S,
                    "the status bar showing the stage")
        screen_capture.write_png(pictures / "panel_during.png", window.pixels(),
                                 bits=PICTURE_BITS)
    note["running_at_escape"] = running(package) is not None
    pressed = time.monotonic()
    window.keys("Escape")
    yield Until(lambda: running(package) is None, CANCEL_TIMEOUT_S, "Esc ending the run")
    note["seconds_to_cancel"] = round(time.monotonic() - pressed, 2)
    yield from window.sync("the end of the cancelled run")
    note["after"] = scene_state(window)
    note["reports"] = read_reports(window)


def session(args, report):
    bpy.context.preferences.view.show_splash = False
    blender_window.install()
    if args.install:
        report["install"] = blender_install.install(args.zip)
    package = blender_install.enabled_package()
    report["package"] = package.__name__
    report["blender"] = bpy.app.version_string
    report["opengl"] = [gpu.platform.vendor_get(), gpu.platform.renderer_get(),
                        gpu.platform.version_get()]
    report["samples"] = {}
    hints = {}  # where buttons were: the same layout puts them at the same place
    for sample in SAMPLES:
        note = report["samples"][sample] = {}
        yield from noting_errors(note, sample_steps(package, sample, note, args.pictures, hints))
    note = report["cancel"] = {}
    yield from noting_errors(note, cancel_steps(package, note, args.pictures, hints))


def noting_errors(note, steps):
    """Runs `steps`; what stops them (a wait not met, an exception) goes into `note`, and the
    session goes on with the next sample."""
    try:
        yield from steps
    except Exception as exc:
        note["error"] = "".join(traceback.format_exception(exc))


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="window_session.py")
    parser.add_argument("report", type=pathlib.Path)
    parser.add_argument("--zip", type=pathlib.Path, required=True)
    parser.add_argument("--install", action="store_true")
    parser.add_argument("--pictures", type=pathlib.Path)
    args = parser.parse_args(argv)
    if args.pictures:
        args.pictures.mkdir(parents=True, exist_ok=True)
    report = {}

    def finish(error):
        if error is not None:
            report["error"] = "".join(traceback.format_exception(error))
        args.report.write_text(json.dumps(report, indent=1))
        bpy.ops.wm.quit_blender()

    blender_window.run_steps(session(args, report), finish)


main()
