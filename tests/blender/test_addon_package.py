"""The built zip (dist/explicit_remesh-<version>.zip, from `python3 build_addon.py`): its
layout and manifest, an install into a fresh profile in a separate Blender, and the batch
script.

The install runs in its own `blender -b` with BLENDER_USER_SCRIPTS and BLENDER_USER_CONFIG
pointing at temporary folders: this process has already loaded build/python's esr_native and
the system libOpenMeshCore, so only a fresh process shows which library the installed add-on
really loads.
"""
import importlib.util
import json
import os
import pathlib
import re
import subprocess
import sys
import tomllib
import zipfile

import bpy
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))
PACKAGE = "explicit_remesh"
OPENMESH = "libOpenMeshCore.so.9.0"
BLENDER_TIMEOUT_S = 600  # a whole Blender run, remeshing included; generous for 2 cores

sys.path.insert(0, str(BUILD / "python"))
import esr_native  # noqa: E402

requires_remesh = pytest.mark.skipif(not hasattr(esr_native, "remesh"),
                                     reason="esr_native.remesh() is not built yet")


def _load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


build_addon = _load("esr_build_addon", ROOT / "build_addon.py")
batch = _load("esr_batch_remesh", ROOT / "addon" / "batch_remesh.py")


@pytest.fixture(scope="session")
def zip_path():
    path = ROOT / "dist" / f"{PACKAGE}-{build_addon.addon_version()}.zip"
    assert path.exists(), f"{path} is missing: run `python3 build_addon.py` first"
    return path


def run_blender(args, env_extra=None, timeout=BLENDER_TIMEOUT_S):
    env = dict(os.environ)
    env.update(env_extra or {})
    cmd = [bpy.app.binary_path, "-b", "--factory-startup", "-noaudio", *map(str, args)]
    return subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout)


def profile_env(root):
    return {"BLENDER_USER_SCRIPTS": str(root / "scripts"),
            "BLENDER_USER_CONFIG": str(root / "config")}


INSTALL_SCRIPT = r'''
import json, sys, traceback
import bpy
zip_path, out_path = sys.argv[sys.argv.index("--") + 1:]
res = {}
try:
    res["install"] = sorted(bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True))
    res["enable"] = sorted(bpy.ops.preferences.addon_enable(module="explicit_remesh"))
    import explicit_remesh
    from explicit_remesh import native_loader
    native = native_loader.native
    res["package_file"] = explicit_remesh.__file__
    res["native_error"] = native_loader.error
    res["native_file"] = native.__file__
    res["operator"] = hasattr(bpy.types, "OBJECT_OT_explicit_remesh")
    res["panels"] = [n for n in ("VIEW3D_PT_esr", "VIEW3D_PT_esr_advanced") if hasattr(bpy.types, n)]
    res["maps"] = sorted({l.split()[-1] for l in open("/proc/self/maps") if "libOpenMeshCore" in l})
    res["fields"] = list(native.RemeshOptions.field_names())
    res["scene_settings"] = hasattr(bpy.context.scene, "esr_settings")
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    from explicit_remesh import conversion
    obj = bpy.context.active_object
    stats = native.mesh_stats(conversion.read_positions(obj.data), conversion.read_triangles(obj.data))
    res["stats_vertices"] = stats["vertices"]
    res["poll_mesh"] = bpy.ops.object.explicit_remesh.poll()
    res["has_remesh"] = hasattr(native, "remesh")
    if res["has_remesh"]:
        res["operator_result"] = sorted(bpy.ops.object.explicit_remesh())
        new = bpy.context.view_layer.objects.active
        res["new_object"] = [new.name, len(new.data.vertices)]
        res["package_remesh_object"] = len(explicit_remesh.remesh_object(obj, target_vertices=300).data.vertices)
    res["disable"] = sorted(bpy.ops.preferences.addon_disable(module="explicit_remesh"))
    res["operator_after_disable"] = hasattr(bpy.types, "OBJECT_OT_explicit_remesh")
    res["panel_after_disable"] = hasattr(bpy.types, "VIEW3D_PT_esr")
except BaseException:
    res["exception"] = traceback.format_exc()
with open(out_path, "w") as fh:
    json.dump(res, fh)
'''


@pytest.fixture(scope="session")
def installed(zip_path, tmp_path_factory):
    """Installs and enables the zip in a fresh profile; returns (report dict, profile dir)."""
    root = tmp_path_factory.mktemp("profile")
    script = root / "install.py"
    script.write_text(INSTALL_SCRIPT)
    out = root / "report.json"
    proc = run_blender(["--python", script, "--", zip_path, out], profile_env(root))
    assert out.exists(), f"Blender wrote no report (exit {proc.returncode}):\n{proc.stdout}"
    report = json.loads(out.read_text())
    assert "exception" not in report, report["exception"] + proc.stdout
    return report, root


def readelf_dynamic(path):
    out = subprocess.run(["readelf", "-d", str(path)], check=True, stdout=subprocess.PIPE,
                         text=True).stdout
    runpath = re.findall(r"\((RUNPATH|RPATH)\)\s+Library r(?:un)?path: \[([^\]]*)\]", out)
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out)
    return runpath, needed


# -- the zip --------------------------------------------------------------------------------

def test_zip_has_one_top_folder_with_module_and_library(zip_path):
    names = zipfile.ZipFile(zip_path).namelist()
    assert all(n.startswith(f"{PACKAGE}/") for n in names)
    files = {n.split("/", 1)[1] for n in names}
    for required in ("__init__.py", "blender_manifest.toml", "native_loader.py", "properties.py",
                     "operators.py", "panels.py", "conversion.py", "api.py", "batch_remesh.py",
                     OPENMESH):
        assert required in files, required
    modules = [f for f in files if re.fullmatch(r"esr_native\.cpython-311-x86_64-linux-gnu\.so", f)]
    assert len(modules) == 1
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)


def test_manifest_is_a_valid_extension_manifest(zip_path):
    with zipfile.ZipFile(zip_path) as zf:
        manifest = tomllib.loads(zf.read(f"{PACKAGE}/blender_manifest.toml").decode())
    for key in ("schema_version", "id", "name", "tagline", "version", "type", "maintainer",
                "license", "blender_version_min"):
        assert key in manifest, key
    assert manifest["id"] == PACKAGE and manifest["type"] == "add-on"
    assert manifest["blender_version_min"] == "4.2.0"
    assert manifest["platforms"] == ["linux-x64"]
    assert manifest["license"] == ["SPDX:GPL-3.0-or-later"]
    assert re.fullmatch(r"\d+\.\d+\.\d+", manifest["version"])
    tagline = manifest["tagline"]
    assert len(tagline) <= 64 and (tagline[-1].isalnum() or tagline[-1] in ")]}")
    assert zip_path.name == f"{PACKAGE}-{manifest['version']}.zip"


def test_version_has_one_source(tmp_path):
    """build_addon reads bl_info and refuses a manifest that disagrees."""
    assert build_addon.addon_version() == build_addon.manifest_field(
        ROOT / "addon" / "blender_manifest.toml", "version")
    copy = tmp_path / "addon"
    copy.mkdir()
    (copy / "__init__.py").write_text((ROOT / "addon" / "__init__.py").read_text())
    (copy / "blender_manifest.toml").write_text('version = "9.9.9"\n')
    with pytest.raises(build_addon.BuildError, match="version mismatch"):
        build_addon.addon_version(copy)


# -- installed into a fresh profile ---------------------------------------------------------

def test_install_registers_the_operator_and_panels(installed):
    report, root = installed
    assert report["install"] == ["FINISHED"] and report["enable"] == ["FINISHED"]
    addon_dir = root / "scripts" / "addons" / PACKAGE
    assert pathlib.Path(report["package_file"]).parent == addon_dir
    assert report["native_error"] is None
    assert report["operator"] and report["scene_settings"] and report["poll_mesh"]
    assert report["panels"] == ["VIEW3D_PT_esr", "VIEW3D_PT_esr_advanced"]
    assert report["fields"] == list(esr_native.RemeshOptions.field_names())


def test_installed_module_loads_the_bundled_openmesh(installed):
    report, root = installed
    addon_dir = (root / "scripts" / "addons" / PACKAGE).resolve()
    module = pathlib.Path(report["native_file"]).resolve()
    assert module.parent == addon_dir
    assert report["maps"] == [str(addon_dir / OPENMESH)]  # and not /usr/lib's copy
    runpath, needed = readelf_dynamic(module)
    assert runpath == [("RUNPATH", "$ORIGIN")]
    assert OPENMESH in needed
    assert report["stats_vertices"] == 162  # the bundled library works


def test_disable_unregisters_everything(installed):
    report, _ = installed
    assert report["disable"] == ["FINISHED"]
    assert not report["operator_after_disable"] and not report["panel_after_disable"]


@requires_remesh
def test_installed_operator_remeshes(installed):
    report, _ = installed
    assert report["operator_result"] == ["FINISHED"]
    name, vertex_count = report["new_object"]
    assert name == "Icosphere_remeshed" and vertex_count > 0
    assert abs(report["package_remesh_object"] - 300) <= 6  # explicit_remesh.remesh_object


# -- batch_remesh.py ------------------------------------------------------------------------

@pytest.fixture
def icosphere():
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3, radius=1.0)
    obj = bpy.context.active_object
    obj.data.calc_loop_triangles()
    return obj


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".stl"])
def test_importers_and_exporters_round_trip(icosphere, tmp_path, suffix):
    path = tmp_path / f"ball{suffix}"
    batch.export_file([icosphere], path)
    assert path.exists() and path.stat().st_size > 0
    batch.clear_scene()
    (obj,) = batch.import_file(path)
    assert len(obj.data.vertices) == 162
    obj.data.calc_loop_triangles()
    assert len(obj.data.loop_triangles) == 320
    world = [obj.matrix_world @ v.co for v in obj.data.vertices]
    assert all(abs(p.length - 1.0) < 1e-4 for p in world)  # still the unit sphere


@pytest.fixture
def batch_input(icosphere, tmp_path):
    in_dir = tmp_path / "in"
    in_dir.mkdir()
    for suffix in (".obj", ".ply", ".stl"):
        batch.export_file([icosphere], in_dir / f"ball{suffix}")
    (in_dir / "notes.txt").write_text("not a mesh")
    return in_dir


def _run_batch(script, in_dir, out_dir, env, target=100):
    return run_blender(["--python", script, "--", in_dir, out_dir, "--target-vertices", target],
                       env)


def _file_lines(stdout):
    return [line for line in stdout.splitlines() if line.startswith("ball.")]


def test_batch_script_reports_one_line_per_file(installed, batch_input, tmp_path):
    """From the installed folder (the script finds the module beside itself)."""
    _, root = installed
    script = root / "scripts" / "addons" / PACKAGE / "batch_remesh.py"
    proc = _run_batch(script, batch_input, tmp_path / "out", profile_env(root))
    lines = _file_lines(proc.stdout)
    assert sorted(line.split(":")[0] for line in lines) == ["ball.obj", "ball.ply", "ball.stl"]
    if hasattr(esr_native, "remesh"):
        assert proc.returncode == 0, proc.stdout
    else:  # every file fails the same honest way, and the exit status says so
        assert proc.returncode == 1, proc.stdout
        assert all("FAILED: RemeshError" in line and "no remesh()" in line for line in lines)


def test_batch_script_rejects_bad_arguments(installed, tmp_path):
    _, root = installed
    script = root / "scripts" / "addons" / PACKAGE / "batch_remesh.py"
    empty = tmp_path / "empty"
    empty.mkdir()
    proc = _run_batch(script, empty, tmp_path / "out", profile_env(root))
    assert proc.returncode == 2 and "no .obj/.ply/.stl files" in proc.stdout
    proc = run_blender(["--python", script, "--", empty, tmp_path / "out", "--set", "nope=1"],
                       profile_env(root))
    assert proc.returncode == 2 and "NAME=VALUE" in proc.stdout


@requires_remesh
def test_batch_script_from_the_repository_remeshes_every_file(batch_input, tmp_path):
    """addon/batch_remesh.py in the source tree uses build-addon/staging."""
    out_dir = tmp_path / "out"
    proc = _run_batch(ROOT / "addon" / "batch_remesh.py", batch_input, out_dir,
                      profile_env(tmp_path / "profile"), target=100)
    assert proc.returncode == 0, proc.stdout
    assert len(_file_lines(proc.stdout)) == 3
    for suffix in (".obj", ".ply", ".stl"):
        batch.clear_scene()
        (obj,) = batch.import_file(out_dir / f"ball{suffix}")
        assert 50 <= len(obj.data.vertices) <= 150, suffix
