"""The native module loads in Blender's own Python and measures a mesh made in bpy."""
import sys

import bpy
import numpy as np
import pytest


def mesh_arrays(mesh):
    """Vertices (n, 3) and triangles (m, 3) of a bpy mesh, read without Python loops."""
    mesh.calc_loop_triangles()
    v = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", v)
    t = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", t)
    return v.reshape(-1, 3), t.reshape(-1, 3)


def test_module_loads_in_blenders_python(native):
    # the build for this Python's ABI (ESR_BUILD_DIR names the build of this system)
    assert f".cpython-{sys.version_info[0]}{sys.version_info[1]}-" in native.__file__
    assert native.__version__
    assert "area_steps" in native.RemeshOptions.field_names()


def test_mesh_stats_on_an_icosphere_made_in_bpy(native):
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=4, radius=1.0)
    obj = bpy.context.active_object
    v, f = mesh_arrays(obj.data)
    s = native.mesh_stats(v, f)
    assert s["vertices"] == 642 and s["faces"] == 1280
    assert s["valence_histogram"] == {"5": 12, "6": 630}
    assert s["topology"]["genus"] == 0 and s["topology"]["boundary_loops"] == 0
    assert 50.0 < s["mean_min_angle_deg"] < 60.0


def test_quads_of_a_grid_are_triangulated_and_measured(native):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=5, y_subdivisions=5, size=2.0)
    mesh = bpy.context.active_object.data
    quads = len(mesh.polygons)
    v, f = mesh_arrays(mesh)
    s = native.mesh_stats(v, f)
    assert quads >= 16 and s["faces"] == 2 * quads
    assert s["topology"]["boundary_loops"] == 1
    assert s["min_angle_deg"] == pytest.approx(45.0)


def test_bad_input_is_a_python_error_not_a_crash(native):
    v = np.zeros((3, 3))
    with pytest.raises(ValueError, match="degenerate"):
        native.mesh_stats(v, np.array([[0, 1, 1]]))
