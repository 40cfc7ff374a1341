"""Which files a batch has and where each result goes.

IN is one of:
  a folder       every mesh file below it, subfolders included;
  a glob         a pattern with * ? [ (** crosses folders), quoted so the shell leaves it;
  a list file    any other file that is not a mesh: one path a line (relative to the list's
                 folder; blank lines and lines starting with # are skipped);
  a mesh file    a batch of one.
Each result goes to OUT under the input's path relative to the batch's root (the folder, the
glob's fixed part, or the listed files' common folder), in the input's format; a glTF input is
written as one binary .glb (a .gltf beside its .bin could not appear at once).
"""
import glob
import os
import pathlib
from dataclasses import dataclass

# The formats esr-remesh reads and writes, and those only Blender reads (batch_remesh.py).
CORE_FORMATS = (".off", ".obj", ".ply", ".stl")
BLENDER_FORMATS = (".blend", ".glb", ".gltf", ".fbx")
FORMATS = CORE_FORMATS + BLENDER_FORMATS
GLOB_CHARACTERS = "*?["


class InputError(ValueError):
    """IN or OUT cannot make a batch (the command exits 2 with this message)."""


@dataclass(frozen=True)
class Item:
    input: pathlib.Path   # absolute
    output: pathlib.Path  # absolute, inside OUT

    @property
    def uses_blender(self):
        return self.input.suffix.lower() in BLENDER_FORMATS


def output_suffix(suffix):
    return ".glb" if suffix.lower() == ".gltf" else suffix


def is_mesh(path):
    return path.suffix.lower() in FORMATS


def _inside(path, folder):
    try:
        path.relative_to(folder)
        return True
    except ValueError:
        return False


def _read_list(list_file):
    paths = []
    for number, line in enumerate(list_file.read_text().splitlines(), start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        path = (list_file.parent / text).resolve()
        if not path.is_file():
            raise InputError(f"{list_file} line {number}: {text} is not a file")
        if not is_mesh(path):
            raise InputError(f"{list_file} line {number}: {text} is not a mesh "
                             f"({', '.join(FORMATS)})")
        paths.append(path)
    return paths


def _glob_root(pattern):
    """The folders of `pattern` before its first part with a glob character."""
    parts = pathlib.Path(pattern).parts
    fixed = []
    for part in parts[:-1]:
        if any(c in part for c in GLOB_CHARACTERS):
            break
        fixed.append(part)
    return pathlib.Path(*fixed).resolve() if fixed else pathlib.Path.cwd()


def find(source, out_dir):
    """The batch's items, sorted by input path. Raises InputError naming what is wrong."""
    text = str(source)
    path = pathlib.Path(text)
    out_dir = pathlib.Path(out_dir).resolve()
    if path.is_dir():
        root = path.resolve()
        candidates = [pathlib.Path(folder) / name
                      for folder, _, names in os.walk(root) for name in names]
    elif path.is_file() and is_mesh(path):
        root = path.resolve().parent
        candidates = [path.resolve()]
    elif path.is_file():
        candidates = _read_list(path.resolve())
        if not candidates:
            raise InputError(f"the list {path} names no file")
        root = pathlib.Path(os.path.commonpath([p.parent for p in candidates]))
    elif any(c in text for c in GLOB_CHARACTERS):
        root = _glob_root(text)
        candidates = [pathlib.Path(p).resolve() for p in glob.glob(text, recursive=True)]
    else:
        raise InputError(f"{text} is neither a folder, a file nor a glob pattern")
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"the output {out_dir} exists and is not a folder")
    items = {}
    for candidate in candidates:
        candidate = candidate.resolve()
        # the outputs of an earlier run are no inputs, even when OUT is inside IN
        if not candidate.is_file() or not is_mesh(candidate) or _inside(candidate, out_dir):
            continue
        relative = candidate.relative_to(root)
        output = out_dir / relative.with_suffix(output_suffix(candidate.suffix))
        if output in items:
            raise InputError(f"{candidate} and {items[output].input} would both be written "
                             f"to {output}")
        items[output] = Item(candidate, output)
    if not items:
        raise InputError(f"no mesh files ({', '.join(FORMATS)}) in {text}")
    return sorted(items.values(), key=lambda item: str(item.input))
