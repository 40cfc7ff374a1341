"""Writes the seed corpus of the fuzz targets (corpus/<target>/), the same every time: small
valid files of each format for fuzz_readers (the first byte picks the reader), and for
fuzz_remesh one input per shape, with option bytes from a fixed seed. Run it again after
changing what the targets read: python3 tests/fuzz/make_seed_corpus.py"""
import pathlib
import random
import struct

HERE = pathlib.Path(__file__).resolve().parent
OFF, OBJ, PLY, STL = 0, 1, 2, 3

TETRA = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
TETRA_FACES = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]
CUBE = [(float(i & 1), float(i >> 1 & 1), float(i >> 2 & 1)) for i in range(8)]
CUBE_QUADS = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]


def off(vertices, faces):
    text = "OFF\n%d %d 0\n" % (len(vertices), len(faces))
    text += "".join("%r %r %r\n" % v for v in vertices)
    return text + "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)


def obj(vertices, faces):
    text = "# a test\nv " + "\nv ".join("%r %r %r" % v for v in vertices) + "\n"
    return text + "".join("f %s\n" % " ".join("%d/1/1" % (i + 1) for i in f) for f in faces)


def ply_ascii(vertices, faces):
    head = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n")
    text = head % (len(vertices), len(faces)) + "".join("%r %r %r\n" % v for v in vertices)
    return text + "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)


def ply_binary(vertices, faces):
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\n"
            "property double y\nproperty double z\nelement face %d\n"
            "property list uchar int vertex_indices\nend_header\n") % (len(vertices), len(faces))
    body = b"".join(struct.pack("<3d", *v) for v in vertices)
    body += b"".join(struct.pack("<B%di" % len(f), len(f), *f) for f in faces)
    return head.encode() + body


def triangles(vertices, faces):
    for f in faces:
        for k in range(1, len(f) - 1):
            yield vertices[f[0]], vertices[f[k]], vertices[f[k + 1]]


def stl_ascii(vertices, faces):
    text = "solid seed\n"
    for t in triangles(vertices, faces):
        text += "facet normal 0 0 0\nouter loop\n" + "".join("vertex %r %r %r\n" % p for p in t)
        text += "endloop\nendfacet\n"
    return text + "endsolid seed\n"


def stl_binary(vertices, faces):
    tris = list(triangles(vertices, faces))
    data = b"seed".ljust(80) + struct.pack("<I", len(tris))
    return data + b"".join(struct.pack("<12fH", 0, 0, 0, *[x for p in t for x in p], 0) for t in tris)


def write(folder, name, selector, contents):
    folder.mkdir(parents=True, exist_ok=True)
    data = contents.encode() if isinstance(contents, str) else contents
    (folder / name).write_bytes(bytes([selector]) + data)


def readers():
    folder = HERE / "corpus" / "fuzz_readers"
    write(folder, "off_tetrahedron", OFF, off(TETRA, TETRA_FACES))
    write(folder, "off_cube_quads", OFF, off(CUBE, CUBE_QUADS))
    write(folder, "obj_cube_quads", OBJ, obj(CUBE, CUBE_QUADS))
    write(folder, "ply_ascii_tetrahedron", PLY, ply_ascii(TETRA, TETRA_FACES))
    write(folder, "ply_binary_cube", PLY, ply_binary(CUBE, CUBE_QUADS))
    write(folder, "stl_ascii_cube", STL, stl_ascii(CUBE, CUBE_QUADS))
    write(folder, "stl_binary_tetrahedron", STL, stl_binary(TETRA, TETRA_FACES))


def remesh():
    folder = HERE / "corpus" / "fuzz_remesh"
    folder.mkdir(parents=True, exist_ok=True)
    rng = random.Random(1)
    for shape in range(8):  # the options take the first 64 bytes, the next four pick the shape
        options = rng.randbytes(64)
        (folder / ("shape_%d" % shape)).write_bytes(options + struct.pack(">I", shape) + rng.randbytes(200))


if __name__ == "__main__":
    readers()
    remesh()
