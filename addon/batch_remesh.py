# SPDX-License-Identifier: GPL-3.0-or-later
"""Remesh every OBJ/PLY/STL file of a folder, or one file of any format Blender reads, headless.

    blender -b --python addon/batch_remesh.py -- IN_DIR OUT_DIR --target-vertices N
    blender -b --python addon/batch_remesh.py -- IN_DIR OUT_DIR --ratio 0.5 \\
        --set feature_angle=0.6 --set density_contrast=1
    blender -b --python addon/batch_remesh.py -- IN_FILE OUT_FILE --target-vertices N \\
        [--stats-json FILE]

With a file (how esr-batch runs .blend, .glb, .gltf and .fbx files, each in a Blender of its
own), every mesh of it is remeshed in place (a .blend keeps its objects, names, transforms and
everything else; an imported file is written back in its format, .gltf as .glb) and
--stats-json writes {"objects": {name: stats}}. esr-remesh's own options are understood too,
so esr-batch passes the same ones to both: --feature-angle DEG, --contrast G, --seed S,
--no-regularize, --quality NAME, and --set with a RemeshOptions field name (feature_angle_rad=...).

Each file is imported, each of its mesh objects remeshed with api.remesh_object (the target
shared out by vertex count), and the results written to OUT_DIR under the same file name and
format. One line per file goes to stdout (vertex counts, irregular %, angles, seconds, or
FAILED and why); the exit status is 0 when every file succeeded, 1 when one failed, 2 for bad
arguments or a missing add-on.

The add-on is found, in this order: already loaded (an enabled add-on or extension), the folder
of this script when it holds the native builds (an installed or staged copy), the installed
add-on "explicit_remesh", the repository's build-addon/staging (after `python3 build_addon.py`).

The importers and exporters differ between Blender 3.4 (Python add-ons import_mesh.ply,
import_mesh.stl, export_*; C++ wm.obj_*) and 4.x (C++ wm.ply_*, wm.stl_*, wm.obj_*): FORMATS
below is the one place that knows.
"""
import argparse
import importlib
import importlib.util
import json
import math
import pathlib
import sys
import time

import bpy

PACKAGE = "explicit_remesh"
HERE = pathlib.Path(__file__).resolve().parent

# Per extension: candidate operators in order of preference, with their keyword arguments
# (arguments an operator does not have are dropped), and the legacy add-on providing it.
FORMATS = {
    ".obj": {
        "import": [("wm.obj_import", {}, None),                      # 3.3+, 4.x
                   ("import_scene.obj", {}, "io_scene_obj")],        # 3.x Python add-on
        "export": [("wm.obj_export", {"export_selected_objects": True, "export_materials": False,
                                      "export_uv": False, "export_normals": False,
                                      "export_colors": False, "apply_modifiers": False}, None),
                   ("export_scene.obj", {"use_selection": True, "use_materials": False,
                                         "use_uvs": False, "use_normals": False}, "io_scene_obj")],
    },
    ".ply": {
        "import": [("wm.ply_import", {}, None),                      # 3.6+, 4.x
                   ("import_mesh.ply", {}, "io_mesh_ply")],          # 3.x Python add-on
        "export": [("wm.ply_export", {"export_selected_objects": True, "export_normals": False,
                                      "export_uv": False, "export_colors": 'NONE',
                                      "apply_modifiers": False}, None),
                   ("export_mesh.ply", {"use_selection": True, "use_normals": False,
                                        "use_uv_coords": False, "use_colors": False,
                                        "use_mesh_modifiers": False}, "io_mesh_ply")],
    },
    ".stl": {
        "import": [("wm.stl_import", {}, None),                      # 3.4 (experimental) +, 4.x
                   ("import_mesh.stl", {}, "io_mesh_stl")],
        "export": [("wm.stl_export", {"export_selected_objects": True,
                                      "apply_modifiers": False}, None),  # 4.1+
                   ("export_mesh.stl", {"use_selection": True, "use_mesh_modifiers": False},
                    "io_mesh_stl")],
    },
}
# The formats only Blender reads (file mode only): import and export as one scene. glTF is
# written as one binary .glb, a file that appears at once (a .gltf has a .bin beside it).
SCENE_FORMATS = {
    # glTF keeps a vertex apart for each face where normals differ: merged back on import
    ".glb": {"import": [("import_scene.gltf", {"merge_vertices": True}, "io_scene_gltf2")],
             "export": [("export_scene.gltf", {"export_format": 'GLB'}, "io_scene_gltf2")]},
    ".fbx": {"import": [("import_scene.fbx", {}, "io_scene_fbx")],
             "export": [("export_scene.fbx", {}, "io_scene_fbx")]},
}
SCENE_FORMATS[".gltf"] = {"import": SCENE_FORMATS[".glb"]["import"]}
ALL_FORMATS = {**FORMATS, **SCENE_FORMATS}


def _operator(path):
    submodule, name = path.split(".")
    ops = getattr(bpy.ops, submodule)
    return getattr(ops, name) if name in dir(ops) else None


def _coerce(prop, value):
    """Adapts a value to an option whose type changed between versions (wm.ply_export's
    export_colors is a bool in 3.6 and an enum 'NONE'/'SRGB'/'LINEAR' in 4.x)."""
    if prop.type == 'BOOLEAN' and isinstance(value, str):
        return value != 'NONE'
    if prop.type == 'ENUM' and isinstance(value, bool):
        return 'SRGB' if value else 'NONE'
    return value


def _call(kind, suffix, filepath):
    """Runs the first available importer/exporter for `suffix`."""
    tried = []
    for path, kwargs, legacy_addon in ALL_FORMATS[suffix][kind]:
        op = _operator(path)
        if op is None and legacy_addon is not None:
            import addon_utils
            addon_utils.enable(legacy_addon, default_set=False)
            op = _operator(path)
        if op is None:
            tried.append(path)
            continue
        props = op.get_rna_type().properties
        args = {k: _coerce(props[k], v) for k, v in kwargs.items() if k in props.keys()}
        result = op(filepath=str(filepath), **args)
        if 'FINISHED' not in result:
            raise RuntimeError(f"{path}({filepath}) returned {result}")
        return path
    raise RuntimeError(f"no {kind}er for {suffix} files in Blender {bpy.app.version_string} "
                       f"(tried {', '.join(tried)})")


def import_file(filepath):
    """Imports a mesh file; returns the new mesh objects."""
    filepath = pathlib.Path(filepath)
    before = set(bpy.data.objects)
    _call("import", filepath.suffix.lower(), filepath)
    return [o for o in bpy.data.objects if o not in before and o.type == 'MESH']


def export_file(objects, filepath):
    """Writes exactly `objects` (selected, nothing else) to `filepath`, by its extension."""
    view_layer = bpy.context.view_layer
    for other in list(view_layer.objects.selected):
        other.select_set(False)
    for obj in objects:
        obj.select_set(True)
    view_layer.objects.active = objects[0] if objects else None
    return _call("export", pathlib.Path(filepath).suffix.lower(), filepath)


def clear_scene():
    """Removes every object, mesh and material (data API: no UI context needed)."""
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.materials):
        for item in list(collection):
            collection.remove(item)


# -- finding the add-on ---------------------------------------------------------------------

def _import_folder(folder):
    spec = importlib.util.spec_from_file_location(
        PACKAGE, folder / "__init__.py", submodule_search_locations=[str(folder)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[PACKAGE] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[PACKAGE]
        raise
    return module


def find_addon():
    """The add-on package (see the module docstring for the search order)."""
    for name, module in list(sys.modules.items()):
        if (name == PACKAGE or name.endswith("." + PACKAGE)) and hasattr(module, "bl_info"):
            return module
    if any(HERE.glob("cp3*/esr_native*.so")) and (HERE / "__init__.py").exists():
        return _import_folder(HERE)
    import addon_utils
    for module in addon_utils.modules():
        if module.__name__ == PACKAGE or module.__name__.endswith("." + PACKAGE):
            return addon_utils.enable(module.__name__, default_set=False) or module
    staged = HERE.parent / "build-addon" / "staging" / PACKAGE
    if (staged / "__init__.py").exists():
        return _import_folder(staged)
    raise RuntimeError("the Explicit Remesh add-on was not found: install it, or run "
                       "`python3 build_addon.py` in the repository")


# -- main -----------------------------------------------------------------------------------

def parse_value(text, default):
    if isinstance(default, bool):
        if text.lower() in ("1", "true", "yes", "on"):
            return True
        if text.lower() in ("0", "false", "no", "off"):
            return False
        raise ValueError(f"expected true/false, got {text!r}")
    return type(default)(text)


def parse_args(argv, defaults, fields):
    """The arguments and the settings they give; `fields` maps RemeshOptions field names to
    setting keywords (esr-remesh's --set names)."""
    parser = argparse.ArgumentParser(prog="blender -b --python batch_remesh.py --",
                                     description="Remesh every OBJ/PLY/STL file of a folder, "
                                                 "or one file of any format Blender reads.")
    parser.add_argument("in_dir", type=pathlib.Path, metavar="IN_DIR|IN_FILE")
    parser.add_argument("out_dir", type=pathlib.Path, metavar="OUT_DIR|OUT_FILE")
    target = parser.add_mutually_exclusive_group()
    target.add_argument("--target-vertices", type=int, metavar="N",
                        help="output vertices per file (shared out among its objects)")
    target.add_argument("--ratio", type=float, help="output vertices over input vertices")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help=f"any setting (angles in radians): {', '.join(defaults)}, or "
                             f"a RemeshOptions field: {', '.join(fields)}")
    # esr-remesh's own flags, so that esr-batch passes one set of options to both
    parser.add_argument("--feature-angle", type=float, metavar="DEG",
                        help="crease angle in degrees")
    parser.add_argument("--contrast", type=float, metavar="G", help="density contrast gamma")
    parser.add_argument("--seed", type=int, metavar="S", help="random seed")
    parser.add_argument("--no-regularize", action="store_true",
                        help="skip the connectivity regularization")
    parser.add_argument("--quality", metavar="NAME",
                        help="draft, balanced or best: a preset of the sweep counts")
    parser.add_argument("--stats-json", type=pathlib.Path, metavar="FILE",
                        help="with IN_FILE: write the stats of each object as JSON")
    args = parser.parse_args(argv)
    settings = {"apply_modifiers": False}
    flags = {"feature_angle_rad": None if args.feature_angle is None
             else math.radians(args.feature_angle),
             "density_contrast": args.contrast, "random_seed": args.seed,
             "regularize": False if args.no_regularize else None}
    for field, value in flags.items():
        if value is not None:
            settings[fields[field]] = value
    if args.quality is not None:
        settings["quality"] = args.quality.upper()  # the add-on's enum item
    for item in args.set:
        name, sep, value = item.partition("=")
        name = fields.get(name, name)
        if not sep or name not in defaults:
            parser.error(f"--set {item!r}: expected NAME=VALUE with NAME one of the settings")
        try:
            settings[name] = parse_value(value, defaults[name])
        except ValueError as err:
            parser.error(f"--set {item!r}: {err}")
    if args.ratio is not None:
        settings.update(target_mode='RATIO', target_ratio=args.ratio)
    if args.target_vertices is not None and args.target_vertices < 1:
        parser.error("--target-vertices must be >= 1")
    return args, settings


def _targets(objects, target_vertices):
    """The target of each object: the file's shared out by vertex count (or none given)."""
    counts = [len(o.data.vertices) for o in objects]
    if target_vertices is None:
        return [{} for _ in objects]
    return [{"target_vertices": max(1, round(target_vertices * c / sum(counts)))}
            for c in counts]


def remesh_file(api, path, out_dir, target_vertices, settings):
    """Imports, remeshes and exports one file; returns its stats line."""
    clear_scene()
    start = time.monotonic()
    objects = import_file(path)
    if not objects:
        raise ValueError("no mesh in the file")
    results, lines = [], []
    for obj, target in zip(objects, _targets(objects, target_vertices)):
        new_obj = api.remesh_object(obj, **settings, **target)
        results.append(new_obj)
        lines.append(stats_line(api, new_obj))
    out = out_dir / path.name
    export_file(results, out)
    prefix = f"{path.name}: " + ("; ".join(lines) if len(lines) > 1 else lines[0])
    return f"{prefix} [{time.monotonic() - start:.2f} s total] -> {out}"


def remesh_in_place(api, objects, target_vertices, settings):
    """Remeshes each mesh of `objects` once (objects sharing a mesh share its result) and gives
    the objects the result's mesh: names, transforms, modifiers and everything else of the
    objects stay. Returns {object name: stats}."""
    stats, results = {}, {}
    for obj, target in zip(objects, _targets(objects, target_vertices)):
        original = obj.data
        if original.name not in results:
            new_obj = api.remesh_object(obj, **settings, **target)
            results[original.name] = new_obj.data
            stats[obj.name] = api.stored_stats(new_obj)
            bpy.data.objects.remove(new_obj)
        obj.data = results[original.name]
    return stats


def remesh_one_file(api, path, out, target_vertices, settings, stats_json=None):
    """File mode: remeshes every mesh of `path` in place and writes the file to `out` (a .blend
    as it is, an imported file in `out`'s format); returns {object name: stats}."""
    suffix = path.suffix.lower()
    if suffix == ".blend":
        bpy.ops.wm.open_mainfile(filepath=str(path))
        objects = [o for o in bpy.data.objects if o.type == 'MESH']
    elif suffix in ALL_FORMATS:
        clear_scene()
        objects = import_file(path)
    else:
        raise ValueError(f"{path.name}: not a format this script reads "
                         f"(.blend, {', '.join(ALL_FORMATS)})")
    if not objects:
        raise ValueError(f"{path.name}: no mesh in the file")
    stats = remesh_in_place(api, objects, target_vertices, settings)
    if suffix == ".blend":
        bpy.ops.wm.save_as_mainfile(filepath=str(out), copy=True)
    elif out.suffix.lower() in FORMATS:
        export_file(objects, out)
    else:
        _call("export", out.suffix.lower(), out)  # the whole scene
    if stats_json is not None:
        stats_json.write_text(json.dumps({"objects": stats}, default=float))
    return stats


def stats_line(api, new_obj):
    """api.summary of the stats stored on a result object."""
    return api.summary(api.stored_stats(new_obj))


def main(argv):
    try:
        package = find_addon()
        api = importlib.import_module(f"{package.__name__}.api")
        properties = importlib.import_module(f"{package.__name__}.properties")
    except Exception as exc:
        print(f"batch_remesh: cannot load the add-on: {type(exc).__name__}: {exc}",
              file=sys.stderr)
        return 2
    fields = {option["name"]: option["keyword"] for option in properties.OPTIONS}
    args, settings = parse_args(argv, properties.default_settings(), fields)
    if args.in_dir.is_file():
        try:
            stats = remesh_one_file(api, args.in_dir, args.out_dir, args.target_vertices,
                                    settings, args.stats_json)
        except Exception as exc:
            print(f"batch_remesh: {args.in_dir.name}: {type(exc).__name__}: {exc}",
                  file=sys.stderr, flush=True)
            return 1
        for name, object_stats in stats.items():
            print(f"{args.in_dir.name}: {name}: {api.summary(object_stats)} -> {args.out_dir}",
                  flush=True)
        return 0
    files = sorted(p for p in args.in_dir.iterdir()
                   if p.is_file() and p.suffix.lower() in FORMATS) if args.in_dir.is_dir() else []
    if not files:
        print(f"batch_remesh: no .obj/.ply/.stl files in {args.in_dir}", file=sys.stderr)
        return 2
    args.out_dir.mkdir(parents=True, exist_ok=True)
    failed = 0
    for path in files:
        try:
            print(remesh_file(api, path, args.out_dir, args.target_vertices, settings),
                  flush=True)
        except Exception as exc:
            failed += 1
            print(f"{path.name}: FAILED: {type(exc).__name__}: {exc}", flush=True)
    print(f"batch_remesh: {len(files) - failed} of {len(files)} files remeshed into "
          f"{args.out_dir}", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []))
