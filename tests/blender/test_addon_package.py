"""The built zip (dist/explicit_remesh-<version>.zip, from `python3 build_addon.py`): its
layout and manifest, an install into a fresh profile in a separate Blender of the same kind
and version as this one, the cow sample remeshed there, and the batch script.

The zip holds one build per CPython ABI (build_addon.REQUIRED_BUILDS); the separate Blender
must load the one for its Python, with the libraries bundled beside it. It is installed as a
user would: Preferences > Install on 3.x, `blender --command extension install-file` for the
4.2+ program, bpy.ops.extensions.package_install_files for the 4.2+ module (which has no
command line). BLENDER_USER_* point at temporary folders: this process has already loaded
build/python's esr_native and the system libOpenMeshCore, so only a fresh process shows which
library the installed add-on really loads.
"""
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

import blender_process
import source_files

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))
PACKAGE = "explicit_remesh"
# The cow sample remeshed by the installed add-on, with its density group: the operator's count
# is within this ratio of the target (measured in each of Blender 3.4.1, 4.3.2, 4.5.18 and
# 5.2.4: 2008 for 2000, 1506 for 1500, +0.4 %).
COW_TARGETS = (2000, 1500)
COUNT_TOLERANCE_RATIO = 0.02

sys.path.insert(0, str(BUILD / "python"))
import esr_native  # noqa: E402

requires_remesh = pytest.mark.skipif(not hasattr(esr_native, "remesh"),
                                     reason="esr_native.remesh() is not built yet")


build_addon = source_files.load("esr_build_addon", "build_addon.py")
batch = source_files.load("esr_batch_remesh", "addon/batch_remesh.py")
THIS_ABI = f"cp{sys.version_info[0]}{sys.version_info[1]}"


@pytest.fixture(scope="session")
def zip_path():
    path = ROOT / "dist" / f"{PACKAGE}-{build_addon.addon_version()}.zip"
    assert path.exists(), f"{path} is missing: run `python3 build_addon.py` first"
    return path


def profile_env(root):
    """A fresh Blender profile under `root`: add-ons, extensions and preferences go there."""
    return {"BLENDER_USER_SCRIPTS": str(root / "scripts"),
            "BLENDER_USER_CONFIG": str(root / "config"),
            "BLENDER_USER_EXTENSIONS": str(root / "extensions")}


def run_script(script, args, env, user_preferences=False):
    return blender_process.run(
        blender_process.script_command(script, args, user_preferences), env)


REPORT_SCRIPT = r"""
import json, pathlib, sys, traceback
import bpy
zip_path, out_path, cow_path, cow_targets, install_here, helper = sys.argv[sys.argv.index("--") + 1:]
sys.path.insert(0, helper)
import blender_install
res = {}
try:
    if install_here == "1":
        res.update(blender_install.install(zip_path))
    package = blender_install.enabled_package()
    loader = package.native_loader
    native = loader.native
    res["module_name"] = package.__name__
    res["package_file"] = package.__file__
    res["native_error"] = loader.error
    res["native_file"] = native.__file__
    res["operator"] = hasattr(bpy.types, "OBJECT_OT_explicit_remesh")
    res["panels"] = [n for n in ("VIEW3D_PT_esr", "VIEW3D_PT_esr_advanced") if hasattr(bpy.types, n)]
    res["maps"] = sorted({l.split()[-1] for l in open("/proc/self/maps") if "libOpenMeshCore" in l})
    res["fields"] = list(native.RemeshOptions.field_names())
    res["scene_settings"] = hasattr(bpy.context.scene, "esr_settings")
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    conversion = package.conversion
    obj = bpy.context.active_object
    stats = native.mesh_stats(conversion.read_positions(obj.data), conversion.read_triangles(obj.data))
    res["stats_vertices"] = stats["vertices"]
    res["poll_mesh"] = bpy.ops.object.explicit_remesh.poll()
    res["has_remesh"] = hasattr(native, "remesh")
    if res["has_remesh"]:
        res["operator_result"] = sorted(bpy.ops.object.explicit_remesh())
        new = bpy.context.view_layer.objects.active
        res["new_object"] = [new.name, len(new.data.vertices)]
        made = package.remesh_object(obj, target_vertices=300)  # explicit_remesh.remesh_object
        res["package_remesh_object"] = len(made.data.vertices)
        # the cow sample with its density group, as a script would remesh it (keywords), then
        # once more with another target, as the redo panel would after an undo
        bpy.ops.wm.open_mainfile(filepath=cow_path)
        cow = bpy.data.objects["cow"]
        bpy.context.view_layer.objects.active = cow
        cow.select_set(True)
        res["cow_density_group"] = bpy.context.scene.esr_settings.density_group
        res["cow"] = []
        for target in map(int, cow_targets.split(",")):
            result = sorted(bpy.ops.object.explicit_remesh(target_vertices=target,
                                                           density_group="density"))
            new = bpy.context.view_layer.objects.active
            res["cow"].append([target, result, len(new.data.vertices)])
            mesh = new.data
            bpy.data.objects.remove(new)
            bpy.data.meshes.remove(mesh)
            cow.select_set(True)
            bpy.context.view_layer.objects.active = cow
    res["disable"] = blender_install.disable()
    res["operator_after_disable"] = hasattr(bpy.types, "OBJECT_OT_explicit_remesh")
    res["panel_after_disable"] = hasattr(bpy.types, "VIEW3D_PT_esr")
except BaseException:
    res["exception"] = traceback.format_exc()
with open(out_path, "w") as fh:
    json.dump(res, fh)
"""


def install_with_command_line(zip_path, env):
    """`blender --command extension install-file -r user_default -e ZIP`, as the manual says."""
    proc = blender_process.run(blender_process.program_command(
        ["--command", "extension", "install-file", "-r", blender_process.EXTENSION_REPO, "-e",
         zip_path]), env)
    assert proc.returncode == 0, proc.stdout
    return proc


@pytest.fixture(scope="session")
def installed(zip_path, tmp_path_factory):
    """Installs and enables the zip in a fresh profile, then reports from inside that Blender;
    returns (report dict, profile dir)."""
    root = tmp_path_factory.mktemp("profile")
    env = profile_env(root)
    install_here = "1"
    if blender_process.HAS_EXTENSIONS and not blender_process.IS_MODULE:
        install_with_command_line(zip_path, env)
        install_here = "0"
    script = root / "report.py"
    script.write_text(REPORT_SCRIPT)
    out = root / "report.json"
    proc = run_script(script, [zip_path, out, ROOT / "blend_samples" / "cow.blend",
                               ",".join(map(str, COW_TARGETS)),
                               install_here, ROOT / "scripts"], env,
                      user_preferences=install_here == "0")
    assert out.exists(), f"Blender wrote no report (exit {proc.returncode}):\n{proc.stdout}"
    report = json.loads(out.read_text())
    assert "exception" not in report, report["exception"] + proc.stdout
    return report, root


def installed_folder(report, root):
    """The installed package's folder, which must be inside the fresh profile."""
    folder = pathlib.Path(report["package_file"]).resolve().parent
    assert folder.name == PACKAGE and root.resolve() in folder.parents, folder
    return folder


def readelf_dynamic(path):
    out = subprocess.run(["readelf", "-d", str(path)], check=True, stdout=subprocess.PIPE,
                         text=True).stdout
    runpath = re.findall(r"\((RUNPATH|RPATH)\)\s+Library r(?:un)?path: \[([^\]]*)\]", out)
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out)
    return runpath, needed


def bundle_info(zf, tag):
    return json.loads(zf.read(f"{PACKAGE}/{tag}/bundle.json").decode())


# -- the zip --------------------------------------------------------------------------------

def test_zip_has_one_top_folder_with_a_build_per_abi(zip_path):
    with zipfile.ZipFile(zip_path) as zf:
        names = zf.namelist()
        infos = {tag: bundle_info(zf, tag) for tag in build_addon.REQUIRED_BUILDS}
    assert all(n.startswith(f"{PACKAGE}/") for n in names)
    files = {n.split("/", 1)[1] for n in names}
    for required in ("__init__.py", "blender_manifest.toml", "native_loader.py", "properties.py",
                     "operators.py", "panels.py", "conversion.py", "api.py", "batch_remesh.py"):
        assert required in files, required
    assert set(build_addon.REQUIRED_BUILDS) == {"cp311", "cp313"}
    for tag, info in infos.items():
        assert info["abi"] == tag
        assert re.fullmatch(rf"esr_native\.cpython-{tag[2:]}-x86_64-linux-gnu\.so", info["module"])
        assert f"{tag}/{info['module']}" in files
        assert any(lib.startswith("libOpenMeshCore.so.") for lib in info["libraries"]), info
        for lib in info["libraries"]:
            assert f"{tag}/{lib}" in files and f"{tag}/licenses/{lib}.txt" in files, lib
    # nothing of one build at the top or in another's folder
    assert not [f for f in files if ".so" in f and "/" not in f]
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)


def test_each_build_needs_only_its_bundle_and_system_libraries(zip_path, tmp_path):
    with zipfile.ZipFile(zip_path) as zf:
        zf.extractall(tmp_path)
        infos = {tag: bundle_info(zf, tag) for tag in build_addon.REQUIRED_BUILDS}
    for tag, info in infos.items():
        folder = tmp_path / PACKAGE / tag
        runpath, needed = readelf_dynamic(folder / info["module"])
        assert runpath == [("RUNPATH", "$ORIGIN")], tag
        for elf in [info["module"], *info["libraries"]]:
            _, needed = readelf_dynamic(folder / elf)
            foreign = [s for s in needed if s not in info["libraries"]
                       and not build_addon.SYSTEM_LIBRARY.match(s)]
            assert foreign == [], (tag, elf)
        assert set(info["requires"]) <= set(build_addon.SYMBOL_FAMILIES)
        assert "GLIBC" in info["requires"], info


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


@pytest.mark.skipif(not blender_process.HAS_EXTENSIONS or blender_process.IS_MODULE,
                    reason="`blender --command extension validate` needs the 4.2+ program")
def test_blender_validates_the_zip_as_an_extension(zip_path):
    proc = blender_process.run(blender_process.program_command(
        ["--command", "extension", "validate", zip_path]))
    assert proc.returncode == 0 and "Success" in proc.stdout, proc.stdout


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
    if "install" in report:
        assert report["install"] == ["FINISHED"] and report["enable"] == ["FINISHED"]
    expected_name = (f"bl_ext.{blender_process.EXTENSION_REPO}.{PACKAGE}"
                     if blender_process.HAS_EXTENSIONS else PACKAGE)
    assert report["module_name"] == expected_name
    installed_folder(report, root)
    assert report["native_error"] is None
    assert report["operator"] and report["scene_settings"] and report["poll_mesh"]
    assert report["panels"] == ["VIEW3D_PT_esr", "VIEW3D_PT_esr_advanced"]
    assert report["fields"] == list(esr_native.RemeshOptions.field_names())


def test_installed_module_is_this_pythons_build_with_its_bundled_openmesh(installed):
    report, root = installed
    build = installed_folder(report, root) / THIS_ABI
    module = pathlib.Path(report["native_file"]).resolve()
    assert module.parent == build
    info = json.loads((build / "bundle.json").read_text())
    (openmesh,) = [lib for lib in info["libraries"] if lib.startswith("libOpenMeshCore")]
    assert report["maps"] == [str(build / openmesh)]  # and not /usr/lib's copy
    runpath, needed = readelf_dynamic(module)
    assert runpath == [("RUNPATH", "$ORIGIN")]
    assert openmesh in needed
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


@requires_remesh
def test_installed_operator_remeshes_the_cow_with_its_density_group(installed):
    report, _ = installed
    assert report["cow_density_group"] == "density"
    assert [target for target, _, _ in report["cow"]] == list(COW_TARGETS)
    for target, result, vertex_count in report["cow"]:
        assert result == ["FINISHED"]
        assert abs(vertex_count - target) <= COUNT_TOLERANCE_RATIO * target, report["cow"]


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
    return run_script(script, [in_dir, out_dir, "--target-vertices", target], env)


def _file_lines(stdout):
    return [line for line in stdout.splitlines() if line.startswith("ball.")]


def test_batch_script_reports_one_line_per_file(installed, batch_input, tmp_path):
    """From the installed folder (the script finds the module beside itself)."""
    report, root = installed
    script = installed_folder(report, root) / "batch_remesh.py"
    proc = _run_batch(script, batch_input, tmp_path / "out", profile_env(root))
    lines = _file_lines(proc.stdout)
    assert sorted(line.split(":")[0] for line in lines) == ["ball.obj", "ball.ply", "ball.stl"]
    if hasattr(esr_native, "remesh"):
        assert proc.returncode == 0, proc.stdout
    else:  # every file fails the same honest way, and the exit status says so
        assert proc.returncode == 1, proc.stdout
        assert all("FAILED: RemeshError" in line and "no remesh()" in line for line in lines)


def test_batch_script_rejects_bad_arguments(installed, tmp_path):
    report, root = installed
    script = installed_folder(report, root) / "batch_remesh.py"
    empty = tmp_path / "empty"
    empty.mkdir()
    proc = _run_batch(script, empty, tmp_path / "out", profile_env(root))
    assert proc.returncode == 2 and "no .obj/.ply/.stl files" in proc.stdout
    proc = run_script(script, [empty, tmp_path / "out", "--set", "nope=1"], profile_env(root))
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
