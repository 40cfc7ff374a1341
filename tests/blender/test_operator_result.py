"""What a run leaves in the scene: the result selected and active beside its original, the
original hidden (Hide Original, on by default) and still there, and undo bringing both back
as they were. A failed or cancelled run hides nothing (test_addon_inprocess.py and
test_operator_objects.py compare the scene, hidden states included, before and after)."""
import bpy
import pytest

from test_addon_inprocess import _scene_snapshot, active_cube, fake_remesh  # noqa: F401
from test_operator_objects import _cubes, slow_remesh  # noqa: F401
from test_samples import addon  # noqa: F401  (the staged add-on, reused when registered)


def _layer():
    return bpy.context.view_layer


def test_the_original_is_hidden_and_the_result_selected_and_active(addon, fake_remesh):
    cube = active_cube()
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    result = bpy.data.objects[f"{cube.name}_remeshed"]
    assert _layer().objects.active == result and list(_layer().objects.selected) == [result]
    assert cube.hide_get() and not result.hide_get()
    assert cube.name in _layer().objects  # hidden, not deleted: the outliner lists it
    assert not cube.hide_viewport and not cube.hide_select  # its eye shows it again


def test_hide_original_off_keeps_the_original_shown(addon, fake_remesh):
    cube = active_cube()
    assert bpy.ops.object.explicit_remesh(hide_original=False) == {'FINISHED'}
    assert not cube.hide_get()
    bpy.context.scene.esr_settings.hide_original = False  # the sidebar's setting
    cube.select_set(True)
    _layer().objects.active = cube
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    assert not cube.hide_get()


def test_every_original_of_several_is_hidden(addon, slow_remesh):
    originals = _cubes("a", "b", "c")
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    assert all(o.hide_get() for o in originals)
    assert sorted(o.name for o in _layer().objects.selected) == \
        ["a_remeshed", "b_remeshed", "c_remeshed"]


def test_remesh_object_hides_its_original_unless_asked_not_to(addon, fake_remesh):
    import explicit_remesh
    cube = active_cube()
    explicit_remesh.remesh_object(cube, target_vertices=100)
    assert cube.hide_get()
    cube.hide_set(False)
    explicit_remesh.remesh_object(cube, target_vertices=100, hide_original=False)
    assert not cube.hide_get()


def test_undo_brings_the_original_back_and_removes_the_result(addon, fake_remesh):
    """A background Blender pushes no undo step for an operator called from Python; the test
    pushes the steps the window pushes (test_window.py presses Ctrl+Z in a real one)."""
    name = active_cube().name
    bpy.ops.ed.undo_push(message="before the remesh")
    before = _scene_snapshot()
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    bpy.ops.ed.undo_push(message="Explicit Remesh")
    assert _scene_snapshot() != before
    bpy.ops.ed.undo()
    assert _scene_snapshot() == before  # the result gone, the original shown again
    cube = bpy.data.objects[name]  # undo reloads the data: the old reference is stale
    assert _layer().objects.active == cube and list(_layer().objects.selected) == [cube]
    bpy.ops.ed.redo()
    assert bpy.data.objects[name].hide_get() and f"{name}_remeshed" in bpy.data.objects


@pytest.mark.parametrize("hide", [True, False])
def test_the_setting_is_on_by_default_and_in_the_redo_panel(addon, hide):
    from explicit_remesh import properties
    assert properties.BY_KEYWORD["hide_original"]["default"] is True
    assert bpy.context.scene.esr_settings.hide_original is True
    rna = bpy.ops.object.explicit_remesh.get_rna_type().properties["hide_original"]
    assert rna.name == "Hide Original" and rna.default is True
    bpy.context.scene.esr_settings.hide_original = hide
    assert properties.sidebar_settings(bpy.context.scene)["hide_original"] is hide
