"""Vertex and triangle counts of a mesh file without reading its geometry, for the memory
estimate that decides how many files run at once (esr_native.memory_estimate).

OFF and PLY say their counts in the header, binary STL in its first bytes; ASCII STL and OBJ
are scanned for their facet and vertex lines, in blocks (a 1 GB OBJ costs a second, against
minutes to remesh it). Polygons are triangulated by the core, so faces count as triangles by
max(faces, 2 x vertices): a closed triangle mesh has about twice as many triangles as vertices,
a quad mesh as many quads as vertices. An estimate, never a check: a file whose header lies is
refused by esr-remesh itself.
"""
import pathlib
import struct

BLOCK = 1 << 22


class MeshSize:
    def __init__(self, vertices, faces):
        self.vertices = vertices
        self.triangles = max(faces, 2 * vertices)


def _header_numbers(path, limit=64):
    """The header lines of a text file, comments dropped (OFF and PLY headers are short)."""
    lines = []
    with open(path, "rb") as f:
        for _ in range(limit):
            line = f.readline()
            if not line:
                break
            text = line.split(b"#", 1)[0].strip()
            if text:
                lines.append(text.decode("ascii", "replace"))
    return lines


def _off(path):
    lines = _header_numbers(path, limit=8)
    tokens = " ".join(lines).split()
    if tokens and tokens[0].upper().endswith("OFF"):
        tokens = tokens[1:]
    return MeshSize(int(tokens[0]), int(tokens[1]))


def _ply(path):
    vertices = faces = 0
    with open(path, "rb") as f:
        for _ in range(1000):
            line = f.readline().strip()
            if not line or line == b"end_header":
                break
            words = line.split()
            if len(words) == 3 and words[0] == b"element":
                if words[1] == b"vertex":
                    vertices = int(words[2])
                elif words[1] == b"face":
                    faces = int(words[2])
    return MeshSize(vertices, faces)


def _count(path, needles):
    """How often each of `needles` occurs in `path`, read block by block (a needle across two
    blocks is seen in the overlap, which is shorter than any needle)."""
    counts = [0] * len(needles)
    overlap = max(len(n) for n in needles) - 1
    tail = b"\n"  # the file's first line counts as one after a newline
    with open(path, "rb") as f:
        while True:
            block = f.read(BLOCK)
            if not block:
                break
            text = tail + block
            for i, needle in enumerate(needles):
                counts[i] += text.count(needle)
            tail = text[-overlap:]
    return counts


def _stl(path):
    size = path.stat().st_size
    with open(path, "rb") as f:
        head = f.read(84)
    if len(head) == 84:
        (count,) = struct.unpack("<I", head[80:84])
        if size == 84 + 50 * count:
            return MeshSize(count // 2, count)
    (facets,) = _count(path, [b"endfacet"])  # ASCII: one a triangle
    return MeshSize(facets // 2, facets)


def _obj(path):
    vertices, faces = _count(path, [b"\nv ", b"\nf "])
    return MeshSize(vertices, faces)


READERS = {".off": _off, ".ply": _ply, ".stl": _stl, ".obj": _obj}


def estimate(path):
    """A MeshSize for a file of a core format, or None when it cannot be told (another format,
    or a header that is not what its extension says: the run will name the problem)."""
    path = pathlib.Path(path)
    reader = READERS.get(path.suffix.lower())
    if reader is None:
        return None
    try:
        return reader(path)
    except (OSError, ValueError, IndexError, struct.error):
        return None
