"""The operator on several objects (each into its own new object, all or nothing, a bad one set
aside by name), the targets it resolves (edge length, the default), and remesh_object from
the package itself."""
import math
import threading

import bpy
import numpy as np
import pytest

import float32

from test_addon_inprocess import (_FakeContext, _drive, _event, _fake_operator,  # noqa: F401
                                  _scene_snapshot, add_mesh_object, fake_result, requires_remesh)
from test_samples import addon  # noqa: F401  (the staged add-on, reused when registered)

STEPS_PER_OBJECT = 40  # progress calls of the stand-in remesh, 5 ms apart


@pytest.fixture
def slow_remesh(native, monkeypatch):
    """Stands in for esr_native.remesh: reports progress in STEPS_PER_OBJECT steps, honours
    cancellation, raises RemeshError for an input of exactly 5 vertices, and records calls."""
    calls = []

    def remesh(vertices, faces, *, feature_edges=None, density_weights=None, options=None,
               progress=None):
        calls.append(dict(vertices=len(vertices), options=options))
        if len(vertices) == 5:
            raise native.RemeshError("the stand-in fails on 5 vertices")
        for i in range(STEPS_PER_OBJECT):
            if progress is not None and progress("area", i / STEPS_PER_OBJECT):
                raise native.Cancelled("cancelled by the progress callback")
            threading.Event().wait(0.005)
        return fake_result(vertices, faces, native)

    monkeypatch.setattr(native, "remesh", remesh, raising=False)
    return calls


def _cubes(*names):
    """Cubes at different places, all selected, the first one active."""
    objects = []
    for i, name in enumerate(names):
        bpy.ops.mesh.primitive_cube_add(size=2.0, location=(3.0 * i, 0.0, 0.0))
        bpy.context.active_object.name = name
        objects.append(bpy.context.active_object)
    for obj in objects:
        obj.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]
    return objects


def _tetrahedron_with_a_fifth_vertex(name):
    """A closed mesh of 5 vertices (the stand-in remesh fails on it)."""
    v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.3, 0.3, -0.5)]
    f = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]
    obj = add_mesh_object(name, v[:4], f)
    obj.data.vertices.add(1)  # an isolated fifth vertex: input the core drops with a warning
    obj.data.vertices[4].co = v[4]
    return obj


# -- several objects -----------------------------------------------------------------------

def test_each_selected_object_becomes_its_own_new_object(addon, slow_remesh):
    a, b, c = _cubes("a", "b", "c")
    bpy.context.view_layer.objects.active = b
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    assert len(slow_remesh) == 3
    made = [bpy.data.objects[f"{n}_remeshed"] for n in ("a", "b", "c")]
    layer = bpy.context.view_layer
    assert set(layer.objects.selected) == set(made)
    assert layer.objects.active == bpy.data.objects["b_remeshed"]  # the active one's result
    for original, new in zip((a, b, c), made):
        float32.assert_close(new.matrix_world, original.matrix_world)


def test_a_bad_object_among_several_is_reported_by_name_and_the_others_are_remeshed(
        addon, slow_remesh):
    from explicit_remesh import operators
    _cubes("a", "b")
    dots = add_mesh_object("dots", [(0, 0, 0), (1, 0, 0)], [])  # no faces: refused by prepare
    bad = _tetrahedron_with_a_fifth_vertex("five")           # refused by the (stand-in) core
    for name in ("a", "b", "dots"):
        bpy.data.objects[name].select_set(True)
    op = _fake_operator(operators)
    assert op.execute(_FakeContext()) == {'FINISHED'}
    warnings = [text for kinds, text in op.reports if 'WARNING' in kinds]
    assert "Cannot remesh 'dots': 'dots' has no faces" in warnings
    assert any(t.startswith("Remeshing 'five' failed: the stand-in fails") for t in warnings)
    assert {"a_remeshed", "b_remeshed"} <= set(bpy.data.objects.keys())
    assert "dots_remeshed" not in bpy.data.objects and "five_remeshed" not in bpy.data.objects
    assert len(dots.data.vertices) == 2 and len(bad.data.vertices) == 5
    # from a script, with no object remeshed, it is an error
    for obj in list(bpy.context.view_layer.objects.selected):
        obj.select_set(False)
    dots.select_set(True)
    bpy.context.view_layer.objects.active = dots
    with pytest.raises(RuntimeError, match="Cannot remesh 'dots'"):
        bpy.ops.object.explicit_remesh()


def test_modal_run_shows_progress_over_all_objects(addon, slow_remesh):
    from explicit_remesh import operators
    _cubes("a", "b", "c")
    context, op = _FakeContext(), _fake_operator(operators)
    fractions, texts = [], context.workspace.texts
    try:
        assert op.invoke(context, _event('NONE')) == {'RUNNING_MODAL'}
        for _ in range(2000):
            result = op.modal(context, _event('TIMER'))
            fractions.append(op._worker.fraction)
            if result != {'RUNNING_MODAL'}:
                break
            threading.Event().wait(0.01)
    finally:
        operators.OBJECT_OT_esr_remesh._running = None
    assert result == {'FINISHED'}
    assert fractions == sorted(fractions) and fractions[-1] > 2.0 / 3.0
    assert any("'b' (2 of 3)" in t for t in texts if t), texts
    assert {"a_remeshed", "b_remeshed", "c_remeshed"} <= set(bpy.data.objects.keys())


def test_escape_during_the_second_object_leaves_nothing(addon, slow_remesh):
    from explicit_remesh import operators
    _cubes("a", "b", "c")
    before = _scene_snapshot()
    context, op = _FakeContext(), _fake_operator(operators)
    try:
        assert op.invoke(context, _event('NONE')) == {'RUNNING_MODAL'}
        for _ in range(2000):  # until the second object is under way: the first one is done
            if op._worker.index >= 1:
                break
            assert op.modal(context, _event('TIMER')) == {'RUNNING_MODAL'}
            threading.Event().wait(0.005)
        assert op._worker.index == 1
        result = _drive(op, context, events_before_timer=[_event('ESC', 'PRESS')])
    finally:
        operators.OBJECT_OT_esr_remesh._running = None
    assert result == {'CANCELLED'}
    assert len(slow_remesh) == 2  # the third never started
    assert any('WARNING' in kinds and "cancelled" in text for kinds, text in op.reports)
    assert _scene_snapshot() == before


def test_results_are_all_or_nothing_when_one_cannot_be_made(addon, slow_remesh, monkeypatch):
    from explicit_remesh import api
    _cubes("a", "b")
    before = _scene_snapshot()
    meshes_before = set(bpy.data.meshes.keys())
    real_finish = api.finish

    def finish(job, result, **kwargs):
        if job.object_name == "b":
            raise RuntimeError("cannot link the object")
        return real_finish(job, result, **kwargs)

    monkeypatch.setattr(api, "finish", finish)
    with pytest.raises(RuntimeError, match="none was added: RuntimeError: cannot link the object"):
        bpy.ops.object.explicit_remesh()
    assert _scene_snapshot() == before and set(bpy.data.meshes.keys()) == meshes_before


# -- targets -------------------------------------------------------------------------------

def test_default_target_lifts_a_low_poly_object_and_keeps_a_dense_one(addon, slow_remesh):
    from explicit_remesh import settings
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    assert slow_remesh[-1]["options"].target_vertex_count == settings.DEFAULT_MIN_VERTICES
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=5)  # 2562 vertices
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    assert slow_remesh[-1]["options"].target_vertex_count == 2562


def test_edge_length_is_in_world_units(addon, slow_remesh):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    cube = bpy.context.active_object
    cube.scale = (2.0, 2.0, 1.0)  # faces 4 x 4 (two), 4 x 2 (four): area 64
    bpy.context.view_layer.update()
    length = 0.25
    assert bpy.ops.object.explicit_remesh(target_edge_length=length) == {'FINISHED'}
    expected = 2.0 * 64.0 / (math.sqrt(3.0) * length * length)
    assert slow_remesh[-1]["options"].target_vertex_count == round(expected)


@requires_remesh
def test_an_edge_length_target_gives_edges_of_that_length(addon):
    """On a closed smooth surface the result's mean edge is the length asked for, in world
    units (the sphere is scaled by 3). The UV sphere's UV seam is not kept here: as a constraint
    curve it lengthens the mean edge by 2-3 % (0.309 in Blender 3.4), which is the seam's cost,
    not the target's."""
    from explicit_remesh import conversion
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0)
    sphere = bpy.context.active_object
    sphere.scale = (3.0, 3.0, 3.0)
    bpy.context.view_layer.update()
    assert bpy.ops.object.explicit_remesh(target_edge_length=0.3, keep_borders=False) == {'FINISHED'}
    new = bpy.context.view_layer.objects.active
    v = conversion.read_positions(new.data) * 3.0
    edges = conversion.read_edges(new.data)
    mean = float(np.linalg.norm(v[edges[:, 0]] - v[edges[:, 1]], axis=1).mean())
    assert mean == pytest.approx(0.3, rel=0.03), mean  # measured 0.302 over 1444 vertices


@requires_remesh
def test_a_count_reached_by_relaxing_the_fidelity_test_is_reported_as_a_warning(addon):
    """A thin torus (tube a tenth of its ring) at 100 vertices stalls under the paper's
    fidelity thresholds; the core relaxes them to reach the count (docs/DESIGN.md#stalled-decimation)
    and the operator says so in the Info, beside its result."""
    from explicit_remesh import operators
    n, m = 96, 12
    u, w = np.meshgrid(2 * np.pi * np.arange(n) / n, 2 * np.pi * np.arange(m) / m, indexing="ij")
    vertices = np.column_stack([((1 + 0.1 * np.cos(w)) * np.cos(u)).ravel(),
                                ((1 + 0.1 * np.cos(w)) * np.sin(u)).ravel(), (0.1 * np.sin(w)).ravel()])
    quads = [(i * m + j, (i + 1) % n * m + j, (i + 1) % n * m + (j + 1) % m, i * m + (j + 1) % m)
             for i in range(n) for j in range(m)]
    add_mesh_object("thin_torus", vertices, quads)
    op = _fake_operator(operators, target_mode='COUNT', target_vertices=100, keep_borders=False)
    assert op.execute(_FakeContext()) == {'FINISHED'}
    warnings = [text for kinds, text in op.reports if 'WARNING' in kinds]
    assert len(warnings) == 1, op.reports
    assert warnings[0].startswith("'thin_torus': the vertex count was reached only by relaxing "
                                  "the surface-fidelity test from 54/72 deg to "), warnings
    assert abs(len(bpy.data.objects["thin_torus_remeshed"].data.vertices) - 100) <= 1


# -- remesh_object from the package --------------------------------------------------------

def test_remesh_object_is_importable_from_the_package(addon, slow_remesh):
    import explicit_remesh
    from explicit_remesh import api, remesh_object
    assert remesh_object is api.remesh_object is explicit_remesh.remesh_object
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    bpy.context.active_object.name = "box"
    new = explicit_remesh.remesh_object(bpy.context.active_object, target_vertices=123,
                                        feature_angle=math.radians(40))
    assert new.name == "box_remeshed"
    options = slow_remesh[-1]["options"]
    assert options.target_vertex_count == 123
    assert options.feature_angle_rad == pytest.approx(math.radians(40))
    with pytest.raises(AttributeError, match="no attribute 'remesh_objects'"):
        explicit_remesh.remesh_objects
