// esr/io/mesh_io.h: the door of the library. Every mesh enters here, from arrays or from a file,
// and is checked before anything else sees it (docs/DESIGN.md#input-validation): bad input is
// an InvalidInputError naming what is wrong and where, never a crash inside Blender.
#pragma once

#include "esr/core/mesh.h"
#include "esr/core/progress.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace esr {

/// What the door did to the input without refusing it.
struct InputReport {
    std::size_t input_vertex_count = 0;
    std::size_t input_face_count = 0;        // polygons as given (before triangulation)
    std::size_t polygons_triangulated = 0;   // quads and n-gons fanned into triangles
    std::size_t isolated_vertices_dropped = 0;
    std::size_t zero_area_faces = 0;         // kept, but they have no normal
    std::vector<std::string> warnings;       // one readable sentence each
};

/// A validated, consistently oriented, manifold triangle mesh and where its parts came from.
struct InputMesh {
    TriMesh mesh;
    /// For mesh vertex i, the index of the input vertex it came from (isolated ones are dropped).
    std::vector<std::int64_t> input_vertex_of;
    InputReport report;
};

/// Checks `soup` and builds the mesh, or throws InvalidInputError naming the problem and where:
/// empty input, non-finite coordinates, out-of-range or negative indices, degenerate faces (an
/// index repeats), duplicate faces, non-manifold edges, inconsistent orientation, non-manifold
/// vertices. Isolated vertices are dropped with a warning. `source_face_of[t]`, when given,
/// is the input face that triangle t came from, so messages name the caller's face. `progress`,
/// when given, is polled as it goes (Cancelled stops it; a million faces take seconds).
InputMesh build_mesh(const TriangleSoup& soup, const std::vector<std::int64_t>& source_face_of = {},
                     Progress* progress = nullptr);

/// Values given per input vertex (painted density weights) taken to the vertices of input.mesh,
/// which has dropped the isolated ones. The caller checks that there is one value per input
/// vertex, naming its argument (RemeshError otherwise).
std::vector<double> per_mesh_vertex(const InputMesh& input, const std::vector<double>& per_input_vertex);

/// Vertex pairs given in the input's vertex indices (feature or constraint edges) taken to the
/// vertices of input.mesh. Throws InvalidInputError naming the pair as given, `what` first
/// ("constraint edge (4, 9) is not an edge of the mesh"), when a vertex is out of range or used
/// by no face, or the pair is not an edge.
std::vector<std::pair<int, int>> mesh_edges(const InputMesh& input,
                                            const std::vector<std::pair<std::int64_t, std::int64_t>>& pairs,
                                            const std::string& what);

/// Reads OFF, OBJ, PLY (in double precision: mesh_formats.h) or STL (stl_format.h),
/// triangulates polygons and builds the mesh as build_mesh does. Throws InvalidInputError for a
/// missing or unreadable file, a folder, an unsupported extension or bad contents.
InputMesh read_mesh(const std::string& path);

/// Throws InvalidInputError naming `role` ("OUTPUT") unless `path` ends in an extension
/// read_mesh and write_mesh know (OFF, OBJ, PLY, STL, in any case).
void check_mesh_file_type(const std::string& path, const std::string& role);

/// The contents of a file holding `mesh` in the format of `path`'s extension: OFF, OBJ and PLY
/// (ASCII) in full double precision, STL binary (float32). Throws InvalidInputError for an
/// unsupported extension, or a mesh STL cannot hold (stl_bytes).
std::string mesh_file_bytes(const TriMesh& mesh, const std::string& path);

/// Writes mesh_file_bytes(mesh, path) to `path` all or nothing (write_files_atomically):
/// RemeshError when it cannot be written, and no file then.
void write_mesh(const TriMesh& mesh, const std::string& path);

}  // namespace esr
