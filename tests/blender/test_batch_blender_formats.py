"""esr-batch on the formats only Blender reads: each .blend, .glb and .fbx file runs in a
Blender of its own (addon/batch_remesh.py in file mode, found by build/bin/esr-batch), next to
a core format in the same batch; the results open in Blender with their meshes remeshed and
the .blend's objects kept by name."""
import json
import os
import pathlib
import shutil
import subprocess

import bpy
import pytest

import blender_process
import source_files

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))
TARGET = 300
# How far a result's count may be from the target: the cow sample (2904 vertices, its creases
# and boundary-free surface) came out with 357 for 300 in Blender 3.4.1 (seed 3), the icosphere
# within 1 %. The count itself is the core's promise, tested there; here, that each file was
# remeshed to about the target.
COUNT_TOLERANCE_RATIO = 0.25

batch = source_files.load("esr_batch_remesh_formats", "addon/batch_remesh.py")

pytestmark = pytest.mark.skipif(
    blender_process.IS_MODULE,
    reason="esr-batch starts Blender programs (`blender -b`); the bpy module has none")


@pytest.fixture
def library(tmp_path):
    folder = tmp_path / "library"
    folder.mkdir()
    shutil.copy(ROOT / "blend_samples" / "cow.blend", folder / "cow.blend")
    batch.clear_scene()
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=4)
    bpy.context.active_object.name = "ball"
    bpy.ops.object.shade_smooth()  # glTF keeps the vertices of a smooth mesh shared
    for suffix in (".glb", ".fbx", ".obj"):
        batch._call("export", suffix, folder / f"ball{suffix}")
    return folder


def meshes_in_blend(path):
    with bpy.data.libraries.load(str(path)) as (source, target):
        target.objects = list(source.objects)
    return {o.name: len(o.data.vertices) for o in target.objects if o.type == 'MESH'}


def imported_vertices(path):
    batch.clear_scene()
    objects = batch.import_file(path)
    return sum(len(o.data.vertices) for o in objects)


def gltf_import_error(path):
    """Why this Blender cannot import glTF, or None (Debian's 3.4 importer uses numpy.bool,
    which Debian 12's numpy 1.24 no longer has)."""
    try:
        imported_vertices(path)
        return None
    except (RuntimeError, AttributeError) as exc:
        return str(exc).strip().splitlines()[0]


def test_blender_formats_run_in_blender_beside_the_core_formats(library, tmp_path):
    gltf_error = gltf_import_error(library / "ball.glb")
    out = tmp_path / "out"
    env = dict(os.environ, ESR_BLENDER=bpy.app.binary_path)
    proc = subprocess.run([str(BUILD / "bin" / "esr-batch"), str(library), str(out),
                           "--workers", "2", "--target-vertices", str(TARGET), "--seed", "3"],
                          env=env, capture_output=True, text=True,
                          timeout=blender_process.TIMEOUT_S)
    records = {pathlib.Path(r["input"]).name: r
               for r in map(json.loads, (out / "manifest.jsonl").read_text().splitlines())}
    assert set(records) == {"cow.blend", "ball.glb", "ball.fbx", "ball.obj"}
    expected_files = ["ball.fbx", "ball.glb", "ball.obj", "cow.blend", "manifest.jsonl"]
    if gltf_error is not None:  # the file fails, with the importer's reason, and only it
        assert proc.returncode == 1, proc.stdout + proc.stderr
        glb = records.pop("ball.glb")
        assert glb["status"] == "failed" and "batch_remesh: ball.glb: " in glb["message"], glb
        expected_files.remove("ball.glb")
    else:
        assert proc.returncode == 0, proc.stdout + proc.stderr
    for name, record in records.items():
        assert record["status"] == "ok", record
        assert abs(record["vertices_after"] - TARGET) <= COUNT_TOLERANCE_RATIO * TARGET, record
    assert set(records["cow.blend"]["quality_after"]) == {"cow"}  # one entry per object
    cow = meshes_in_blend(out / "cow.blend")
    assert cow == {"cow": records["cow.blend"]["vertices_after"]}
    for suffix in (".glb", ".fbx"):
        if f"ball{suffix}" in records:
            vertices = records[f"ball{suffix}"]["vertices_after"]
            assert imported_vertices(out / f"ball{suffix}") == vertices
    assert sorted(p.name for p in out.iterdir()) == expected_files
