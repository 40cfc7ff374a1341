"""The real operator and API on the three sample scenes of blend_samples/.

Each sample is remeshed by bpy.ops.object.explicit_remesh (or api.remesh_object) with the real
esr_native.remesh(): the result is a new manifold object of the requested size and of the
input's topology, the original is untouched, the cow's painted density shows in the result,
the fandisk's marked sharp edges are followed, and bad input on a sample changes nothing.
Input without faces and a non-manifold fan are covered in test_addon_inprocess.py already.

Measured numbers (Blender 3.4.1, this 2-core machine) are in the comments beside the
assertions; ranges cover seeds and the two builds of esr_native measured on 2026-12-14.
"""
import hashlib
import math
import sys

import bmesh
import bpy
import numpy as np
import pytest

import float32

import test_addon_inprocess as base  # helpers only: importing its fixtures would run them twice
from test_addon_inprocess import _open_sample, _scene_snapshot, requires_remesh

SAMPLE_OBJECTS = {"cow": "cow", "fandisk": "fandisk", "open_mushroom": "mushroom"}

# The operator asks for the input's vertex count; vertex_count.cpp reaches it up to the last
# independent edge set. Measured: cow 2904 -> 2918-2919 (+0.5 %), fandisk 6475 -> 6505
# (+0.46 %), mushroom 2337 -> 2341 (+0.17 %); 0.3-0.6 s, 0.8 s and 0.3-0.45 s per call.
COUNT_TOLERANCE_RATIO = 0.02

# Output vertices on a feature curve sit on the original's edge, up to the float32 positions
# Blender stores (~1e-7 relative): measured < 1e-7 of the bbox diagonal for all 698 of them.
ON_CURVE_TOL_OVER_DIAG = 1e-6
# A vertex where a feature curve turns by more than this is a CORNER (ALGORITHM.md §2.4,
# theta_corner = 45 deg) and is kept; at gentler bends the remesher places curve vertices
# anywhere on the curve, so an output edge is a chord that may cut the bend.
CORNER_TURN_DEG = 45.0
SAMPLES_PER_SHARP_EDGE = 7  # both ends and 5 points between


@pytest.fixture(scope="module")
def addon(native, tmp_path_factory):
    """The add-on staged as test_addon_inprocess stages it. Its session fixture is reused when
    it already registered the package (pytest would run an imported fixture a second time)."""
    package = sys.modules.get(base.PACKAGE)
    if package is not None and hasattr(bpy.types, base.OPERATOR):
        yield package
        return
    root = tmp_path_factory.mktemp("addon_src_samples")
    base._stage(root, base.PACKAGE)
    sys.modules[f"{base.PACKAGE}.esr_native"] = native
    sys.path.insert(0, str(root))
    import explicit_remesh
    explicit_remesh.register()
    yield explicit_remesh
    explicit_remesh.unregister()
    sys.path.remove(str(root))
    base._forget(base.PACKAGE)


# -- helpers --------------------------------------------------------------------------------

def _open_active(sample):
    _open_sample(sample)
    obj = bpy.data.objects[SAMPLE_OBJECTS[sample]]
    for other in bpy.context.view_layer.objects.selected:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def _fingerprint(mesh):
    """sha256 of the vertex positions and the polygons' corners, and the face count."""
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    corners = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corners)
    digest = hashlib.sha256(co.tobytes())
    digest.update(corners.tobytes())
    return digest.hexdigest(), len(mesh.polygons)


def _set_target(count):
    settings = bpy.context.scene.esr_settings
    settings.target_mode = 'COUNT'
    settings.target_vertices = count


def _assert_manifold(native, conversion, vertices, faces):
    _, counts = conversion.triangle_edges(faces)
    assert counts.max() <= 2, "an edge has three or more faces"
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    assert len(np.unique(directed, axis=0)) == len(directed), "inconsistent orientation"
    report = native.validate_mesh(vertices, faces)  # ValueError at a non-manifold vertex
    assert report["isolated_vertices_dropped"] == 0 and report["warnings"] == []


def _segment_distances(points, a, b, chunk=256):
    """(k, m) distances from points (k, 3) to the segments a[j]-b[j] (m, 3)."""
    ab = b - a
    length2 = np.maximum((ab * ab).sum(axis=1), 1e-300)
    rows = []
    for start in range(0, len(points), chunk):
        q = points[start:start + chunk, None, :] - a[None]
        t = np.clip((q * ab[None]).sum(axis=-1) / length2, 0.0, 1.0)
        rows.append(np.linalg.norm(q - t[..., None] * ab[None], axis=-1))
    return np.concatenate(rows)


def _nearest(points, targets, chunk=512):
    """Index of the nearest of `targets` for each of `points`, and the distance."""
    index = np.empty(len(points), dtype=np.int64)
    for start in range(0, len(points), chunk):
        d2 = ((points[start:start + chunk, None, :] - targets[None]) ** 2).sum(axis=-1)
        index[start:start + chunk] = d2.argmin(axis=1)
    return index, np.linalg.norm(points - targets[index], axis=1)


def _curve_corners(vertices, sharp):
    """Vertices where 1 or >= 3 sharp edges meet, or a chain of two turns by more than
    CORNER_TURN_DEG."""
    degree = np.bincount(sharp.ravel(), minlength=len(vertices))
    corners = set(np.flatnonzero((degree == 1) | (degree >= 3)).tolist())
    neighbours = {}
    for a, b in sharp.tolist():
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    for v, ends in neighbours.items():
        if len(ends) == 2:
            d0, d1 = vertices[v] - vertices[ends[0]], vertices[ends[1]] - vertices[v]
            cosine = d0 @ d1 / (np.linalg.norm(d0) * np.linalg.norm(d1))
            if cosine < math.cos(math.radians(CORNER_TURN_DEG)):
                corners.add(v)
    return np.array(sorted(corners), dtype=np.int64), degree


# -- 1. every sample --------------------------------------------------------------------------

@requires_remesh
@pytest.mark.parametrize("sample", list(SAMPLE_OBJECTS))
def test_operator_makes_a_manifold_copy_of_the_requested_size_and_same_topology(
        sample, addon, native, conversion):
    obj = _open_active(sample)
    before = _fingerprint(obj.data)
    v0, f0 = conversion.read_positions(obj.data), conversion.read_triangles(obj.data)
    target = len(np.unique(f0))  # every vertex of a sample is used
    _set_target(target)
    names_before = set(bpy.data.objects.keys())

    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}

    new = bpy.context.view_layer.objects.active
    assert new is not obj and new.name == f"{obj.name}_remeshed"
    assert set(bpy.data.objects.keys()) - names_before == {new.name}
    assert set(new.users_collection) == set(obj.users_collection)
    float32.assert_close(new.matrix_world, obj.matrix_world)
    assert _fingerprint(obj.data) == before  # positions and faces of the original unchanged
    v1, f1 = conversion.read_positions(new.data), conversion.read_triangles(new.data)
    assert abs(len(v1) - target) <= COUNT_TOLERANCE_RATIO * target, (len(v1), target)
    _assert_manifold(native, conversion, v1, f1)
    # cow and fandisk: 1 component, no boundary, genus 0; mushroom: 1 component, 1 loop
    assert native.mesh_stats(v1, f1)["topology"] == native.mesh_stats(v0, f0)["topology"]


# -- 2. painted density on the cow ------------------------------------------------------------

# Measured with target 1500 (seeds 42, 7, 1), output vertices per unit area, each output vertex
# taking the density weight of its nearest input vertex, areas being the input's vertex areas:
#   painted:   head (weight 1) 4119-4327, body (weight 0) 1120-1150, ratio 3.58-3.86
#   unpainted: head 2445-2679, body 1367-1400, ratio 1.75-1.96  (painted / unpainted 1.83-2.18)
# The input itself is 3.71x denser on the head, and uniform sampling does not wash that out:
# at the input's count (2904) the ratios are 3.90-3.96 painted and 2.97-3.05 unpainted, so
# there the 2x bound would hold without painting. 1500 vertices make the painting's effect
# visible in the ratio, and the second bound checks the effect itself.
DENSITY_TARGET = 1500
PAINTED_OVER_UNPAINTED_MIN = 2.0
PAINTED_GAIN_MIN = 1.5  # painted ratio / unpainted ratio; measured 1.83-2.18


@requires_remesh
def test_painted_density_group_puts_more_vertices_on_the_cows_head(addon, api, conversion):
    obj = _open_active("cow")
    assert bpy.context.scene.esr_settings.density_group == "density"
    v0, f0 = conversion.read_positions(obj.data), conversion.read_triangles(obj.data)
    weights = conversion.read_vertex_weights(obj, obj.data, "density")
    corner = v0[f0]
    face_area = 0.5 * np.linalg.norm(np.cross(corner[:, 1] - corner[:, 0],
                                              corner[:, 2] - corner[:, 0]), axis=1)
    vertex_area = np.bincount(f0.ravel(), np.repeat(face_area, 3), len(v0)) / 3.0
    inside, outside = weights == 1.0, weights == 0.0

    def head_over_body(group):
        new = api.remesh_object(obj, target_vertices=DENSITY_TARGET, density_group=group,
                                random_seed=42)
        nearest, _ = _nearest(conversion.read_positions(new.data), v0)
        head = inside[nearest].sum() / vertex_area[inside].sum()
        body = outside[nearest].sum() / vertex_area[outside].sum()
        return head / body

    painted, unpainted = head_over_body("density"), head_over_body("")
    assert painted >= PAINTED_OVER_UNPAINTED_MIN, (painted, unpainted)
    assert painted >= PAINTED_GAIN_MIN * unpainted, (painted, unpainted)


# -- 3. marked sharp edges on the fandisk ----------------------------------------------------

@requires_remesh
def test_marked_sharp_edges_of_the_fandisk_are_followed(addon, conversion):
    obj = _open_active("fandisk")
    v0 = conversion.read_positions(obj.data)
    sharp = conversion.read_sharp_edges(obj.data)
    assert len(sharp) > 100
    diag = float(np.linalg.norm(np.ptp(v0, axis=0)))
    _set_target(len(v0))
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    new = bpy.context.view_layer.objects.active
    v1, e1 = conversion.read_positions(new.data), conversion.read_edges(new.data)
    exact = ON_CURVE_TOL_OVER_DIAG * diag

    # corners (22 where 3 sharp edges meet, 2 chain ends, 1 turn > 45 deg) are output vertices
    corners, degree = _curve_corners(v0, sharp)
    assert np.count_nonzero(degree >= 3) > 0
    _, corner_distance = _nearest(v0[corners], v1)
    assert corner_distance.max() <= exact, corner_distance.max() / diag  # measured 0

    # the output edges whose two ends lie on the marked edges trace the curves
    on_curve = _segment_distances(v1, v0[sharp[:, 0]], v0[sharp[:, 1]]).min(axis=1) <= exact
    traced = e1[on_curve[e1[:, 0]] & on_curve[e1[:, 1]]]
    a, b = v1[traced[:, 0]], v1[traced[:, 1]]
    # Such an edge is a chord of a curve turning by < CORNER_TURN_DEG between its ends, so
    # it stays within (L/2) tan(theta/2) of it; on straight runs it lies on the curve.
    chord_tol = np.maximum(0.5 * np.linalg.norm(b - a, axis=1)
                           * math.tan(math.radians(CORNER_TURN_DEG) / 2.0), exact)
    t = np.linspace(0.0, 1.0, SAMPLES_PER_SHARP_EDGE)[None, :, None]
    samples = (v0[sharp[:, 0], None] * (1.0 - t) + v0[sharp[:, 1], None] * t).reshape(-1, 3)
    distance = _segment_distances(samples, a, b)
    followed = (distance <= chord_tol[None, :]).any(axis=1)
    # Measured over 4942 samples: distance to the nearest traced edge median 7.5e-6, 99th
    # percentile 5.6e-4, max 1.47e-3 of the bbox diagonal (a chord across a 22.6 deg bend;
    # the mean edge is 1.4e-2); 1e-6 of the diagonal holds at corners and curve vertices only.
    assert followed.all(), (f"{np.count_nonzero(~followed)} of {len(samples)} points on marked "
                            f"edges are off the output's edges, worst "
                            f"{distance.min(axis=1).max() / diag:.2e} of the bbox diagonal")


# -- 4. bad input on a sample keeps the scene unchanged ---------------------------------------

def _flip_first_face(obj):
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    bm.faces.ensure_lookup_table()
    bm.faces[0].normal_flip()
    bm.to_mesh(obj.data)
    bm.free()
    obj.data.update()


@pytest.mark.parametrize("sample, spoil, message", [
    ("cow", lambda obj: setattr(bpy.context.scene.esr_settings, "density_group", "missing"),
     "has no vertex group 'missing'"),
    ("open_mushroom", _flip_first_face, "orientation"),
], ids=["cow-missing-density-group", "mushroom-one-face-flipped"])
def test_bad_input_on_a_sample_reports_error_and_changes_nothing(sample, spoil, message, addon):
    obj = _open_active(sample)
    spoil(obj)
    before, objects_before = _fingerprint(obj.data), _scene_snapshot()
    with pytest.raises(RuntimeError, match=f"Cannot remesh '{obj.name}': .*{message}"):
        bpy.ops.object.explicit_remesh()
    assert _scene_snapshot() == objects_before
    assert _fingerprint(obj.data) == before
