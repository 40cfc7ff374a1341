// Meshes built in code for the unit tests (after pmp's helpers.cpp). All are consistently
// oriented with outward (or +z) normals.
#pragma once

#include "esr/core/errors.h"
#include "esr/core/mesh.h"

#include <string>

namespace esr::test {

TriangleSoup single_triangle();          // (0,0,0) (1,0,0) (0,1,0)
TriangleSoup equilateral_triangle();     // side 1
TriangleSoup tetrahedron();              // closed, 4 vertices of valence 3
TriangleSoup cube();                     // unit cube, 12 triangles, closed
TriangleSoup icosphere(int level);       // unit sphere, 12 vertices of valence 5, others 6
/// (nx x ny) quads over [0, sx] x [0, sy] at height z, each split by the diagonal (i,j)-(i+1,j+1).
TriangleSoup grid(int nx, int ny, double sx = 1.0, double sy = 1.0, double z = 0.0);
/// grid(n, n) over the unit square with its interior vertices moved in the plane by up to
/// `amplitude` in x and in y (a fixed pseudo-random pattern).
TriangleSoup jittered_grid(int n, double amplitude);
/// A closed torus of (n x m) quads, each split the same way: every vertex has valence 6.
TriangleSoup torus(int n, int m, double major_radius = 1.0, double minor_radius = 0.3);
/// The surface of the unit cube [0,1]^3 with an n x n grid on each side: 12 crease edges
/// chains, 8 corners, (n-1) curve vertices per cube edge, (n-1)^2 smooth vertices per side.
TriangleSoup cube_grid(int n);
/// Centre vertex 0 at the origin and `valence` rim vertices on the unit circle: an open fan.
TriangleSoup fan(int valence);

/// A closed cylinder of radius 1 from z = -1 to 1 as Blender's primitive and CAD exports make it:
/// `segments` quads around the side (each split by a diagonal) and one n-gon per cap, fanned
/// from its first vertex. All 2 n vertices lie on the two rims, which are creases.
TriangleSoup ngon_cylinder(int segments);

/// build_mesh(soup).mesh
TriMesh mesh_of(const TriangleSoup& soup);

/// A fresh empty folder under the system temp directory for files a test writes.
std::string scratch_dir(const std::string& test_name);

/// Writes `text` to `path` and returns path.
std::string write_text(const std::string& path, const std::string& text);

/// The message of the InvalidInputError that `f` throws, or "" when it throws nothing.
template <class F>
std::string error_of(F&& f)
{
    try {
        f();
    } catch (const InvalidInputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace esr::test
