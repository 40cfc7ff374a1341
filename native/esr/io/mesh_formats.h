// esr/io/mesh_formats.h: the mesh files read and written here rather than by OpenMesh, whose
// readers and writers go through float (the cow's output vertex 0.30274687078005846 came back
// from PLY as 0.30274686217308044): OFF, OBJ and PLY, in full double precision. STL, float by
// definition, is stl_format.h. Used by mesh_io.cpp, which checks what these return
// (build_mesh) and names the file in every message.
#pragma once

#include "esr/core/mesh.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace esr {

/// A file's contents before any check: vertices as given, polygons fanned into triangles.
struct FileMesh {
    TriangleSoup soup;
    std::vector<std::int64_t> source_face_of;  // for triangle t, the file's face it came from
    std::size_t polygons_triangulated = 0;     // faces with more than three corners
};

/// Fans `polygon` (the file's face `face`) into triangles.
void add_polygon(FileMesh& out, const std::vector<std::int64_t>& polygon, std::int64_t face);

/// Parse the whole file `bytes`; false with `error` set (naming the element and the reason,
/// e.g. "the file ends inside face 12") when it cannot be read. Indices are not range-checked
/// here: build_mesh names the faces with bad ones.
bool read_off(const std::string& bytes, FileMesh& out, std::string& error);
/// OBJ: `v` and `f` lines (f with v, v/vt, v//vn or v/vt/vn corners, 1-based or negative
/// relative indices); every other statement is ignored.
bool read_obj(const std::string& bytes, FileMesh& out, std::string& error);
/// PLY 1.0, ASCII or binary of either byte order: the vertex element's x, y, z (any scalar
/// type) and the face element's vertex_indices (or vertex_index) list; other properties and
/// elements are skipped.
bool read_ply(const std::string& bytes, FileMesh& out, std::string& error);

/// The live elements of `mesh` in handle order, coordinates as the shortest text that reads
/// back to the same double (std::to_chars). PLY is written as ASCII with double properties.
std::string off_text(const TriMesh& mesh);
std::string obj_text(const TriMesh& mesh);
std::string ply_text(const TriMesh& mesh);

}  // namespace esr
