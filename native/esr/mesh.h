// esr/mesh.h: the mesh type and the plain arrays it is built from.
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <array>
#include <cstdint>
#include <vector>

namespace esr {

/// Half-edge triangle mesh with double-precision points. Used for both the original mesh M_O
/// (always const once built) and the working mesh M.
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
using Vec3 = TriMesh::Point;

/// An indexed triangle list as it comes from a caller (numpy arrays) or a file, not yet checked.
struct TriangleSoup {
    std::vector<std::array<double, 3>> vertices;
    std::vector<std::array<std::int64_t, 3>> triangles;
};

}  // namespace esr
