#!/usr/bin/env python3
"""Builds the installable add-on: dist/explicit_remesh-<version>.zip.

    python3 build_addon.py            # any python3; needs cmake, a C++ compiler and blender

1. configures and builds the esr_native module in Release into build-addon/, against the
   Python that Blender runs (scripts/blender_python.sh), without the tests, with RUNPATH
   $ORIGIN so it finds the libOpenMeshCore bundled beside it;
2. stages addon/ + the module + a copy of libOpenMeshCore.so.9.0 (and OpenMesh's license) in
   build-addon/staging/explicit_remesh/;
3. zips the staging folder into dist/ with `explicit_remesh/` as the top folder, which both
   Blender 3.x (Install add-on) and 4.2+ (Install from Disk) accept.

The version is bl_info["version"] of addon/__init__.py; blender_manifest.toml must agree.
Every step stops at the first failure; no tracked file is written.
"""
import ast
import os
import pathlib
import re
import shutil
import subprocess
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent
ADDON_SRC = ROOT / "addon"
BUILD_DIR = ROOT / "build-addon"
STAGING = BUILD_DIR / "staging"
DIST = ROOT / "dist"
PACKAGE = "explicit_remesh"                 # the add-on's folder (and 4.2 extension id)
OPENMESH_SONAME = "libOpenMeshCore.so.9.0"  # NEEDED by esr_native, shipped beside it
MODULE_GLOB = "esr_native.cpython-*.so"
STAGED_SUFFIXES = {".py", ".toml"}         # what is copied from addon/


class BuildError(RuntimeError):
    pass


def addon_version(addon_dir=ADDON_SRC):
    """bl_info["version"] as "X.Y.Z", read without importing bpy; checks the manifest agrees."""
    tree = ast.parse((addon_dir / "__init__.py").read_text(encoding="utf-8"))
    bl_info = None
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "bl_info" for t in node.targets):
            bl_info = ast.literal_eval(node.value)
    if not bl_info or "version" not in bl_info:
        raise BuildError(f"{addon_dir / '__init__.py'}: no literal bl_info with a version")
    version = ".".join(str(int(x)) for x in bl_info["version"])
    manifest_version = manifest_field(addon_dir / "blender_manifest.toml", "version")
    if manifest_version != version:
        raise BuildError(f"version mismatch: bl_info says {version}, blender_manifest.toml "
                         f"says {manifest_version}; change both together")
    return version


def manifest_field(path, key):
    """A top-level string field of a TOML file (tomllib is not in every python3)."""
    for line in path.read_text(encoding="utf-8").splitlines():
        m = re.match(rf'^\s*{re.escape(key)}\s*=\s*"([^"]*)"\s*(#.*)?$', line)
        if m:
            return m.group(1)
    raise BuildError(f"{path}: no {key} = \"...\" line")


def run(cmd, **kwargs):
    print("build_addon: $", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run([str(c) for c in cmd], check=True, **kwargs)


def blender_python():
    out = subprocess.run(["bash", str(ROOT / "scripts" / "blender_python.sh")], check=True,
                         stdout=subprocess.PIPE, text=True).stdout.strip()
    if not out or not os.access(out, os.X_OK):
        raise BuildError(f"scripts/blender_python.sh gave no interpreter ({out!r})")
    return out


def cached_generator(build_dir):
    cache = build_dir / "CMakeCache.txt"
    if cache.exists():
        for line in cache.read_text(encoding="utf-8", errors="replace").splitlines():
            if line.startswith("CMAKE_GENERATOR:INTERNAL="):
                return line.split("=", 1)[1]
    return None


def configure_and_build(python):
    BUILD_DIR.mkdir(exist_ok=True)
    # build-addon/ is not in the tracked .gitignore: ignore it from inside.
    (BUILD_DIR / ".gitignore").write_text("*\n", encoding="utf-8")
    generator = cached_generator(BUILD_DIR)
    if generator is None:
        generator = "Ninja" if shutil.which("ninja") else "Unix Makefiles"
    run(["cmake", "-S", ROOT, "-B", BUILD_DIR, "-G", generator,
         "-DCMAKE_BUILD_TYPE=Release",
         "-DESR_BUILD_TESTS=OFF",
         "-DESR_BUILD_PYTHON=ON",
         f"-DPython_EXECUTABLE={python}",
         # The module looks for libOpenMeshCore beside itself first.
         "-DCMAKE_BUILD_RPATH=$ORIGIN",
         "-DCMAKE_INSTALL_RPATH=$ORIGIN"])
    jobs = os.environ.get("ESR_BUILD_JOBS", "2")
    run(["cmake", "--build", BUILD_DIR, "--target", "esr_native", "--parallel", jobs])
    modules = sorted((BUILD_DIR / "python").glob(MODULE_GLOB))
    if len(modules) != 1:
        raise BuildError(f"expected one {MODULE_GLOB} in {BUILD_DIR / 'python'}, "
                         f"found {[m.name for m in modules]}")
    return modules[0]


def dynamic_section(path):
    """(NEEDED list, RUNPATH or RPATH string) of an ELF file, from readelf -d."""
    out = subprocess.run(["readelf", "-d", str(path)], check=True, stdout=subprocess.PIPE,
                         text=True).stdout
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out)
    runpath = re.findall(r"\((?:RUNPATH|RPATH)\)\s+Library r(?:un)?path: \[([^\]]*)\]", out)
    return needed, (runpath[0] if runpath else None)


def find_library(module, soname):
    """The file the dynamic loader resolves `soname` to for `module`, from ldd."""
    out = subprocess.run(["ldd", str(module)], check=True, stdout=subprocess.PIPE,
                         text=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if parts and parts[0] == soname and "=>" in parts and parts[-2] != "not":
            return pathlib.Path(parts[parts.index("=>") + 1]).resolve()
    raise BuildError(f"ldd {module}: {soname} not found:\n{out}")


def check_module(module):
    needed, runpath = dynamic_section(module)
    if runpath != "$ORIGIN":
        raise BuildError(f"{module.name}: RUNPATH is {runpath!r}, expected '$ORIGIN'")
    if OPENMESH_SONAME not in needed:
        raise BuildError(f"{module.name} does not need {OPENMESH_SONAME} (needs {needed})")


def stage(module, library):
    target = STAGING / PACKAGE
    if STAGING.exists():
        shutil.rmtree(STAGING)
    target.mkdir(parents=True)
    for src in sorted(ADDON_SRC.iterdir()):
        if src.is_file() and src.suffix in STAGED_SUFFIXES:
            shutil.copy2(src, target / src.name)
    shutil.copy2(module, target / module.name)
    shutil.copyfile(library, target / OPENMESH_SONAME)
    os.chmod(target / OPENMESH_SONAME, 0o755)
    licenses = target / "licenses"
    # OpenMesh is BSD-3-Clause: its notice travels with the copy (runtime package first).
    for package_doc in sorted(pathlib.Path("/usr/share/doc").glob("libopenmesh*"), reverse=True):
        copyright_file = package_doc / "copyright"
        if copyright_file.is_file():
            licenses.mkdir(exist_ok=True)
            shutil.copyfile(copyright_file, licenses / "OpenMesh.txt")
            break
    return target


def write_zip(staged, version):
    DIST.mkdir(exist_ok=True)
    out = DIST / f"{PACKAGE}-{version}.zip"
    partial = out.with_suffix(".zip.partial")
    with zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for path in sorted(staged.rglob("*")):
            if path.is_dir() or "__pycache__" in path.parts:
                continue
            info = zipfile.ZipInfo(f"{PACKAGE}/{path.relative_to(staged).as_posix()}",
                                   date_time=(2024, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = ((0o755 if path.suffix == ".so" or ".so." in path.name
                                   else 0o644) | 0o100000) << 16
            zf.writestr(info, path.read_bytes())
    partial.replace(out)
    return out


def main():
    version = addon_version()
    python = blender_python()
    print(f"build_addon: Explicit Remesh {version}, Blender's Python {python}", flush=True)
    module = configure_and_build(python)
    check_module(module)
    library = find_library(module, OPENMESH_SONAME)
    staged = stage(module, library)
    # The staged module must resolve the staged library, not the system one.
    resolved = find_library(staged / module.name, OPENMESH_SONAME)
    if resolved != (staged / OPENMESH_SONAME).resolve():
        raise BuildError(f"staged module resolves {OPENMESH_SONAME} to {resolved}")
    out = write_zip(staged, version)
    print(f"build_addon: wrote {out} ({out.stat().st_size / 1e6:.1f} MB)")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (BuildError, subprocess.CalledProcessError, OSError) as exc:
        print(f"build_addon: error: {exc}", file=sys.stderr)
        sys.exit(1)
