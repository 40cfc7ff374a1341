"""The add-on inside this Blender process: properties, conversion, operator, panel, samples.

The add-on source (addon/) is copied into a temporary package `explicit_remesh` whose
`esr_native` is the module of the `native` fixture (build/python): one process cannot load
two esr_native builds, since pybind11 registers the C++ types once. The installed zip, with
its own module and libOpenMeshCore, is tested in a separate Blender (test_addon_package.py).

Tests marked `requires_remesh` skip only while esr_native has no remesh(); the others use a
stand-in for it where they need one (`fake_remesh`).
"""
import importlib.machinery
import importlib.util
import math
import os
import pathlib
import shutil
import sys
import threading

import bpy
import numpy as np
import pytest

import float32

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))
SAMPLES = ROOT / "blend_samples"
PACKAGE = "explicit_remesh"
OPERATOR = "OBJECT_OT_explicit_remesh"  # RNA name of bl_idname object.explicit_remesh

sys.path.insert(0, str(BUILD / "python"))
import esr_native  # noqa: E402  (the same module object the `native` fixture returns)

requires_remesh = pytest.mark.skipif(not hasattr(esr_native, "remesh"),
                                     reason="esr_native.remesh() is not built yet")

FLOAT32_RTOL = 1e-6  # FloatProperty stores float32: defaults agree to float32 precision
CANCEL_WITHIN_S = 1.0  # the spec: Cancelled "within a fraction of a second" after the request


def _stage(tmp_root, name):
    target = tmp_root / name
    shutil.copytree(ROOT / "addon", target, ignore=shutil.ignore_patterns("__pycache__"))
    return target


def _forget(name):
    for key in [k for k in sys.modules if k == name or k.startswith(name + ".")]:
        del sys.modules[key]


@pytest.fixture(scope="session")
def addon(native, tmp_path_factory):
    """The add-on package, registered for the whole session."""
    root = tmp_path_factory.mktemp("addon_src")
    _stage(root, PACKAGE)
    sys.modules[f"{PACKAGE}.esr_native"] = native
    sys.path.insert(0, str(root))
    import explicit_remesh
    explicit_remesh.register()
    yield explicit_remesh
    explicit_remesh.unregister()
    sys.path.remove(str(root))
    _forget(PACKAGE)


def identity_map(vertex_count, faces):
    """The core's map of a mesh onto itself: each vertex at a corner of a triangle that uses
    it (a vertex no triangle uses at the first corner of triangle 0), each face on itself."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    vertex_face = np.zeros(vertex_count, dtype=np.int32)
    vertex_barycentric = np.zeros((vertex_count, 3))
    vertex_barycentric[:, 0] = 1.0
    triangle = np.repeat(np.arange(len(f)), 3)
    corner = np.tile(np.arange(3), len(f))
    vertex_face[f.ravel()] = triangle
    vertex_barycentric[f.ravel()] = np.eye(3)[corner]
    return {"vertex_face": vertex_face, "vertex_barycentric": vertex_barycentric,
            "corner_face": np.repeat(np.arange(len(f), dtype=np.int32), 3).reshape(-1, 3),
            "corner_barycentric": np.tile(np.eye(3), (len(f), 1, 1)),
            "face_source": np.arange(len(f), dtype=np.int32)}


def fake_result(vertices, faces, native):
    """What remesh() returns, for the input itself (keys and dtypes as specified), with the
    identity map."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    q = native.mesh_stats(v, f)
    return {"vertices": v.copy(), "faces": f.copy(),
            "stats": {"quality_before": q, "quality_after": q, "seconds": 0.0},
            **identity_map(len(v), f)}


@pytest.fixture
def fake_remesh(native, monkeypatch):
    """Stands in for esr_native.remesh (returns its input) and records each call."""
    calls = []

    def remesh(vertices, faces, *, feature_edges=None, density_weights=None, options=None,
               progress=None):
        calls.append(dict(vertices=vertices, faces=faces, feature_edges=feature_edges,
                          density_weights=density_weights, options=options, progress=progress,
                          thread=threading.current_thread()))
        if progress is not None:
            for i in range(1000):
                if progress("area", i / 1000.0):
                    raise native.Cancelled("cancelled by the progress callback")
                threading.Event().wait(0.002)
        return fake_result(vertices, faces, native)

    monkeypatch.setattr(native, "remesh", remesh, raising=False)
    return calls


def add_mesh_object(name, vertices, faces, collection=None):
    """A new mesh object, made the active and only selected one (as a click does)."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(map(float, v)) for v in vertices], [], [tuple(f) for f in faces])
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    (collection or bpy.context.scene.collection).objects.link(obj)
    for other in list(bpy.context.view_layer.objects.selected):
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def octagon_fan():
    """A centre vertex of valence 8 on an open fan: centre above, ring on the boundary below."""
    ring = [(math.cos(a), math.sin(a), 0.0) for a in np.linspace(0, 2 * math.pi, 9)[:-1]]
    return [(0.0, 0.0, 0.2)] + ring, [(0, 1 + i, 1 + (i + 1) % 8) for i in range(8)]


def active_cube():
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    return bpy.context.active_object


# -- properties -----------------------------------------------------------------------------

def _names(property_group):
    return [p.identifier for p in property_group.bl_rna.properties
            if p.identifier not in ("rna_type", "name")]


def test_property_names_are_the_settings_keywords_one_to_one(addon, native):
    """The scene keeps every setting but those naming an object's data, which each object
    keeps (the density group)."""
    from explicit_remesh import properties, settings
    scene = _names(properties.ESR_PG_settings)
    per_object = _names(properties.ESR_PG_object_settings)
    core = [info["keyword"] for info in native.RemeshOptions.field_info()]
    own = [s["keyword"] for s in settings.ADDON_SETTINGS] + ["quality"]  # the preset of the core's
    assert per_object == ["density_group"] == list(properties.OBJECT_KEYWORDS)
    assert scene == list(properties.SCENE_KEYWORDS)
    assert sorted(scene + per_object) == sorted(properties.KEYWORDS) == sorted(core + own)
    assert set(core).isdisjoint(own)
    assert hasattr(bpy.types.Object, "esr_settings") and hasattr(bpy.types.Scene, "esr_settings")


def test_property_defaults_equal_native_defaults(addon, native):
    from explicit_remesh import properties
    defaults = native.RemeshOptions()
    settings = bpy.context.scene.esr_settings
    rna = properties.ESR_PG_settings.bl_rna.properties
    for info in native.RemeshOptions.field_info():
        expected, keyword = getattr(defaults, info["name"]), info["keyword"]
        assert rna[keyword].default == pytest.approx(expected, rel=FLOAT32_RTOL), keyword
        assert getattr(settings, keyword) == pytest.approx(expected, rel=FLOAT32_RTOL), keyword
        if info["name"].endswith("_rad"):
            assert rna[keyword].subtype == 'ANGLE', keyword
    from explicit_remesh import settings as spec
    sidebar = properties.sidebar_settings(bpy.context.scene, active_cube())
    for s in spec.ADDON_SETTINGS:
        assert sidebar[s["keyword"]] == pytest.approx(s["default"]), s["keyword"]


def test_options_from_settings_copies_every_field_and_the_target(addon, native):
    from explicit_remesh import properties
    settings = bpy.context.scene.esr_settings
    settings.area_steps = 9
    settings.regularize = False
    settings.feature_angle = math.radians(30.0)
    settings.random_seed = 7
    settings.target_mode = 'RATIO'
    settings.target_ratio = 0.5
    options = properties.options_from_settings(properties.sidebar_settings(bpy.context.scene),
                                                4000)
    assert isinstance(options, native.RemeshOptions)
    assert (options.area_steps, options.regularize, options.random_seed) == (9, False, 7)
    assert options.feature_angle_rad == pytest.approx(math.radians(30.0), rel=FLOAT32_RTOL)
    assert options.target_vertex_count == 2000
    settings.target_mode = 'COUNT'
    settings.target_vertices = 1234
    assert properties.options_from_settings(properties.sidebar_settings(bpy.context.scene),
                                            4000).target_vertex_count == 1234


def test_invalid_settings_raise_value_error_naming_the_field(addon):
    from explicit_remesh import properties
    bad = properties.default_settings()
    bad["area_steps"] = 0
    with pytest.raises(ValueError, match="area_steps"):
        properties.options_from_settings(bad, 100)


# -- conversion -----------------------------------------------------------------------------

def test_cube_quads_are_read_as_twelve_triangles(conversion):
    obj = active_cube()
    data = conversion.read_input(obj, bpy.context.evaluated_depsgraph_get())
    assert data.vertices.shape == (8, 3) and data.vertices.dtype == np.float64
    assert data.faces.shape == (12, 3) and data.faces.dtype == np.int64
    assert np.allclose(np.abs(data.vertices), 1.0)
    # every quad is split into two triangles over its own four corners
    assert np.all(np.bincount(data.faces.ravel(), minlength=8) >= 4)
    edges, counts = conversion.triangle_edges(data.faces)
    assert len(edges) == 18 and np.all(counts == 2)  # closed: 12 cube edges + 6 diagonals
    assert data.feature_edges is None and data.density_weights is None


def test_ngon_is_triangulated_by_loop_triangles(conversion):
    bpy.ops.mesh.primitive_circle_add(vertices=12, fill_type='NGON')
    obj = bpy.context.active_object
    data = conversion.read_input(obj, apply_modifiers=False, boundary_as_features=True)
    assert data.faces.shape == (10, 3)
    assert data.feature_edges.shape == (12, 2)  # its 12 boundary edges
    assert data.boundary_edge_count == 12


def test_sharp_edges_are_read_as_vertex_pairs(conversion):
    obj = active_cube()
    mesh = obj.data
    chosen = [0, 3, 7]
    if "use_edge_sharp" in bpy.types.MeshEdge.bl_rna.properties:  # 3.x: the edge flag itself
        for i in chosen:
            mesh.edges[i].use_edge_sharp = True
    else:
        mask = np.zeros(len(mesh.edges), dtype=bool)
        mask[chosen] = True
        conversion.write_sharp_edges(mesh, mask)
    expected = {tuple(sorted(mesh.edges[i].vertices)) for i in chosen}
    pairs = conversion.read_sharp_edges(mesh)
    assert pairs.shape == (3, 2) and pairs.dtype == np.int64
    assert {tuple(sorted(p)) for p in pairs.tolist()} == expected
    data = conversion.read_input(obj, bpy.context.evaluated_depsgraph_get())
    assert {tuple(p) for p in data.feature_edges.tolist()} == expected
    assert conversion.read_input(obj, bpy.context.evaluated_depsgraph_get(),
                                 use_sharp_edges=False).feature_edges is None


def test_write_sharp_edges_round_trips(conversion):
    obj = active_cube()
    mask = np.zeros(len(obj.data.edges), dtype=bool)
    mask[[1, 2, 11]] = True
    conversion.write_sharp_edges(obj.data, mask)
    assert np.array_equal(conversion.read_sharp_edge_mask(obj.data), mask)


def test_vertex_group_weights_are_zero_outside_the_group(conversion):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=4, y_subdivisions=4, size=2.0)
    obj = bpy.context.active_object
    group = obj.vertex_groups.new(name="density")
    group.add([0, 1, 2], 0.25, 'REPLACE')
    group.add([5], 1.0, 'REPLACE')
    other = obj.vertex_groups.new(name="other")
    other.add([3, 4], 0.9, 'REPLACE')  # weights of another group must not leak in
    weights = conversion.read_vertex_weights(obj, obj.data, "density")
    expected = np.zeros(len(obj.data.vertices))
    expected[[0, 1, 2]] = 0.25
    expected[5] = 1.0
    assert weights.shape == (len(obj.data.vertices),)
    assert np.allclose(weights, expected)
    data = conversion.read_input(obj, bpy.context.evaluated_depsgraph_get(),
                                 density_group="density", density_strength=0.5)
    assert np.allclose(data.density_weights, 0.5 * expected)
    with pytest.raises(ValueError, match="no vertex group 'missing'"):
        conversion.read_input(obj, apply_modifiers=False, density_group="missing")


def test_modifiers_are_applied_only_when_asked(conversion):
    obj = active_cube()
    modifier = obj.modifiers.new("subsurf", 'SUBSURF')
    modifier.levels = 1
    depsgraph = bpy.context.evaluated_depsgraph_get()
    assert len(conversion.read_input(obj, depsgraph, apply_modifiers=True).vertices) == 26
    assert len(conversion.read_input(obj, depsgraph, apply_modifiers=False).vertices) == 8


def test_edge_keys_agree_with_numpy_unique_rows(conversion):
    # the int64 keys replaced np.unique(axis=0), 6.7 -> 0.76 s on 1.6 million faces
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    faces = conversion.read_input(bpy.context.active_object, bpy.context.evaluated_depsgraph_get()).faces
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    expected_edges, expected_counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    edges, counts = conversion.triangle_edges(faces)
    assert np.array_equal(edges, expected_edges) and np.array_equal(counts, expected_counts)
    pairs = np.random.default_rng(7).integers(0, 50, size=(400, 2))
    assert np.array_equal(conversion.unique_pairs(pairs), np.unique(np.sort(pairs, axis=1), axis=0))
    assert conversion.unique_pairs(np.empty((0, 2), dtype=np.int64)).shape == (0, 2)


def test_boundary_edges_of_an_open_grid(conversion):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=3, y_subdivisions=3, size=2.0)
    obj = bpy.context.active_object  # 3x3 vertices in 3.4 (2x2 quads), whatever the version
    data = conversion.read_input(obj, bpy.context.evaluated_depsgraph_get())
    boundary = conversion.boundary_edges(data.faces)
    vertices_on_boundary = np.unique(boundary)
    assert len(boundary) == len(vertices_on_boundary)  # one closed loop
    assert {tuple(p) for p in data.feature_edges.tolist()} == {tuple(p) for p in boundary.tolist()}
    assert conversion.read_input(obj, bpy.context.evaluated_depsgraph_get(),
                                 boundary_as_features=False).feature_edges is None


def test_valence_classes_follow_fig5(conversion):
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    mesh = bpy.context.active_object.data
    faces = conversion.read_triangles(mesh)
    classes = conversion.vertex_valence_classes(len(mesh.vertices), faces)
    assert (classes == -1).sum() == 12 and (classes == 1).sum() == 0  # 12 of valence 5
    v, f = octagon_fan()
    classes = conversion.vertex_valence_classes(len(v), np.array(f))
    assert classes[0] == 1                 # valence 8 inside: white
    assert np.all(classes[1:] == -1)      # boundary valence 3 < 4: black


def test_new_object_is_placed_like_the_original(conversion, native):
    collection = bpy.data.collections.new("Parts")
    bpy.context.scene.collection.children.link(collection)
    v, f = octagon_fan()
    original = add_mesh_object("fan", v, f, collection)
    original.location = (1.0, 2.0, 3.0)
    original.rotation_euler = (0.3, 0.2, 0.1)
    material = bpy.data.materials.new("mat")
    original.data.materials.append(material)
    bpy.context.view_layer.update()
    before = [tuple(x.co) for x in original.data.vertices]
    bpy.ops.mesh.primitive_cube_add()
    other = bpy.context.active_object
    other.select_set(True)
    view_layer = bpy.context.view_layer

    result = fake_result(np.array(v), np.array(f), native)
    new = conversion.new_object_like(original, result["vertices"], result["faces"],
                                     view_layer=view_layer)
    assert new.name == "fan_remeshed" and new.type == 'MESH' and new is not original
    assert set(new.users_collection) == {collection}
    float32.assert_close(new.matrix_world, original.matrix_world)
    assert [m.name for m in new.data.materials] == ["mat"]
    assert view_layer.objects.active == new
    assert list(view_layer.objects.selected) == [new]
    assert len(new.data.polygons) == 8 and len(new.data.vertices) == 9
    colors = conversion.read_color_attribute(new.data, conversion.VALENCE_ATTRIBUTE)
    assert tuple(colors[0]) == pytest.approx(conversion.VALENCE_COLOR_HIGH)
    assert all(tuple(c) == pytest.approx(conversion.VALENCE_COLOR_LOW) for c in colors[1:])
    assert new.data.color_attributes.active_color.name == conversion.VALENCE_ATTRIBUTE
    # the original is untouched
    assert [tuple(x.co) for x in original.data.vertices] == before
    assert original.name == "fan" and conversion.VALENCE_ATTRIBUTE not in original.data.color_attributes


# -- operator: poll, errors, a stand-in native call ----------------------------------------

def test_operator_is_registered_with_undo(addon):
    cls = getattr(bpy.types, OPERATOR)
    assert cls.bl_rna.identifier == OPERATOR
    from explicit_remesh import operators
    assert operators.OBJECT_OT_esr_remesh.bl_idname == "object.explicit_remesh"
    assert {'REGISTER', 'UNDO'} <= operators.OBJECT_OT_esr_remesh.bl_options


def _deselect_all():
    for obj in list(bpy.context.view_layer.objects.selected):
        obj.select_set(False)


def test_poll_explains_a_non_mesh_active_object(addon):
    _deselect_all()
    bpy.context.view_layer.objects.active = bpy.data.objects["Camera"]
    assert not bpy.ops.object.explicit_remesh.poll()
    with pytest.raises(RuntimeError, match="Needs a selected mesh object.*'Camera' is a camera"):
        bpy.ops.object.explicit_remesh()


def test_poll_explains_no_active_object(addon):
    _deselect_all()
    bpy.context.view_layer.objects.active = None
    with pytest.raises(RuntimeError, match="Needs a selected mesh object"):
        bpy.ops.object.explicit_remesh()


def test_poll_explains_edit_mode(addon):
    obj = active_cube()
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        assert not bpy.ops.object.explicit_remesh.poll()
        with pytest.raises(RuntimeError, match="Object Mode"):
            bpy.ops.object.explicit_remesh()
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
    assert obj.mode == 'OBJECT' and bpy.ops.object.explicit_remesh.poll()


def _scene_snapshot():
    """Every object with its data and whether it is hidden (Hide Original hides originals)."""
    return sorted((o.name, o.data.name if o.data else None, o.hide_get())
                  for o in bpy.data.objects)


def test_mesh_without_faces_reports_error_and_changes_nothing(addon, fake_remesh):
    obj = add_mesh_object("dots", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [])
    before = _scene_snapshot()
    with pytest.raises(RuntimeError, match="Cannot remesh 'dots': 'dots' has no faces"):
        bpy.ops.object.explicit_remesh()
    assert _scene_snapshot() == before and len(obj.data.vertices) == 3
    assert fake_remesh == []


def test_non_manifold_fan_reports_error_and_changes_nothing(addon, fake_remesh):
    # three triangles on one edge (0, 1): not a manifold, rejected before the native call
    v = [(0, 0, 0), (1, 0, 0), (0.5, 1, 0), (0.5, -1, 0), (0.5, 0, 1)]
    obj = add_mesh_object("fan3", v, [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    before = _scene_snapshot()
    with pytest.raises(RuntimeError, match="Cannot remesh 'fan3'"):
        bpy.ops.object.explicit_remesh()
    assert _scene_snapshot() == before and len(obj.data.polygons) == 3
    assert fake_remesh == []


def test_operator_calls_remesh_as_specified_and_adds_a_new_object(addon, native, fake_remesh):
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    obj = bpy.context.active_object
    obj.name = "ball"
    obj.data.calc_loop_triangles()
    n, m = len(obj.data.vertices), len(obj.data.loop_triangles)
    from explicit_remesh import conversion
    sharp = np.zeros(len(obj.data.edges), dtype=bool)
    sharp[0] = True
    conversion.write_sharp_edges(obj.data, sharp)  # the edge flag on 3.x, the attribute on 4.1+
    group = obj.vertex_groups.new(name="density")
    group.add([0, 1, 2], 1.0, 'REPLACE')
    obj.esr_settings.density_group = "density"  # the object's own, as the sidebar sets it
    settings = bpy.context.scene.esr_settings
    settings.target_mode = 'COUNT'
    settings.target_vertices = 100
    before = [tuple(v.co) for v in obj.data.vertices]

    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    (call,) = fake_remesh
    assert call["vertices"].shape == (n, 3) and call["vertices"].dtype == np.float64
    assert call["faces"].shape == (m, 3) and call["faces"].dtype == np.int64
    assert call["feature_edges"].shape == (1, 2) and call["feature_edges"].dtype == np.int64
    assert call["density_weights"].shape == (n,)
    assert call["density_weights"][[0, 1, 2]].tolist() == [1.0, 1.0, 1.0]
    assert call["density_weights"].sum() == 3.0
    assert call["options"].target_vertex_count == 100
    assert call["progress"] is None  # execute() is synchronous

    new = bpy.context.view_layer.objects.active
    assert new.name == "ball_remeshed" and new is not obj
    assert len(new.data.vertices) == n and "esr_stats" in new
    assert [tuple(v.co) for v in obj.data.vertices] == before


def test_operator_and_api_give_the_same_call(addon, api, native, fake_remesh):
    obj = active_cube()
    bpy.ops.object.explicit_remesh()
    new_api = api.remesh_object(obj, **api.properties.sidebar_settings(bpy.context.scene, obj))
    first, second = fake_remesh
    for key in ("vertices", "faces"):
        assert np.array_equal(first[key], second[key])
    assert repr(first["options"]) == repr(second["options"])
    assert new_api.name.startswith(f"{obj.name}_remeshed")


def test_api_rejects_unknown_settings(api):
    obj = active_cube()
    with pytest.raises(TypeError, match="unknown setting.*feature_angle_rad"):
        api.remesh_object(obj, feature_angle_rad=0.5)  # the module's field, not a keyword


def test_worker_thread_reports_progress_and_cancels(addon, api, native, fake_remesh):
    from explicit_remesh import operators, properties
    obj = active_cube()
    job = api.prepare(obj, properties.default_settings(),
                      depsgraph=bpy.context.evaluated_depsgraph_get())
    objects_before = _scene_snapshot()
    worker = operators.RemeshWorker([job]).start()
    for _ in range(500):
        if worker.fraction > 0.0:
            break
        threading.Event().wait(0.01)
    assert worker.stage == "area" and worker.fraction > 0.0
    worker.cancel()
    assert worker.join(timeout=5.0), "the worker did not stop after cancel()"
    assert isinstance(worker.error, native.Cancelled) and worker.outcomes is None
    assert fake_remesh[0]["thread"] is not threading.main_thread()
    assert _scene_snapshot() == objects_before


def test_missing_remesh_is_an_error_report_not_a_crash(addon, native, monkeypatch):
    monkeypatch.delattr(native, "remesh", raising=False)
    obj = active_cube()
    before = _scene_snapshot()
    with pytest.raises(RuntimeError, match=f"Remeshing '{obj.name}' failed: .*no remesh"):
        bpy.ops.object.explicit_remesh()
    assert _scene_snapshot() == before


@requires_remesh
def test_a_result_that_breaks_a_promise_is_an_error_and_changes_nothing(addon):
    # a tetrahedron has no fewer than four vertices: the result's check (or a refusal before
    # the work) stops the run, and nothing reaches the scene
    add_mesh_object("tet", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)],
                    [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)])
    settings = bpy.context.scene.esr_settings
    settings.target_mode = 'COUNT'
    settings.target_vertices = 3
    before = _scene_snapshot()
    with pytest.raises(RuntimeError, match="(Remeshing 'tet' failed|Cannot remesh 'tet'): .*3"):
        bpy.ops.object.explicit_remesh()
    assert _scene_snapshot() == before


# -- the panel when the native module cannot be loaded -------------------------------------

class _FakeLayout:
    """Records the labels a panel's draw() makes."""

    def __init__(self, labels=None):
        self.labels = [] if labels is None else labels

    def box(self):
        return _FakeLayout(self.labels)

    column = row = box

    def label(self, text="", icon='NONE'):
        self.labels.append(text)

    def operator(self, *args, **kwargs):
        self.labels.append(f"<operator {args[0]}>")


def test_panel_shows_why_the_native_module_did_not_load(addon, tmp_path):
    broken_name = "explicit_remesh_broken"
    broken = _stage(tmp_path, broken_name)
    # not a shared object where this Python's build belongs: the dynamic loader refuses it, as
    # it would a build for another platform
    build = broken / addon.native_loader.abi_tag()
    build.mkdir()
    (build / f"esr_native{importlib.machinery.EXTENSION_SUFFIXES[0]}").write_bytes(
        b"not an ELF file" * 64)
    addon.unregister()
    sys.path.insert(0, str(tmp_path))
    try:
        import explicit_remesh_broken as pkg
        pkg.register()
        try:
            assert pkg.native_loader.native is None
            assert "ImportError" in pkg.native_loader.error
            assert not hasattr(bpy.types, OPERATOR)
            assert hasattr(bpy.types, "VIEW3D_PT_esr")
            assert not hasattr(bpy.types, "VIEW3D_PT_esr_advanced")
            fake = type("PanelSelf", (), {})()
            fake.layout = _FakeLayout()
            pkg.panels.VIEW3D_PT_esr.draw(fake, bpy.context)
            text = " ".join(fake.layout.labels)
            assert "could not be loaded" in text
            assert "ImportError" in text and "ELF header" in text  # "invalid ELF header"
            assert text.replace(" ", "").find(pkg.native_loader.error.replace(" ", "")) >= 0
            assert not any(label.startswith("<operator") for label in fake.layout.labels)
        finally:
            pkg.unregister()
        assert not hasattr(bpy.types, "VIEW3D_PT_esr")
    finally:
        sys.path.remove(str(tmp_path))
        _forget(broken_name)
        addon.register()
    assert hasattr(bpy.types, OPERATOR)


def test_panel_draws_settings_and_operator_when_loaded(addon):
    from explicit_remesh import panels
    active_cube()

    class Layout(_FakeLayout):
        def prop(self, data, name, **kwargs):
            self.labels.append(f"<prop {name}>")

        def prop_search(self, data, name, *args, **kwargs):
            self.labels.append(f"<prop {name}>")

        def column(self, **kwargs):
            return self

        row = column

    fake = type("PanelSelf", (), {})()
    fake.layout = Layout()
    panels.VIEW3D_PT_esr.draw(fake, bpy.context)
    assert "<operator object.explicit_remesh>" in fake.layout.labels
    assert "<prop density_group>" in fake.layout.labels


# -- the sample scenes ----------------------------------------------------------------------

def _open_sample(name):
    path = SAMPLES / f"{name}.blend"
    assert path.exists(), f"{path} is missing: run blend_samples/make_samples.py"
    bpy.ops.wm.open_mainfile(filepath=str(path))


def test_cow_sample_has_a_density_group_on_the_head(addon, conversion):
    _open_sample("cow")
    obj = bpy.data.objects["cow"]
    v = conversion.read_positions(obj.data)
    weights = conversion.read_vertex_weights(obj, obj.data, "density")
    long_axis = int(np.argmax(np.ptp(v, axis=0)))
    assert long_axis == 0
    head = v[:, 0] > 0.30
    assert np.all(weights[head] == 1.0)
    assert np.all(weights[v[:, 0] < 0.22] == 0.0)
    assert 0.1 < (weights > 0).mean() < 0.5
    assert obj.esr_settings.density_group == "density"  # the cow's own setting names it
    assert sum(os.path.getsize(p) for p in SAMPLES.glob("*.blend")) < 2_000_000


def test_fandisk_sample_has_its_creases_marked_sharp(addon, conversion):
    _open_sample("fandisk")
    mesh = bpy.data.objects["fandisk"].data
    v = conversion.read_positions(mesh)
    t = conversion.read_triangles(mesh)
    sharp = {tuple(p) for p in np.sort(conversion.read_sharp_edges(mesh), axis=1).tolist()}
    normals = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    faces_of = {}
    for fi, tri in enumerate(t.tolist()):
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            faces_of.setdefault((min(a, b), max(a, b)), []).append(fi)
    creases = {e for e, (f0, f1) in faces_of.items()
               if np.dot(normals[f0], normals[f1]) < math.cos(math.radians(45.0))}
    assert len(sharp) > 100 and sharp == creases


def test_open_mushroom_sample_has_one_boundary_loop(addon, conversion, native):
    _open_sample("open_mushroom")
    mesh = bpy.data.objects["mushroom"].data
    stats = native.mesh_stats(conversion.read_positions(mesh), conversion.read_triangles(mesh))
    assert stats["topology"]["boundary_loops"] == 1
    assert stats["topology"]["components"] == 1


# -- with the real remesh() -----------------------------------------------------------------

@requires_remesh
def test_operator_equals_a_direct_native_call_on_the_cow(addon, api, native):
    _open_sample("cow")
    obj = bpy.data.objects["cow"]
    bpy.context.view_layer.objects.active = obj
    settings = bpy.context.scene.esr_settings
    settings.target_mode = 'COUNT'
    settings.target_vertices = 1500
    job = api.prepare(obj, api.properties.sidebar_settings(bpy.context.scene, obj),
                      depsgraph=bpy.context.evaluated_depsgraph_get())
    direct = native.remesh(job.mesh_input.vertices, job.mesh_input.faces,
                           feature_edges=job.mesh_input.feature_edges,
                           density_weights=job.mesh_input.density_weights, options=job.options)
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    new = bpy.context.view_layer.objects.active
    from explicit_remesh import conversion
    assert new.name == "cow_remeshed"
    assert np.allclose(conversion.read_positions(new.data), direct["vertices"], atol=1e-6)
    assert np.array_equal(conversion.read_triangles(new.data), direct["faces"])


@requires_remesh
def test_remesh_object_makes_a_good_mesh_beside_the_original(api, conversion):
    _open_sample("open_mushroom")
    obj = bpy.data.objects["mushroom"]
    before = conversion.read_positions(obj.data)
    new = api.remesh_object(obj, target_vertices=1000)
    assert new.name == "mushroom_remeshed"
    assert set(new.users_collection) == set(obj.users_collection)
    float32.assert_close(new.matrix_world, obj.matrix_world)
    assert abs(len(new.data.vertices) - 1000) <= 200
    assert np.array_equal(conversion.read_positions(obj.data), before)
    stats = api.stored_stats(new)
    before_q, after_q = stats["quality_before"], stats["quality_after"]
    assert after_q["vertices"] == len(new.data.vertices)
    assert after_q["topology"]["boundary_loops"] == 1  # the open boundary is kept
    # the add-on's job is the wiring; the method's quality bounds are the regression tests'.
    # Here only that the triangles got better (the mushroom is already 98 % regular).
    assert after_q["mean_min_angle_deg"] > before_q["mean_min_angle_deg"]


@requires_remesh
def test_progress_returning_true_cancels_and_changes_nothing(api, native):
    _open_sample("fandisk")
    obj = bpy.data.objects["fandisk"]
    before = _scene_snapshot()
    seen = []

    def progress(stage, fraction):
        seen.append((stage, fraction))
        return True

    with pytest.raises(native.Cancelled):
        api.remesh_object(obj, progress=progress)
    assert seen and _scene_snapshot() == before


def test_batch_file_step_with_a_stand_in_remesh(api, fake_remesh, tmp_path):
    """batch_remesh.remesh_file end to end (import, remesh, export, stats line) today."""
    spec = importlib.util.spec_from_file_location("esr_batch_remesh_inprocess",
                                                  ROOT / "addon" / "batch_remesh.py")
    batch = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(batch)
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    in_dir, out_dir = tmp_path / "in", tmp_path / "out"
    in_dir.mkdir()
    out_dir.mkdir()
    batch.export_file([bpy.context.active_object], in_dir / "ball.ply")
    line = batch.remesh_file(api, in_dir / "ball.ply", out_dir, 100, {"apply_modifiers": False})
    assert line.startswith("ball.ply: vertices 162 -> 162, irregular ")
    assert fake_remesh[0]["options"].target_vertex_count == 100
    batch.clear_scene()
    (obj,) = batch.import_file(out_dir / "ball.ply")
    assert len(obj.data.vertices) == 162


# -- the modal path of invoke(), driven by hand (a background Blender has no window) --------

class _FakeWindowManager:
    def __init__(self):
        self.timers, self.handlers, self.progress = [], [], []

    def event_timer_add(self, step, window=None):
        self.timers.append(object())
        return self.timers[-1]

    def event_timer_remove(self, timer):
        self.timers.remove(timer)

    def modal_handler_add(self, operator):
        self.handlers.append(operator)

    def progress_begin(self, lo, hi):
        self.progress.append("begin")

    def progress_update(self, value):
        self.progress.append(value)

    def progress_end(self):
        self.progress.append("end")


class _FakeWorkspace:
    def __init__(self):
        self.texts = []

    def status_text_set(self, text):
        self.texts.append(text)


class _FakeContext:
    """Forwards to bpy.context, with a window, a window manager and a workspace of our own."""

    def __init__(self):
        self.window = object()
        self.window_manager = _FakeWindowManager()
        self.workspace = _FakeWorkspace()

    def __getattr__(self, name):
        return getattr(bpy.context, name)


class _FakeOperatorProperties:
    def __init__(self):
        self.assigned = set()

    def is_property_set(self, keyword):
        return keyword in self.assigned


def _fake_operator(operators, **passed):
    """The operator's own functions on a plain object (bpy operators cannot be instantiated),
    with its properties at their defaults and `passed` as a caller's keywords. As in RNA, a
    property counts as set once assigned, by the caller or by the operator itself."""
    from explicit_remesh import properties
    cls = operators.OBJECT_OT_esr_remesh
    methods = {name: cls.__dict__[name] for name in
               ("invoke", "modal", "execute", "draw", "settings", "_prepare", "_complete",
                "_end", "_status", "_report_done")}

    def report(self, kinds, message):
        self.reports.append((set(kinds), message))

    def assign(self, name, value):
        if name in properties.KEYWORDS:
            self.properties.assigned.add(name)
        object.__setattr__(self, name, value)

    fake = type("FakeOperator", (), {**methods, "report": report, "__setattr__": assign})()
    object.__setattr__(fake, "properties", _FakeOperatorProperties())
    for keyword, value in properties.default_settings().items():
        object.__setattr__(fake, keyword, value)
    for keyword, value in passed.items():
        setattr(fake, keyword, value)
    fake.reports = []
    return fake


def _event(kind, value='NOTHING'):
    return type("Event", (), {"type": kind, "value": value})()


def _drive(operator, context, events_before_timer=()):
    for event in events_before_timer:
        assert operator.modal(context, event) == {'RUNNING_MODAL'}
    for _ in range(1000):
        result = operator.modal(context, _event('TIMER'))
        if result != {'RUNNING_MODAL'}:
            return result
        threading.Event().wait(0.01)
    raise AssertionError("the modal run did not end")


def test_invoke_runs_on_a_worker_and_finishes_with_a_new_object(addon, fake_remesh):
    from explicit_remesh import operators
    obj = active_cube()
    context, op = _FakeContext(), _fake_operator(operators)
    assert op.invoke(context, _event('NONE')) == {'RUNNING_MODAL'}
    try:
        assert context.window_manager.handlers == [op]
        assert not bpy.ops.object.explicit_remesh.poll()  # one run at a time
        assert op.modal(context, _event('LEFTMOUSE', 'PRESS')) == {'RUNNING_MODAL'}  # eaten
        assert op.modal(context, _event('WHEELUPMOUSE', 'PRESS')) == {'PASS_THROUGH'}
        assert _drive(op, context) == {'FINISHED'}
    finally:
        operators.OBJECT_OT_esr_remesh._running = None
    assert fake_remesh[0]["thread"] is not threading.main_thread()
    assert callable(fake_remesh[0]["progress"])
    new = bpy.context.view_layer.objects.active
    assert new.name == f"{obj.name}_remeshed"
    assert any('INFO' in kinds and "Remeshed" in text for kinds, text in op.reports)
    wm = context.window_manager
    assert wm.timers == [] and wm.progress[0] == "begin" and wm.progress[-1] == "end"
    assert context.workspace.texts[-1] is None  # status bar cleared
    assert bpy.ops.object.explicit_remesh.poll()


def test_escape_cancels_the_worker_and_changes_nothing(addon, fake_remesh):
    from explicit_remesh import operators
    active_cube()
    before = _scene_snapshot()
    context, op = _FakeContext(), _fake_operator(operators)
    try:
        assert op.invoke(context, _event('NONE')) == {'RUNNING_MODAL'}
        result = _drive(op, context, events_before_timer=[_event('ESC', 'PRESS')])
    finally:
        operators.OBJECT_OT_esr_remesh._running = None
    assert result == {'CANCELLED'}
    assert any('WARNING' in kinds and "cancelled" in text for kinds, text in op.reports)
    assert _scene_snapshot() == before
    assert context.window_manager.timers == []


def test_invoke_reports_bad_input_before_starting_a_worker(addon, fake_remesh):
    from explicit_remesh import operators
    add_mesh_object("dots", [(0, 0, 0), (1, 0, 0)], [])
    context, op = _FakeContext(), _fake_operator(operators)
    assert op.invoke(context, _event('NONE')) == {'CANCELLED'}
    assert op.reports == [({'ERROR'}, "Cannot remesh 'dots': 'dots' has no faces")]
    assert context.window_manager.handlers == [] and fake_remesh == []


# -- registration ---------------------------------------------------------------------------

def test_sidebar_tab_and_object_menu_entry(addon):
    from explicit_remesh import panels
    panel = bpy.types.VIEW3D_PT_esr
    assert (panel.bl_space_type, panel.bl_region_type, panel.bl_category) == \
        ('VIEW_3D', 'UI', "Remesh")
    assert panels.menu_entry in bpy.types.VIEW3D_MT_object._dyn_ui_initialize()


def test_register_failure_propagates_and_leaves_nothing_registered(addon, monkeypatch):
    from explicit_remesh import operators

    def broken_register():
        raise RuntimeError("operators.register failed on purpose")

    addon.unregister()
    try:
        monkeypatch.setattr(operators, "register", broken_register)
        with pytest.raises(RuntimeError, match="on purpose"):
            addon.register()
        assert not hasattr(bpy.types.Scene, "esr_settings")
        assert not hasattr(bpy.types, "ESR_PG_settings")
        assert not hasattr(bpy.types, "VIEW3D_PT_esr")
    finally:
        monkeypatch.undo()
        addon.register()
    assert hasattr(bpy.types, OPERATOR) and hasattr(bpy.types.Scene, "esr_settings")


@requires_remesh
def test_worker_cancels_the_real_remesh_within_a_second(addon, api):
    from explicit_remesh import operators, properties
    _open_sample("fandisk")
    obj = bpy.data.objects["fandisk"]
    job = api.prepare(obj, properties.default_settings(),
                      depsgraph=bpy.context.evaluated_depsgraph_get())
    before = _scene_snapshot()
    worker = operators.RemeshWorker([job]).start()
    for _ in range(3000):  # until the native side reported progress once
        if worker.fraction > 0.0 or worker.done():
            break
        threading.Event().wait(0.01)
    assert not worker.done(), "remeshing the fandisk finished before it could be cancelled"
    worker.cancel()
    assert worker.join(timeout=CANCEL_WITHIN_S), f"still running {CANCEL_WITHIN_S} s after cancel"
    assert isinstance(worker.error, addon.native_loader.native.Cancelled)
    assert _scene_snapshot() == before

