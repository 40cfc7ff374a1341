"""The settings as Blender properties: one definition, the core's ranges, the operator's own
properties from scripts, invoke() and the redo path, and the layout of the panels.

The core's options are defined in native/esr/core/options.h (RemeshOptions.field_info()), the
add-on's own in addon/settings.py; the scene's and the operator's properties are both made
from them.
"""
import math

import bpy
import numpy as np
import pytest

from test_addon_inprocess import (_FakeContext, _FakeLayout, _fake_operator,  # noqa: F401
                                  _open_sample, _scene_snapshot, active_cube, fake_remesh,
                                  requires_remesh)
from test_samples import addon  # noqa: F401  (the staged add-on, reused when registered)

FLOAT32_RTOL = 1e-6
INT32_MAX = 2**31 - 1
# A keyword call and Blender's redo give a result within this fraction of their target.
REDO_COUNT_TOLERANCE = 0.02


def _scene_rna():
    from explicit_remesh import properties
    return properties.ESR_PG_settings.bl_rna.properties


def _operator_rna():
    return bpy.ops.object.explicit_remesh.get_rna_type().properties


def _int32(x):
    return min(max(x, -INT32_MAX - 1), INT32_MAX)


# -- one definition, the core's ranges -------------------------------------------------------

def test_scene_properties_have_the_cores_ranges(addon, native):
    """The sidebar's limits are the core's (float32 rounding inward, ints clipped to Blender's
    32 bits): a value the sidebar can hold is one the core accepts."""
    rna = _scene_rna()
    checked = 0
    for info in native.RemeshOptions.field_info():
        prop = rna[info["keyword"]]
        assert prop.name == info["label"] and prop.description == info["description"]
        if info["type"] == "bool":
            continue
        for ours, core in (("hard_min", "min"), ("hard_max", "max"),
                           ("soft_min", "soft_min"), ("soft_max", "soft_max")):
            expected = _int32(info[core]) if info["type"] == "int" else info[core]
            assert getattr(prop, ours) == pytest.approx(expected, rel=FLOAT32_RTOL), \
                (info["keyword"], ours)
        checked += 1
    assert checked == len(native.RemeshOptions.field_info()) - 2  # all but the two bools


def test_every_scene_property_at_either_end_is_accepted_by_the_core(addon, native):
    from explicit_remesh import properties
    settings = bpy.context.scene.esr_settings
    rna = _scene_rna()
    for info in native.RemeshOptions.field_info():
        if info["type"] == "bool":
            continue
        keyword = info["keyword"]
        for end in ("hard_min", "hard_max"):
            setattr(settings, keyword, getattr(rna[keyword], end))
            properties.options_from_settings(properties.settings_from(settings), 1000)
        setattr(settings, keyword, info["default"])


def test_operator_properties_are_the_settings_with_the_ranges_as_sliders(addon, native):
    """The redo panel and scripts see every setting; the range bounds the slider and the check
    in execute(), not the value itself (Blender would clamp it silently)."""
    from explicit_remesh import properties
    rna, scene = _operator_rna(), _scene_rna()
    names = [p.identifier for p in rna if p.identifier != "rna_type"]
    assert names == list(properties.KEYWORDS)
    for keyword in properties.KEYWORDS:
        prop = rna[keyword]
        assert prop.is_skip_save, keyword
        assert prop.name == scene[keyword].name
        if prop.type in ('INT', 'FLOAT'):
            assert prop.default == pytest.approx(scene[keyword].default, rel=FLOAT32_RTOL)
            assert prop.soft_min == pytest.approx(scene[keyword].soft_min, rel=FLOAT32_RTOL)
            assert prop.soft_max == pytest.approx(scene[keyword].soft_max, rel=FLOAT32_RTOL)
            type_max = INT32_MAX if prop.type == 'INT' else float(np.finfo(np.float32).max)
            assert prop.hard_max == pytest.approx(type_max, rel=FLOAT32_RTOL), keyword
            assert prop.hard_min == pytest.approx(-type_max, rel=FLOAT32_RTOL, abs=1), keyword
        else:
            assert prop.default == scene[keyword].default, keyword
    assert rna["feature_angle"].subtype == 'ANGLE'
    assert rna["target_edge_length"].subtype == 'DISTANCE'


# -- keywords from scripts --------------------------------------------------------------------

def test_keywords_passed_are_used_and_the_others_come_from_the_sidebar(addon, fake_remesh):
    obj = active_cube()
    sidebar = bpy.context.scene.esr_settings
    sidebar.target_mode = 'COUNT'
    sidebar.target_vertices = 100
    sidebar.area_steps = 3
    assert bpy.ops.object.explicit_remesh(feature_angle=0.5, angle_iterations=9) == {'FINISHED'}
    options = fake_remesh[-1]["options"]
    assert options.feature_angle_rad == pytest.approx(0.5, rel=FLOAT32_RTOL)
    assert options.angle_iterations == 9
    assert (options.area_steps, options.target_vertex_count) == (3, 100)  # the sidebar's
    assert sidebar.feature_angle == pytest.approx(math.radians(60.0), rel=FLOAT32_RTOL)
    assert obj.name + "_remeshed" in bpy.data.objects


@pytest.mark.parametrize("given, expected_count", [
    ({"target_vertices": 300}, 300),
    ({"target_ratio": 25.0}, "min_vertices"),  # 200, lifted to the floor of Min Vertices
    ({"target_ratio": 2.0, "min_vertices": 0}, 16),
    ({"target_edge_length": 0.5}, round(24.0 / (math.sqrt(3.0) / 2.0 * 0.25))),
])
def test_a_target_value_passed_alone_chooses_its_mode(addon, fake_remesh, given, expected_count):
    from explicit_remesh import settings as spec
    if expected_count == "min_vertices":
        expected_count = spec.DEFAULT_MIN_VERTICES
    active_cube()  # size 2: 8 vertices, area 24
    bpy.context.scene.esr_settings.target_mode = 'COUNT'
    bpy.context.scene.esr_settings.target_vertices = 77
    assert bpy.ops.object.explicit_remesh(**given) == {'FINISHED'}
    assert fake_remesh[-1]["options"].target_vertex_count == expected_count


def test_two_target_values_without_a_mode_are_refused(addon, fake_remesh):
    active_cube()
    before = _scene_snapshot()
    with pytest.raises(RuntimeError, match="target_ratio, target_vertices each give the target"):
        bpy.ops.object.explicit_remesh(target_vertices=300, target_ratio=2.0)
    assert bpy.ops.object.explicit_remesh(target_vertices=300, target_ratio=2.0,
                                          target_mode='COUNT') == {'FINISHED'}
    assert fake_remesh[-1]["options"].target_vertex_count == 300
    assert len(_scene_snapshot()) == len(before) + 1


def test_degrees_where_radians_belong_are_refused_not_clamped(addon, fake_remesh):
    active_cube()
    before = _scene_snapshot()
    with pytest.raises(RuntimeError, match=r"feature_angle must be in \[1°, 180°\], got 3437\.75°"
                                           r" \(60 radians: .*math\.radians\(60\)\)"):
        bpy.ops.object.explicit_remesh(feature_angle=60)
    with pytest.raises(RuntimeError, match=r"area_steps must be in \[1, 1000\], got 0"):
        bpy.ops.object.explicit_remesh(area_steps=0)
    with pytest.raises(RuntimeError, match=r"density_strength must be in \[0, 1\], got 2"):
        bpy.ops.object.explicit_remesh(density_strength=2.0)
    assert _scene_snapshot() == before and fake_remesh == []
    # a bound itself, as float32 holds it, is accepted
    assert bpy.ops.object.explicit_remesh(feature_angle=math.pi) == {'FINISHED'}
    assert fake_remesh[-1]["options"].feature_angle_rad == pytest.approx(math.pi)


# -- invoke() and the redo path ---------------------------------------------------------------

def test_invoke_fills_what_the_caller_did_not_pass_from_the_sidebar(addon, fake_remesh):
    from explicit_remesh import operators, properties
    active_cube()
    sidebar = bpy.context.scene.esr_settings
    sidebar.feature_angle = 0.7
    sidebar.density_contrast = 1.25
    sidebar.target_mode = 'RATIO'
    op = _fake_operator(operators, target_vertices=42, density_contrast=0.5)
    context = _FakeContext()
    context.window = None  # as in `blender -b`: invoke() runs execute() at once
    assert op.invoke(context, None) == {'FINISHED'}
    assert (op.target_mode, op.target_vertices) == ('COUNT', 42)  # passed alone: its mode
    assert op.density_contrast == 0.5                              # passed: kept
    assert op.feature_angle == pytest.approx(0.7, rel=FLOAT32_RTOL)  # from the sidebar
    assert set(properties.KEYWORDS) <= op.properties.assigned    # all filled, for redo
    assert fake_remesh[-1]["options"].target_vertex_count == 42


@requires_remesh
def test_redo_with_a_changed_target_runs_with_the_operators_own_settings(addon, api):
    """What Blender's redo (F9) does: undo, then execute() again on the same operator with its
    properties, one of them changed. A background Blender has no redo panel, so the test
    removes the result (the undo) and calls execute() by hand; meanwhile the sidebar's
    settings change, which redo must not see."""
    from explicit_remesh import conversion, operators
    _open_sample("cow")
    cow = bpy.data.objects["cow"]
    cow.select_set(True)
    bpy.context.view_layer.objects.active = cow
    op = _fake_operator(operators, target_vertices=1500, density_group="density")
    assert op.execute(_FakeContext()) == {'FINISHED'}
    first = bpy.data.objects["cow_remeshed"]
    assert abs(len(first.data.vertices) - 1500) <= REDO_COUNT_TOLERANCE * 1500

    bpy.context.scene.esr_settings.target_vertices = 777    # the sidebar changes...
    bpy.context.scene.esr_settings.density_group = ""
    mesh = first.data                                         # ...the result is undone...
    bpy.data.objects.remove(first)
    bpy.data.meshes.remove(mesh)
    cow.select_set(True)
    bpy.context.view_layer.objects.active = cow
    op.target_vertices = 2500                                 # ...and the redo panel edited
    assert op.execute(_FakeContext()) == {'FINISHED'}
    again = bpy.data.objects["cow_remeshed"]
    assert abs(len(again.data.vertices) - 2500) <= REDO_COUNT_TOLERANCE * 2500
    direct = api.remesh_object(cow, target_vertices=2500, density_group="density")
    assert np.array_equal(conversion.read_positions(again.data),
                          conversion.read_positions(direct.data))


@requires_remesh
def test_bpy_ops_with_keywords_remeshes_the_cow_with_its_density_group(addon):
    _open_sample("cow")
    cow = bpy.data.objects["cow"]
    bpy.context.view_layer.objects.active = cow
    cow.select_set(True)
    assert bpy.ops.object.explicit_remesh(target_vertices=5000, density_group="density",
                                          feature_angle=math.radians(60)) == {'FINISHED'}
    new = bpy.context.view_layer.objects.active
    assert new.name == "cow_remeshed"
    assert abs(len(new.data.vertices) - 5000) <= REDO_COUNT_TOLERANCE * 5000


# -- the panels and the redo panel ----------------------------------------------------------

class _RecordingLayout(_FakeLayout):
    """Records the properties drawn and the labels."""

    def __init__(self, labels=None, drawn=None):
        super().__init__(labels)
        self.drawn = [] if drawn is None else drawn

    def _child(self, **kwargs):
        return _RecordingLayout(self.labels, self.drawn)

    column = row = box = _child

    def prop(self, data, keyword, **kwargs):
        getattr(data, keyword)  # a property of `data`
        self.drawn.append(keyword)

    def prop_search(self, data, keyword, *args, **kwargs):
        self.prop(data, keyword)


def test_panels_draw_every_setting_once_for_each_target_mode(addon):
    from explicit_remesh import panels, properties, settings as spec
    obj = active_cube()
    sidebar = bpy.context.scene.esr_settings
    for mode, value in spec.TARGET_VALUE.items():
        sidebar.target_mode = mode
        basic, advanced = _RecordingLayout(), _RecordingLayout()
        panels.draw_basic(basic, sidebar, obj)
        panels.draw_advanced(advanced, sidebar)
        drawn = basic.drawn + advanced.drawn
        hidden = set(spec.TARGET_VALUE.values()) - {value}
        if mode != 'RATIO':
            hidden.add("min_vertices")
        assert sorted(drawn) == sorted(set(properties.KEYWORDS) - hidden), mode
        assert set(advanced.drawn) == {s["keyword"] for s in properties.SETTINGS
                                       if s["level"] == "advanced"}


def test_redo_panel_draws_the_settings_and_the_advanced_ones(addon):
    from explicit_remesh import operators, properties
    active_cube()
    op = _fake_operator(operators, target_mode='COUNT')
    layout = _RecordingLayout()
    op.layout = layout
    op.draw(bpy.context)
    assert "Advanced" in layout.labels
    assert set(layout.drawn) == set(properties.KEYWORDS) - {"target_ratio", "min_vertices",
                                                            "target_edge_length"}
