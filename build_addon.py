#!/usr/bin/env python3
"""Builds the installable add-on: dist/explicit_remesh-<version>.zip, one zip for linux-x64
that loads in Blender 3.4 and 4.1 to 5.3 (a 3.x add-on and a 4.2+ extension at once).

    python3 build_addon.py          # both builds (this system's, and the other Debian root's
                                    # through scripts/in_root.sh), then the zip
    python3 build_addon.py --build-dir build --root-build-dir build-trixie
                                    # the same from the configured build folders (the tests')
    python3 build_addon.py module [--build-dir build]
                                    # only this system's build, into build-addon/<tag>/bundle
    python3 build_addon.py zip      # only the zip, from the bundles already built

`module` builds the esr_native module (in Release, in build-addon/<tag>/ or in the configured
build folder given; <tag> is the CPython ABI of the Python Blender runs here,
scripts/blender_python.sh: cp311 on Debian 12, cp313 on Debian 13; native/CMakeLists.txt gives
it RUNPATH $ORIGIN), then
copies into build-addon/<tag>/bundle/ the module and every shared library it needs that is not
part of glibc or the GCC runtime (found with readelf and ldd: libOpenMeshCore, whichever
soname this system's OpenMesh has), their licenses, and bundle.json: the ABI, a hash of the
native sources, and the newest glibc and libstdc++ symbol versions the bundle needs.

`zip` stages addon/ and each bundle as explicit_remesh/<tag>/ and zips it with
`explicit_remesh/` as the top folder, which Blender 3.x (Install add-on) and 4.2+ (Install
from Disk, `blender --command extension install-file`) both accept. It refuses a zip without a
build for each ABI in REQUIRED_BUILDS, or with a bundle built from other sources than the
checkout's.

The version is bl_info["version"] of addon/__init__.py; blender_manifest.toml must agree.
Every step stops at the first failure; no tracked file is written.
"""
import argparse
import ast
import hashlib
import json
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
MODULE_GLOB = "esr_native.cpython-*.so"
STAGED_SUFFIXES = {".py", ".toml"}         # what is copied from addon/
# The CPython ABIs of the Blenders the zip is for (the tags of PyPI's bpy wheels): cp311 for
# Blender 4.1-5.0 and Debian 12's 3.4, cp313 for 5.1 and later.
REQUIRED_BUILDS = ("cp311", "cp313")
# Sonames every Linux system provides, as glibc and the GCC runtime: never bundled (a libstdc++
# beside the module would go unused: Blender has loaded the system's under the same soname). Everything else the module needs
# travels with it.
SYSTEM_LIBRARY = re.compile(r"^(libc|libm|libdl|libpthread|librt|libutil|libresolv|ld-linux[-\w]*"
                            r"|libstdc\+\+|libgcc_s)\.so(\.\d+)*$")
NATIVE_SOURCES = ("CMakeLists.txt", "native")  # what the module is built from, for the hash
# glibc and libstdc++ symbol version families, recorded in bundle.json and checked at build.
SYMBOL_FAMILIES = ("GLIBC", "GLIBCXX", "CXXABI")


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


def output(cmd):
    return subprocess.run([str(c) for c in cmd], check=True, stdout=subprocess.PIPE,
                          text=True).stdout


def blender_python():
    out = output(["bash", ROOT / "scripts" / "blender_python.sh"]).strip()
    if not out or not os.access(out, os.X_OK):
        raise BuildError(f"scripts/blender_python.sh gave no interpreter ({out!r})")
    return out


def python_abi_tag(python):
    """ "cp311" for a CPython 3.11 interpreter."""
    return output([python, "-c", "import sys; print('cp%d%d' % sys.version_info[:2])"]).strip()


def source_hash(root=ROOT):
    """sha256 over the paths and contents of the files the module is built from."""
    digest = hashlib.sha256()
    for top in NATIVE_SOURCES:
        base = root / top
        files = [base] if base.is_file() else sorted(p for p in base.rglob("*") if p.is_file())
        for path in files:
            if "__pycache__" in path.parts:
                continue
            digest.update(path.relative_to(root).as_posix().encode() + b"\0")
            digest.update(path.read_bytes())
    return digest.hexdigest()


# -- building this system's module ----------------------------------------------------------

def cached_generator(build_dir):
    cache = build_dir / "CMakeCache.txt"
    if cache.exists():
        for line in cache.read_text(encoding="utf-8", errors="replace").splitlines():
            if line.startswith("CMAKE_GENERATOR:INTERNAL="):
                return line.split("=", 1)[1]
    return None


def configure(python, build_dir):
    """A Release build of the module alone (no tests) in `build_dir`."""
    build_dir.mkdir(parents=True, exist_ok=True)
    # build-addon/ is not in the tracked .gitignore: ignore it from inside.
    (BUILD_DIR / ".gitignore").write_text("*\n", encoding="utf-8")
    generator = cached_generator(build_dir)
    if generator is None:
        generator = "Ninja" if shutil.which("ninja") else "Unix Makefiles"
    run(["cmake", "-S", ROOT, "-B", build_dir, "-G", generator,
         "-DCMAKE_BUILD_TYPE=Release",
         "-DESR_BUILD_TESTS=OFF",
         "-DESR_BUILD_PYTHON=ON",
         f"-DPython_EXECUTABLE={python}"])


def build_target(build_dir, tag):
    """Builds esr_native in the configured `build_dir`; returns the module, which must be
    for the ABI `tag`."""
    if not (build_dir / "CMakeCache.txt").is_file():
        raise BuildError(f"{build_dir} is not a configured build folder")
    jobs = os.environ.get("ESR_BUILD_JOBS", "2")
    run(["cmake", "--build", build_dir, "--target", "esr_native", "--parallel", jobs])
    modules = sorted((build_dir / "python").glob(MODULE_GLOB))
    if len(modules) != 1:
        raise BuildError(f"expected one {MODULE_GLOB} in {build_dir / 'python'}, "
                         f"found {[m.name for m in modules]}")
    if f".cpython-{tag[2:]}-" not in modules[0].name:
        raise BuildError(f"{modules[0]} is not built for Blender's Python ({tag})")
    return modules[0]


def dynamic_section(path):
    """(NEEDED list, RUNPATH or RPATH string) of an ELF file, from readelf -d."""
    out = output(["readelf", "-d", path])
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out)
    runpath = re.findall(r"\((?:RUNPATH|RPATH)\)\s+Library r(?:un)?path: \[([^\]]*)\]", out)
    return needed, (runpath[0] if runpath else None)


def resolved_libraries(elf):
    """{soname: resolved path} of every library the dynamic loader loads for `elf`, from ldd;
    BuildError naming the ones it cannot find."""
    out = output(["ldd", elf])
    found, missing = {}, []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[1] == "=>":
            if parts[2] == "not":
                missing.append(parts[0])
            else:
                found[parts[0]] = pathlib.Path(parts[2])
    if missing:
        raise BuildError(f"ldd {elf}: not found: {', '.join(missing)}")
    return found


def libraries_to_bundle(module):
    """{soname: path} of the libraries `module` needs, directly or through each other, that are
    not system libraries (SYSTEM_LIBRARY)."""
    resolved = resolved_libraries(module)
    bundle, pending = {}, [module]
    while pending:  # bounded: each soname is added once
        needed, _ = dynamic_section(pending.pop())
        for soname in needed:
            if SYSTEM_LIBRARY.match(soname) or soname in bundle:
                continue
            if soname not in resolved:
                raise BuildError(f"ldd {module} does not resolve {soname}")
            bundle[soname] = resolved[soname].resolve()
            pending.append(bundle[soname])
    return bundle


def check_module(module):
    _, runpath = dynamic_section(module)
    if runpath != "$ORIGIN":
        raise BuildError(f"{module.name}: RUNPATH is {runpath!r}, expected '$ORIGIN'")


def copyright_of(library):
    """/usr/share/doc/<package>/copyright of the Debian package that installed `library`."""
    for candidate in (library, pathlib.Path("/usr") / library.relative_to("/")):
        try:
            owner = output(["dpkg-query", "-S", candidate]).split(":", 1)[0]
        except (subprocess.CalledProcessError, ValueError, OSError):
            continue
        path = pathlib.Path("/usr/share/doc") / owner / "copyright"
        if path.is_file():
            return path
    raise BuildError(f"no Debian copyright file found for {library}: its license must travel "
                     f"with the copy")


def symbol_versions(elves):
    """{family: newest version} of the glibc/libstdc++ symbol versions the files require, e.g.
    {"GLIBC": "2.34", "GLIBCXX": "3.4.30"}, from objdump -p."""
    newest = {}
    pattern = re.compile(r"\b(" + "|".join(SYMBOL_FAMILIES) + r")_([\d.]+)\b")
    for elf in elves:
        for family, version in pattern.findall(output(["objdump", "-p", elf])):
            key = tuple(int(x) for x in version.split("."))
            if family not in newest or key > newest[family][0]:
                newest[family] = (key, version)
    return {family: version for family, (_, version) in sorted(newest.items())}


def bundle_module(module, libraries, tag, bundle_dir):
    if bundle_dir.exists():
        shutil.rmtree(bundle_dir)
    (bundle_dir / "licenses").mkdir(parents=True)
    shutil.copy2(module, bundle_dir / module.name)
    for soname, path in libraries.items():
        shutil.copyfile(path, bundle_dir / soname)
        os.chmod(bundle_dir / soname, 0o755)
        shutil.copyfile(copyright_of(path), bundle_dir / "licenses" / f"{soname}.txt")
    # The bundled module must resolve the bundled libraries, not the system's.
    resolved = resolved_libraries(bundle_dir / module.name)
    for soname in libraries:
        if resolved.get(soname) != (bundle_dir / soname).resolve():
            raise BuildError(f"bundled {module.name} resolves {soname} to {resolved.get(soname)}")
    elves = [bundle_dir / module.name] + [bundle_dir / s for s in libraries]
    info = {"abi": tag, "module": module.name, "libraries": sorted(libraries),
            "source_sha256": source_hash(), "requires": symbol_versions(elves),
            "built_on": debian_release()}
    (bundle_dir / "bundle.json").write_text(json.dumps(info, indent=1) + "\n", encoding="utf-8")
    return info


def debian_release():
    try:
        return "Debian " + pathlib.Path("/etc/debian_version").read_text().strip()
    except OSError:
        return "unknown"


def build_module(build_dir=None):
    """This system's build into build-addon/<tag>/bundle, from `build_dir` (a configured build
    folder, e.g. the tests' build/) or else from a build of its own in build-addon/<tag>;
    returns its bundle.json."""
    python = blender_python()
    tag = python_abi_tag(python)
    print(f"build_addon: the module for Blender's Python {python} ({tag})", flush=True)
    if build_dir is None:
        build_dir = BUILD_DIR / tag
        configure(python, build_dir)
    module = build_target(pathlib.Path(build_dir).resolve(), tag)
    check_module(module)
    info = bundle_module(module, libraries_to_bundle(module), tag, BUILD_DIR / tag / "bundle")
    print(f"build_addon: {tag} bundle: {info['module']} + {', '.join(info['libraries'])}; "
          f"needs {', '.join(f'{k} {v}' for k, v in info['requires'].items())}", flush=True)
    return info


# -- the zip --------------------------------------------------------------------------------

def bundles(required=REQUIRED_BUILDS):
    """{tag: bundle folder} for every required ABI; BuildError for a missing or stale one."""
    found, problems = {}, []
    current = source_hash()
    for tag in required:
        folder = BUILD_DIR / tag / "bundle"
        info_path = folder / "bundle.json"
        if not info_path.is_file():
            problems.append(f"no {tag} build in {folder}")
            continue
        info = json.loads(info_path.read_text(encoding="utf-8"))
        if info.get("source_sha256") != current:
            problems.append(f"the {tag} build in {folder} was made from other native sources")
            continue
        found[tag] = folder
    if problems:
        raise BuildError("; ".join(problems) + " (`python3 build_addon.py` builds every ABI; "
                         "the other Debian release's root comes from scripts/setup_root.sh)")
    return found


def stage(bundle_folders):
    target = STAGING / PACKAGE
    if STAGING.exists():
        shutil.rmtree(STAGING)
    target.mkdir(parents=True)
    for src in sorted(ADDON_SRC.iterdir()):
        if src.is_file() and src.suffix in STAGED_SUFFIXES:
            shutil.copy2(src, target / src.name)
    for tag, folder in bundle_folders.items():
        shutil.copytree(folder, target / tag)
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


def build_zip():
    version = addon_version()
    staged = stage(bundles())
    out = write_zip(staged, version)
    print(f"build_addon: wrote {out} ({out.stat().st_size / 1e6:.1f} MB, builds "
          f"{', '.join(REQUIRED_BUILDS)})", flush=True)
    return out


def build_all(build_dir=None, root_build_dir=None):
    addon_version()  # a version mismatch stops before anything is built
    host_tag = build_module(build_dir)["abi"]
    if any(t != host_tag for t in REQUIRED_BUILDS):
        extra = ["--build-dir", root_build_dir] if root_build_dir else []
        run(["bash", ROOT / "scripts" / "in_root.sh", "python3", "build_addon.py", "module",
             *extra])
    return build_zip()


def main(argv):
    parser = argparse.ArgumentParser(prog="build_addon.py", description="Builds dist/explicit_remesh-<version>.zip.")
    parser.add_argument("command", nargs="?", default="all", choices=("all", "module", "zip"))
    parser.add_argument("--build-dir", type=pathlib.Path,
                        help="take this system's module from this configured build folder")
    parser.add_argument("--root-build-dir", type=pathlib.Path,
                        help="all: take the other Debian root's module from this configured "
                             "build folder (a path in the checkout, which the root sees too)")
    args = parser.parse_args(argv)
    if args.command == "zip":
        build_zip()
    elif args.command == "module":
        build_module(args.build_dir)
    else:
        build_all(args.build_dir, args.root_build_dir)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (BuildError, subprocess.CalledProcessError, OSError) as exc:
        print(f"build_addon: error: {exc}", file=sys.stderr)
        sys.exit(1)
