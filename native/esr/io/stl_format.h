// esr/io/stl_format.h: STL, read and written here. An STL file lists each triangle by its
// corners' positions, never by vertex: reading merges corners at equal positions into one
// vertex, and writing stores float32 positions (binary STL), so that two vertices at one
// position become one for every reader. Both directions refuse what would otherwise change the
// surface without a word:
// - on reading, a facet with two corners at one position (given so, or equal once merged) is
//   refused, as OFF, OBJ and PLY refuse a face whose index repeats. Dropping it is not a
//   repair: when it stood for a real triangle whose corners were mangled, the closed input came
//   back with a hole;
// - on writing, a coordinate beyond float32's range, and distinct vertices that share a float32
//   position (an input may have such pairs, as along a cut, and the result keeps them) are
//   refused, with the advice to write OFF, OBJ or PLY, which keep every vertex apart and every
//   digit. Moving such vertices apart instead would change the surface by an amount no reader
//   agrees on (readers merge with tolerances of their own).
// Used by mesh_io.cpp, which names the file in every message (docs/DESIGN.md#stl).
#pragma once

#include "esr/core/mesh.h"
#include "esr/io/mesh_formats.h"

#include <string>

namespace esr {

/// Parses ASCII or binary STL (binary when the size is 84 + 50 x the facet count of its
/// header, ASCII when the file starts with "solid"). False with `error` set when it cannot be
/// read or a facet is degenerate.
bool read_stl(const std::string& bytes, FileMesh& out, std::string& error);

/// Binary STL of the live faces of `mesh`. Throws InvalidInputError when float32 cannot hold
/// it: a coordinate beyond its range, or distinct vertices at one float32 position.
std::string stl_bytes(const TriMesh& mesh);

}  // namespace esr
