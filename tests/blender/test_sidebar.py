"""The sidebar beyond the settings: a density group searched only in the object that keeps it
(never a red field because the result became active), each object's own group, the vertex
count the settings give before a run, and the toggle that shows the irregular vertices."""
import math

import bpy
import pytest

from test_addon_inprocess import (_FakeLayout, _fake_operator, active_cube,  # noqa: F401
                                  fake_remesh)
from test_samples import addon  # noqa: F401  (the staged add-on, reused when registered)


class _Layout(_FakeLayout):
    """Records labels, operators and every prop_search: (data, keyword, search_data,
    search_property)."""

    def __init__(self, labels=None, searches=None, props=None):
        super().__init__(labels)
        self.searches = [] if searches is None else searches
        self.props = [] if props is None else props

    def _child(self, **kwargs):
        return _Layout(self.labels, self.searches, self.props)

    column = row = box = _child

    def prop(self, data, keyword, **kwargs):
        getattr(data, keyword)
        self.props.append((data, keyword))

    def prop_search(self, data, keyword, search_data, search_property, **kwargs):
        self.searches.append((data, keyword, search_data, search_property))

    def operator(self, idname, **kwargs):
        self.labels.append(f"<operator {idname}>")


def _sidebar(obj):
    from explicit_remesh import panels
    layout = _Layout()
    panels.draw_sidebar(layout, bpy.context, obj)
    return layout


def _red_fields(layout):
    """The searched fields Blender shows red: a name not found where it is searched."""
    return [(keyword, getattr(data, keyword)) for data, keyword, search_data, collection
            in layout.searches
            if getattr(data, keyword) and getattr(data, keyword) not in getattr(search_data,
                                                                               collection)]


def _cube_with_group(name="density"):
    cube = active_cube()
    group = cube.vertex_groups.new(name=name)
    group.add([0, 1, 2, 3], 1.0, 'REPLACE')
    cube.esr_settings.density_group = name
    return cube


# -- the density group follows its object ---------------------------------------------------

def test_density_group_is_searched_in_the_object_that_keeps_it(addon, fake_remesh):
    cube = _cube_with_group()
    layout = _sidebar(cube)
    assert [(d, k, s, c) for d, k, s, c in layout.searches] == \
        [(cube.esr_settings, "density_group", cube, "vertex_groups")]
    assert _red_fields(layout) == []
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    result = bpy.context.view_layer.objects.active
    assert result.name == f"{cube.name}_remeshed"
    layout = _sidebar(result)  # the result active: its own (empty) group, not the cube's
    assert [(d, s) for d, _, s, _ in layout.searches] == [(result.esr_settings, result)]
    assert _red_fields(layout) == [] and result.esr_settings.density_group == ""
    assert cube.esr_settings.density_group == "density"  # kept for the cube


def test_a_group_the_object_lost_shows_red(addon):
    """The check above can fail: a group renamed away is a red field."""
    cube = _cube_with_group()
    cube.vertex_groups["density"].name = "renamed"
    assert _red_fields(_sidebar(cube)) == [("density_group", "density")]


def test_redo_panel_types_the_density_group(addon):
    from explicit_remesh import operators
    active_cube()
    op = _fake_operator(operators, density_group="density")
    op.layout = _Layout()
    op.draw(bpy.context)
    assert op.layout.searches == []  # the active object is the result: nothing to search in
    assert (op, "density_group") in op.layout.props
    op = _fake_operator(operators)  # objects with different groups: each used its own
    op.layout = _Layout()
    op.draw(bpy.context)
    assert "Density Group: each object's own" in op.layout.labels
    assert (op, "density_group") not in op.layout.props


def test_each_object_uses_its_own_density_group(addon, fake_remesh):
    from explicit_remesh import operators
    a = _cube_with_group("head")
    a.name = "a"
    b = _cube_with_group("tail")
    b.name = "b"
    b.location.x = 3.0
    a.select_set(True)
    op = _fake_operator(operators)
    context = type("Context", (), {"__getattr__": lambda self, n: getattr(bpy.context, n)})()
    assert op.execute(context) == {'FINISHED'}
    assert len(fake_remesh) == 2 and all(c["density_weights"] is not None for c in fake_remesh)
    assert "density_group" not in op.properties.assigned  # each its own, again on redo
    # all alike: the operator keeps it (the redo panel shows it)
    b.vertex_groups["tail"].name = "head"
    b.esr_settings.density_group = "head"
    for obj in list(bpy.context.view_layer.objects.selected):
        obj.select_set(False)
    for obj in (a, b):
        obj.hide_set(False)
        obj.select_set(True)
    op = _fake_operator(operators)
    assert op.execute(context) == {'FINISHED'}
    assert op.density_group == "head" and "density_group" in op.properties.assigned


def test_a_density_group_passed_applies_to_every_object(addon, fake_remesh):
    a = _cube_with_group("head")
    a.esr_settings.density_group = ""
    with pytest.raises(RuntimeError, match="has no vertex group 'tail'"):
        bpy.ops.object.explicit_remesh(density_group="tail")
    assert bpy.ops.object.explicit_remesh(density_group="head") == {'FINISHED'}
    assert fake_remesh[-1]["density_weights"] is not None


# -- the vertex count before a run ----------------------------------------------------------

@pytest.mark.parametrize("mode, value", [('RATIO', 0.5), ('RATIO', 400.0), ('COUNT', 1234),
                                         ('COUNT', 0), ('EDGE_LENGTH', 0.05)])
def test_expected_count_is_the_operators_target(addon, fake_remesh, mode, value):
    from explicit_remesh import preview, properties, settings as spec
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    sphere = bpy.context.active_object
    sphere.scale = (2.0, 1.0, 3.0)  # the edge length counts in world units
    bpy.context.view_layer.update()
    settings = bpy.context.scene.esr_settings
    settings.target_mode = mode
    setattr(settings, spec.TARGET_VALUE[mode], value)
    measure = preview.measure(sphere, bpy.context.evaluated_depsgraph_get(), True)
    expected = preview.expected_vertex_count(properties.sidebar_settings(bpy.context.scene,
                                                                         sphere), measure)
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    target = fake_remesh[-1]["options"].target_vertex_count
    assert expected == (target if target > 0 else measure.vertex_count)


def test_sidebar_shows_the_input_and_the_expected_count(addon):
    cube = active_cube()  # 8 vertices: the default target lifts it to 2000
    assert "Input: 8 vertices" in _sidebar(cube).labels
    assert "Result: about 2,000" in _sidebar(cube).labels
    bpy.context.scene.esr_settings.target_mode = 'COUNT'
    bpy.context.scene.esr_settings.target_vertices = 12345
    assert "Result: about 12,345" in _sidebar(cube).labels


def test_expected_count_follows_the_mesh_and_its_modifiers(addon):
    from explicit_remesh import preview
    cube = active_cube()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    assert preview.measure(cube, depsgraph, True).vertex_count == 8
    modifier = cube.modifiers.new("subdivision", 'SUBSURF')
    modifier.levels = 1
    depsgraph = bpy.context.evaluated_depsgraph_get()  # the update clears what was kept
    assert preview.measure(cube, depsgraph, True).vertex_count == 26
    assert preview.measure(cube, depsgraph, False).vertex_count == 8  # Apply Modifiers off
    cube.scale = (2.0, 2.0, 2.0)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    assert preview.measure(cube, depsgraph, False).area == pytest.approx(96.0, rel=1e-6)


def test_expected_count_is_not_measured_again_for_a_redraw(addon, monkeypatch):
    from explicit_remesh import preview
    cube = active_cube()
    calls = []
    real = preview._measure_now
    monkeypatch.setattr(preview, "_measure_now", lambda *a: calls.append(a) or real(*a))
    for _ in range(5):
        _sidebar(cube)
    assert len(calls) == 1


# -- the irregular vertices -----------------------------------------------------------------

def _a_3d_view():
    for screen in bpy.data.screens:
        for area in screen.areas:
            if area.type == 'VIEW_3D':
                return area.spaces.active
    raise AssertionError("the startup file has no 3D view")


@pytest.mark.parametrize("kind, color", [('SOLID', 'MATERIAL'), ('SOLID', 'RANDOM'),
                                         ('MATERIAL', 'OBJECT'), ('WIREFRAME', 'SINGLE')])
def test_toggle_colors_solid_shading_by_attribute_and_goes_back(addon, kind, color):
    from explicit_remesh import viewport
    space = _a_3d_view()
    space.shading.type = 'SOLID'
    space.shading.color_type = color
    space.shading.type = kind
    assert viewport.toggle(space) is True
    assert (space.shading.type, space.shading.color_type) == ('SOLID', 'VERTEX')
    assert viewport.toggle(space) is False
    assert (space.shading.type, space.shading.color_type) == (kind, color)


def test_toggle_is_drawn_with_a_results_quality(addon, fake_remesh):
    from explicit_remesh import conversion
    cube = active_cube()
    assert not any("esr_show_irregular" in label for label in _sidebar(cube).labels)
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    result = bpy.context.view_layer.objects.active
    assert conversion.VALENCE_ATTRIBUTE in result.data.color_attributes
    labels = _sidebar(result).labels
    assert "<operator view3d.esr_show_irregular>" in labels
    assert any(label.startswith("Min angle: ") for label in labels)
