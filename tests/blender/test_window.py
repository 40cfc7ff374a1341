"""The add-on in Blender's window, used as a newcomer would, with real clicks and keys:
window_session.py does it inside a Blender with a window on a virtual X server (Xvfb, Mesa's
software OpenGL), this module starts them and asserts on what the session saw.

The zip is installed as in test_addon_package.py, in a fresh profile. For each sample: it
opens with its object selected, active and framed, on the Remesh tab; clicking another tab
and the Remesh tab again hides and shows the panel's button; the button remeshes (a modal
run), the original is hidden, not deleted, the result selected and active, no error is
reported; the irregular-vertices toggle switches the viewport's shading and back; Ctrl+Z
brings the scene back as it was, Ctrl+Shift+Z the result again. Esc during a long run cancels
it and leaves the scene as it was.

Only the Blender programs have a window (Debian 12's 3.4, Debian 13's 4.3); PyPI's bpy module
has none, and skips this module. ESR_WINDOW_PICTURES=DIR makes the session write the README's
screenshots into DIR. How the session knows its input was handled: docs/DESIGN.md#the-window-test.
"""
import json
import os
import pathlib

import pytest

import blender_process

if blender_process.IS_MODULE:
    pytest.skip("the bpy module has no window", allow_module_level=True)

from test_addon_package import install_with_command_line, profile_env, zip_path  # noqa: E402,F401
from x_server import XServer  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
SAMPLES = {"cow": "cow", "fandisk": "fandisk", "open_mushroom": "mushroom"}
SESSION_TIMEOUT_S = 1500  # the whole session: a Blender start, three samples, a long run
REMESH_COMMAND = "bpy.ops.object.explicit_remesh("
# Framed: the object's bounding box spans at least this fraction of the visible 3D view's
# height or width (a view that frames it fills about 0.5-0.8; the factory view left the cow
# at 0.03).
FRAMED_MIN = 0.3
# The default target is the input's count (Ratio 1, at least 2000 vertices; every sample has
# more): the operator reaches it within this ratio (tests/blender/test_samples.py).
COUNT_TOLERANCE_RATIO = 0.02
ERROR_STARTS = ("Cannot remesh", "Remeshing '", "Adding the remeshed objects failed",
                "Traceback", "Error")


@pytest.fixture(scope="module")
def session(zip_path, tmp_path_factory):  # noqa: F811  (the fixture imported above)
    """Runs window_session.py in this Blender's program, with a window on a fresh Xvfb;
    returns its report and Blender's output."""
    root = tmp_path_factory.mktemp("window")
    env = profile_env(root)
    install_here = not blender_process.HAS_EXTENSIONS
    if not install_here:  # 4.2+: the command line, as the README says
        install_with_command_line(zip_path, env)
    report_path = root / "report.json"
    args = [report_path, "--zip", zip_path] + (["--install"] if install_here else [])
    if os.environ.get("ESR_WINDOW_PICTURES"):
        args += ["--pictures", pathlib.Path(os.environ["ESR_WINDOW_PICTURES"]).resolve()]
    command = blender_process.window_command(HERE / "window_session.py", args,
                                             user_preferences=not install_here)
    with XServer() as display:
        proc = blender_process.run(command, dict(env, DISPLAY=display),
                                   timeout=SESSION_TIMEOUT_S)
    assert report_path.exists(), f"the session wrote no report (exit {proc.returncode}):\n" \
                                 f"{proc.stdout[-6000:]}"
    report = json.loads(report_path.read_text())
    assert "error" not in report, report["error"] + proc.stdout[-6000:]
    return report, proc.stdout


def _note(session, sample):
    note = session[0]["samples"][sample]
    assert "error" not in note, note["error"]  # what stopped the session on this sample
    return note


def _ran(note):
    """The note of a sample the session got to remesh (it stops where nothing is to click)."""
    assert "after_run" in note, ("no run: sidebar shown " + str(note.get("sidebar_shown"))
                                 + ", button at " + str(note.get("button_at_open")))
    return note


def _errors(reports):
    return [line for line in reports if line.startswith(ERROR_STARTS)]


@pytest.mark.parametrize("sample", SAMPLES)
def test_sample_opens_with_its_object_selected_active_and_framed(session, sample):
    note, name = _note(session, sample), SAMPLES[sample]
    assert note["at_open"]["active"] == name and note["at_open"]["selected"] == [name]
    framed = note["framed"]
    assert framed["inside"], framed
    assert max(framed["height"], framed["width"]) >= FRAMED_MIN, framed


@pytest.mark.parametrize("sample", SAMPLES)
def test_sample_opens_on_the_remesh_tab_and_the_tabs_switch_the_panel(session, sample):
    note = _note(session, sample)
    assert note["sidebar_shown"]
    if note["category"] is not None:  # Blender 4.1+ names the open tab
        assert note["category"] == "Remesh"
    assert sum(1 for tab in note["tabs"] if tab[3]) == 1, note["tabs"]
    assert note["button_at_open"] is not None, "no Explicit Remesh button in the open tab"
    assert not note["button_on_other_tab"].startswith(REMESH_COMMAND)
    assert note["button_on_remesh_tab"].startswith(REMESH_COMMAND)


@pytest.mark.parametrize("sample", SAMPLES)
def test_the_button_remeshes_and_hides_the_original(session, sample):
    note, name = _ran(_note(session, sample)), SAMPLES[sample]
    result = f"{name}_remeshed"
    before, after = note["before_run"], note["after_run"]
    assert after["objects"] == sorted(before["objects"] + [[result, result]])
    assert after["active"] == result and after["selected"] == [result]
    assert after["hidden"] == [name]  # hidden, not deleted: still in the view layer
    count = note["input_vertices"]
    assert abs(note["result_vertices"] - count) <= COUNT_TOLERANCE_RATIO * count, note
    assert _errors(note["reports"]) == [], note["reports"]
    assert any(line.startswith(f"Remeshed '{name}' into '{result}'") for line in note["reports"])


@pytest.mark.parametrize("sample", SAMPLES)
def test_undo_brings_the_scene_back_and_redo_the_result(session, sample):
    note = _ran(_note(session, sample))
    assert note["after_undo"] == note["before_run"]
    assert note["after_redo"] == note["after_run"]
    assert _errors(note["reports_after_undo"]) == []


@pytest.mark.parametrize("sample", SAMPLES)
def test_irregular_vertices_toggle_colors_the_view_by_attribute_and_back(session, sample):
    note = _ran(_note(session, sample))
    assert note["toggle_found"]
    assert note["shading_shown"] == ['SOLID', 'VERTEX']  # Color: Attribute
    assert note["shading_back"] == note["shading_before"]


def test_escape_cancels_a_long_run_and_changes_nothing(session):
    note = session[0]["cancel"]
    assert "error" not in note, note["error"]
    assert note["sidebar_shown"] and note["button"] is not None
    assert note["running_at_escape"]
    assert note["after"] == note["before"]
    assert any("was cancelled" in line for line in note["reports"]), note["reports"]
    assert [line for line in _errors(note["reports"]) if "cancelled" not in line] == []


def test_the_window_is_drawn_by_mesas_software_opengl(session):
    """What CI has: no GPU, Xvfb and Mesa's llvmpipe."""
    vendor, renderer, version = session[0]["opengl"]
    assert "llvmpipe" in renderer, (vendor, renderer, version)


def test_blender_printed_no_python_error(session):
    output = session[1]
    assert "Traceback (most recent call last)" not in output, output[-6000:]
