"""Drives Blender's window from a script running inside it, with real X input, as a user would;
for the window test (tests/blender/window_session.py) and blend_samples/make_samples.py.

    blender --factory-startup -P SCRIPT.py      # on an X server (Xvfb), with xdotool and xwd

The script hands a generator to `run_steps`. The generator yields what it waits for,
`Until(condition, timeout_s, what)`, and Blender's event loop runs meanwhile: the window draws
and handles the input sent to it. A wait that is not met in time raises TimeoutError in the
generator, naming what it waited for: every wait is bounded, none is a bare sleep.

Input goes to the X server through xdotool, so it takes the path of a user's: GHOST, the window
manager's handlers, the UI. `Window.sync()` then presses the marker key, bound here to an operator
that counts its calls, and waits for it: Blender handles events in order, so everything sent
before has been handled. A modal operator that eats keys (the remesh while it runs) stops the
marker too; a step that starts one waits on the scene instead.

What a script can look at besides bpy: the screen (screen_capture.py), the sidebar's tabs found
in it by the theme's tab colors, and the button under the mouse: PROBE_KEY runs an operator of
this module from the UI's keymap, which asks Blender's own Copy Python Command (an operator
button) or Copy Data Path (a property) for the button the mouse is over. Only a region with
buttons runs it: where the sidebar is transparent over the 3D view, nothing happens.
Why each of these is done this way: docs/DESIGN.md#the-window-test.
"""
import os
import pathlib
import subprocess
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import screen_capture  # noqa: E402

POLL_S = 0.01  # how often a wait looks at its condition
SLOW_WAIT_S = 2.0  # a wait this long is logged
XDOTOOL_TIMEOUT_S = 30
SYNC_TIMEOUT_S = 30
REDRAW_TIMEOUT_S = 30
# The marker: a key Xvfb's keyboard map has (F13 and above it lacks) that no keymap of Blender
# binds; Blender's event type and xdotool's X keysym.
MARKER_EVENT, MARKER_KEYSYM = 'PAUSE', "Pause"
PROBE_EVENT, PROBE_KEYSYM = 'INSERT', "Insert"  # the same, in the UI's keymap
NO_BUTTON = "(no button)"    # the probe's answer where the mouse is over no button
TAB_STRIP_SEARCH_PX = 32     # the tabs lie within this many pixels of the sidebar's edge
TAB_COLOR_TOLERANCE = 3      # 8-bit steps between the theme's tab color and the screen's


class Until:
    """A wait: `condition()` true within `timeout_s` seconds, else TimeoutError(`what`)."""

    def __init__(self, condition, timeout_s, what):
        self.condition, self.timeout_s, self.what = condition, float(timeout_s), what


def run_steps(steps, finish):
    """Runs the generator `steps` from a timer that survives file loads; `finish(error)` is
    called once it ends (error None when it returned, else what it raised)."""
    state = {"wait": None, "since": 0.0}

    def advance(throw=None):
        try:
            wait = steps.throw(throw) if throw is not None else steps.send(None)
        except StopIteration:
            finish(None)
            return None
        except BaseException as exc:  # handed to `finish`, which reports it
            finish(exc)
            return None
        if not isinstance(wait, Until):
            finish(TypeError(f"a step yielded {wait!r}, not an Until"))
            return None
        state["wait"], state["since"] = wait, time.monotonic()
        return POLL_S

    def tick():
        wait = state["wait"]
        if wait is None:
            return advance()
        try:
            met = wait.condition()
        except Exception as exc:
            return advance(throw=exc)
        if met:
            waited = time.monotonic() - state["since"]
            if waited >= SLOW_WAIT_S:  # in the log, for a run that takes long
                print(f"blender_window: {waited:.1f} s for {wait.what}", flush=True)
            return advance()
        if time.monotonic() - state["since"] > wait.timeout_s:
            return advance(throw=TimeoutError(f"{wait.what}: not within {wait.timeout_s:g} s"))
        return POLL_S

    bpy.app.timers.register(tick, first_interval=POLL_S, persistent=True)


# -- the marker and the redraw counters ------------------------------------------------------

_counts = {"marker": 0, "VIEW_3D WINDOW": 0, "VIEW_3D UI": 0}
_probe = {"answer": NO_BUTTON}


class WM_OT_esr_input_marker(bpy.types.Operator):
    """Counts its calls: the key it is bound to marks the end of the input sent before it"""
    bl_idname = "wm.esr_input_marker"
    bl_label = "Input Marker"
    bl_options = {'INTERNAL'}

    def execute(self, context):
        _counts["marker"] += 1
        return {'FINISHED'}


class UI_OT_esr_button_probe(bpy.types.Operator):
    """Notes what the button under the mouse is: Blender's Copy Python Command (an operator
    button) or Copy Data Path (a property) copies it to the clipboard"""
    bl_idname = "ui.esr_button_probe"
    bl_label = "Button Probe"
    bl_options = {'INTERNAL'}

    def invoke(self, context, event):
        wm = context.window_manager
        wm.clipboard = NO_BUTTON
        if bpy.ops.ui.copy_python_command_button.poll():
            bpy.ops.ui.copy_python_command_button()
        elif bpy.ops.ui.copy_data_path_button.poll():
            bpy.ops.ui.copy_data_path_button()
        _probe["answer"] = wm.clipboard
        return {'FINISHED'}


def _count_draw(name):
    _counts[name] += 1


_installed = []


def install():
    """Registers the marker and the probe with their keys, and counts the 3D views' redraws."""
    if _installed:
        return
    bpy.utils.register_class(WM_OT_esr_input_marker)
    bpy.utils.register_class(UI_OT_esr_button_probe)
    keyconfig = bpy.context.window_manager.keyconfigs.addon
    if keyconfig is None:
        raise RuntimeError("no add-on key configuration: Blender runs without a window")
    keymap = keyconfig.keymaps.new(name="Window", space_type='EMPTY')
    keymap.keymap_items.new(WM_OT_esr_input_marker.bl_idname, MARKER_EVENT, 'PRESS')
    keymap = keyconfig.keymaps.new(name="User Interface", space_type='EMPTY')
    keymap.keymap_items.new(UI_OT_esr_button_probe.bl_idname, PROBE_EVENT, 'PRESS')
    for region in ("WINDOW", "UI"):
        bpy.types.SpaceView3D.draw_handler_add(_count_draw, (f"VIEW_3D {region}",), region,
                                               'POST_PIXEL')
    _installed.append(True)


def draws(name):
    """How often the region `name` ("VIEW_3D WINDOW", "VIEW_3D UI") has been drawn."""
    return _counts[name]


# -- the window -------------------------------------------------------------------------------

def xdotool(*args):
    subprocess.run(["xdotool", *map(str, args)], check=True, stdout=subprocess.DEVNULL,
                   timeout=XDOTOOL_TIMEOUT_S)


class Window:
    """Blender's (only) window on the X screen: coordinates, input and pixels. Blender's
    coordinates have their origin at the window's bottom left, X's at its top left."""

    def __init__(self, window=None):
        self.window = window or bpy.context.window_manager.windows[0]
        self.display = os.environ.get("DISPLAY")

    # coordinates
    def area(self, kind):
        return next(a for a in self.window.screen.areas if a.type == kind)

    @staticmethod
    def region(area, kind):
        return next(r for r in area.regions if r.type == kind)

    def to_x(self, x, y):
        """X screen coordinates of the window point (x, y) in Blender's coordinates; the
        window's own position is its top left corner on the screen ((0, 0) under Xvfb, which
        has no window manager to place it)."""
        return int(self.window.x + x), int(self.window.y + self.window.height - 1 - y)

    def region_center(self, region):
        return region.x + region.width // 2, region.y + region.height // 2

    # input
    def move(self, x, y):
        xdotool("mousemove", *self.to_x(x, y))

    def click(self, x, y):
        xdotool("mousemove", *self.to_x(x, y), "click", 1)

    def keys(self, *keys):
        xdotool("key", *keys)

    def sync(self, what, *before):
        """Sends the xdotool commands `before` (if any) and the marker key in one call, and
        waits until the marker has been handled, and so all input sent before it. Yield from
        it: `yield from window.sync("clicking the tab")`."""
        expected = _counts["marker"] + 1
        xdotool(*before, "key", MARKER_KEYSYM)
        yield Until(lambda: _counts["marker"] >= expected, SYNC_TIMEOUT_S,
                    f"the marker key after {what}")

    def redrawn(self, name, what):
        """Waits for one more draw of the region `name`, after a sync. The region is tagged for
        a redraw first: what came before may have been drawn already, and nothing else might
        ask for another."""
        after = draws(name)
        space, region_type = name.split()
        for area in self.window.screen.areas:
            if area.type == space:
                for region in area.regions:
                    if region.type == region_type:
                        region.tag_redraw()
        yield Until(lambda: draws(name) > after, REDRAW_TIMEOUT_S, f"a redraw after {what}")

    def context(self, area=None, region=None):
        """bpy.context.temp_override for this window (and an area and region of it)."""
        kwargs = {"window": self.window, "screen": self.window.screen}
        if area is not None:
            kwargs["area"] = area
        if region is not None:
            kwargs["region"] = region
        return bpy.context.temp_override(**kwargs)

    # pixels
    def pixels(self):
        """The window as (h, w, 3) uint8 RGB, rows from the top (the screen through xwd)."""
        screen = screen_capture.capture(self.display)
        left, top = self.to_x(0, self.window.height - 1)
        return screen[top:top + self.window.height, left:left + self.window.width]

    def status_bar(self, rgb):
        """The status bar's part of `rgb` (from pixels()): the rows below every area of the
        screen (the status bar is a global area, not one of them)."""
        bottom = min(area.y for area in self.window.screen.areas)
        return rgb[self.window.height - bottom:]

    def crop(self, rgb, x, y, width, height):
        """The part of `rgb` (from pixels()) at Blender's (x, y) bottom left, of that size."""
        top = self.window.height - (y + height)
        return rgb[max(top, 0):top + height, max(x, 0):x + width]

    # what is under the mouse
    def button_under(self, x, y):
        """The button at (x, y): an operator button's Python command, a property's data
        path, or NO_BUTTON. Yield from it; the answer is `(yield from
        window.button_under(x, y))`. The mouse moves there in two motions, a sync apart: the
        first leaves the button it was over (Blender lets go of a hovered button on the
        motion that leaves it, and keeps only the last of motions that come together), the
        second enters the new one."""
        left, top = self.to_x(x, y)
        yield from self.sync(f"moving to ({x}, {y})", "mousemove", left + 1, top)
        _probe["answer"] = NO_BUTTON
        yield from self.sync(f"the probe at ({x}, {y})",
                             "mousemove", left, top, "key", PROBE_KEYSYM)
        return _probe["answer"]

    def find_button(self, region, command, *, hint=None, below=None):
        """The window point of a button of `region` whose probe answer starts with
        `command`, or None. Yield from it. `hint` (a point where it was before) is tried
        first; then the region is probed down its middle from the top (or from below the
        height `below`), half a widget's height apart, each probe two syncs."""
        if hint is not None:
            answer = yield from self.button_under(*hint)
            if answer.startswith(command):
                return tuple(hint)
        step = max(4, int(10 * bpy.context.preferences.system.ui_scale))
        x = region.x + (region.width - tab_strip_width()) // 2
        top = region.y + region.height if below is None else below
        for y in range(top - step, region.y, -step):
            answer = yield from self.button_under(x, y)
            if answer.startswith(command):
                return x, y
        return None

    # the sidebar's tabs
    def tabs(self, region):
        """The tabs of a sidebar `region` as [(x, y_top, y_bottom, active)], from the top, in
        window coordinates: the runs of the theme's tab colors along the strip at the region's
        outer edge, read from the screen."""
        rgb = self.pixels()
        theme = bpy.context.preferences.themes[0].view_3d.space
        active = np.round(np.array(theme.tab_active[:3]) * 255)
        inactive = np.round(np.array(theme.tab_inactive[:3]) * 255)
        top = self.window.height - (region.y + region.height)
        strip = rgb[top:top + region.height].astype(np.int16)

        def is_color(pixels, color):
            return (np.abs(pixels - color) <= TAB_COLOR_TOLERANCE).all(axis=-1)

        edge = region.x + region.width
        columns = range(max(region.x, edge - TAB_STRIP_SEARCH_PX), edge)
        x = max(columns, key=lambda c: int(is_color(strip[:, c], active).sum()
                                           + is_color(strip[:, c], inactive).sum()))
        on_active = is_color(strip[:, x], active)
        on_tab = on_active | is_color(strip[:, x], inactive)
        # the runs of tab pixels, from the top: [start, end) rows; tabs have gaps between
        bounds = np.flatnonzero(np.diff(np.concatenate([[0], on_tab.view(np.int8), [0]])))
        found = []
        for start, end in zip(bounds[::2], bounds[1::2]):
            if end - start >= tab_strip_width() // 2:  # a tab, not a stray pixel of its color
                y_top = region.y + region.height - 1 - int(start)
                found.append((x, y_top, y_top - int(end - start - 1),
                              bool(on_active[start:end].mean() > 0.5)))
        return found


def tab_strip_width():
    """The width of the sidebar's tab strip in pixels (UI_PANEL_CATEGORY_MARGIN_WIDTH: 20
    at a UI scale of 1)."""
    return int(round(20 * bpy.context.preferences.system.ui_scale))


def tab_center(tab):
    x, y_top, y_bottom, _ = tab
    return x, (y_top + y_bottom) // 2
