"""The folder of 20 meshes that esr-batch is tested and measured on (tests/python/test_batch.py,
bench/batch_throughput.py): eleven models of ../shared/models as they are, five scaled copies
in the other formats (OBJ, PLY, binary STL, OFF), three bad files, and one input large enough
to exceed TIME_LIMIT_S at TARGET (the feline subdivided twice: 1.6 million faces, 42 s at 1500
vertices on a 2-core machine, while the largest good file took 1.4 s; subdivided once it took
19 s, too close to the limit)."""
import pathlib
import struct
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))
import subdivide_off as subdivide  # noqa: E402  (its OFF reader and midpoint subdivision)
# Every good file must keep the count promise at TARGET (esr-remesh refuses a result that does
# not, docs/DESIGN.md#result-check), without relaxing the fidelity test
# (docs/DESIGN.md#stalled-decimation): at 200 the cow, elephant and triceratops need it, and
# elephant-with-holes needs 876 vertices at least and at 1000 the relaxation too.
TARGET = 1500
TIME_LIMIT_S = 20.0
MODELS = ("anchor", "blobby_3cc", "cow", "elephant", "elephant-with-holes", "fandisk", "helmet",
          "knot1", "mushroom", "rotor", "triceratops")
# (model, scale, format) of the scaled copies, in scaled/
SCALED = (("cow", 10.0, ".obj"), ("helmet", 0.01, ".ply"), ("rotor", 3.0, ".stl"),
          ("fandisk", 100.0, ".off"), ("knot1", 0.5, ".obj"))
# name in bad/ -> (contents, what the manifest's message must say)
BAD = {
    "nonmanifold.off": ("OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                        "3 0 1 2\n3 1 0 3\n3 0 1 4\n", "edge (0, 1) in faces 0 1 2"),
    "truncated.off": ("OFF\n100 50 0\n0 0 0\n1 0 0\n", "more than the file holds"),
    "garbage.stl": ("solid junk\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 zero\n",
                    "facet 0 has an unreadable vertex coordinate 'zero'"),
}
SLOW = "slow/feline_subdivided.off"


def write_off(path, points, faces):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(points)} {len(faces)} 0\n")
        np.savetxt(out, points, fmt="%.17g")
        np.savetxt(out, np.hstack([np.full((len(faces), 1), 3), faces]), fmt="%d")


def write_obj(path, points, faces):
    with open(path, "w") as out:
        np.savetxt(out, points, fmt="v %.17g %.17g %.17g")
        np.savetxt(out, faces + 1, fmt="f %d %d %d")


def write_ply(path, points, faces):
    with open(path, "w") as out:
        out.write(f"ply\nformat ascii 1.0\nelement vertex {len(points)}\nproperty double x\n"
                  f"property double y\nproperty double z\nelement face {len(faces)}\n"
                  "property list uchar int vertex_indices\nend_header\n")
        np.savetxt(out, points, fmt="%.17g")
        np.savetxt(out, np.hstack([np.full((len(faces), 1), 3), faces]), fmt="%d")


def write_stl(path, points, faces):
    """Binary STL (float32 corners; readers merge equal corners back into vertices)."""
    triangles = points[faces].astype("<f4")
    normals = np.zeros((len(faces), 3), dtype="<f4")
    with open(path, "wb") as out:
        out.write(b"esr-batch test".ljust(80, b" ") + struct.pack("<I", len(faces)))
        for normal, corners in zip(normals, triangles):
            out.write(normal.tobytes() + corners.tobytes() + b"\0\0")


WRITERS = {".off": write_off, ".obj": write_obj, ".ply": write_ply, ".stl": write_stl}


def make(folder, models_dir, slow=True):
    """Writes the folder; returns {"good": [paths], "bad": {path: message}, "slow": path}."""
    folder = pathlib.Path(folder)
    for sub in ("scaled", "bad", "slow"):
        (folder / sub).mkdir(parents=True, exist_ok=True)
    good = []
    for name in MODELS:
        path = folder / f"{name}.off"
        path.write_bytes((pathlib.Path(models_dir) / f"{name}.off").read_bytes())
        good.append(path)
    for name, scale, suffix in SCALED:
        points, faces = subdivide.read_off(pathlib.Path(models_dir) / f"{name}.off")
        path = folder / "scaled" / f"{name}_x{scale:g}{suffix}"
        WRITERS[suffix](path, points * scale, faces)
        good.append(path)
    bad = {}
    for name, (text, message) in BAD.items():
        (folder / "bad" / name).write_text(text)
        bad[folder / "bad" / name] = message
    slow_path = None
    if slow:
        points, faces = subdivide.read_off(pathlib.Path(models_dir) / "feline.off")
        for _ in range(2):
            points, faces = subdivide.subdivide(points, faces)
        slow_path = folder / SLOW
        write_off(slow_path, points, faces)
    return {"good": good, "bad": bad, "slow": slow_path}
