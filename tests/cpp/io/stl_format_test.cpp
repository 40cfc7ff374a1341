// STL both ways: corners merged by position, degenerate facets refused like repeated indices
// in the other formats, and on writing, what float32 cannot hold refused before any byte.
#include "esr/io/stl_format.h"

#include "esr/core/errors.h"
#include "esr/io/mesh_io.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

using namespace esr;
using namespace esr::test;

namespace {

using Corners = std::vector<std::array<double, 3>>;

// An ASCII STL of the triangles given corner by corner; `float32` writes the corners rounded
// to float, as binary STL stores them. (They are rounded here, as arguments of operator<<:
// GCC 12.2 at -O2 and above compiles two adjacent double -> float -> double conversions into
// none, and a rounded copy built beside the doubles came out unrounded.)
std::string ascii_stl(const std::vector<Corners>& facets, bool float32 = false)
{
    std::ostringstream s;
    s.precision(17);
    s << "solid test part\n";
    for (const auto& f : facets) {
        s << "  facet normal 0 0 0\n    outer loop\n";
        for (const auto& p : f) {
            s << "      vertex";
            for (double x : p) float32 ? s << " " << static_cast<float>(x) : s << " " << x;
            s << "\n";
        }
        s << "    endloop\n  endfacet\n";
    }
    s << "endsolid test part\n";
    return s.str();
}

std::vector<Corners> facets_of(const TriangleSoup& soup)
{
    std::vector<Corners> facets;
    for (const auto& t : soup.triangles) facets.push_back({soup.vertices[t[0]], soup.vertices[t[1]], soup.vertices[t[2]]});
    return facets;
}

// read_stl's error, or "" when it reads.
std::string read_error(const std::string& bytes)
{
    FileMesh file;
    std::string error;
    return read_stl(bytes, file, error) ? "" : error;
}

std::string write_error(const TriMesh& mesh)
{
    return error_of([&] { stl_bytes(mesh); });
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(StlFormat, CornersAtOnePositionBecomeOneVertexInTheOrderTheyAppear)
{
    FileMesh file;
    std::string error;
    ASSERT_TRUE(read_stl(ascii_stl(facets_of(cube())), file, error)) << error;
    EXPECT_EQ(file.soup.vertices.size(), 8u);
    EXPECT_EQ(file.soup.triangles.size(), 12u);
    EXPECT_EQ(file.soup.triangles[0], (std::array<std::int64_t, 3>{0, 1, 2}));
    EXPECT_EQ(build_mesh(file.soup).mesh.n_vertices(), 8u);
}

TEST(StlFormat, BinaryAndAsciiReadAsTheSameMesh)
{
    const TriMesh sphere = mesh_of(icosphere(1));
    const std::string binary = stl_bytes(sphere);
    EXPECT_EQ(binary.size(), 84u + 50u * sphere.n_faces());
    EXPECT_NE(binary.compare(0, 5, "solid"), 0);  // else readers that sniff the start take it for ASCII
    FileMesh from_binary, from_ascii;
    std::string error;
    ASSERT_TRUE(read_stl(binary, from_binary, error)) << error;
    std::vector<Corners> faces;  // in the order of the binary file's facets and corners
    for (auto f : sphere.faces()) {
        faces.emplace_back();
        for (auto v : sphere.fv_range(f)) faces.back().push_back({sphere.point(v)[0], sphere.point(v)[1], sphere.point(v)[2]});
    }
    ASSERT_TRUE(read_stl(ascii_stl(faces, true), from_ascii, error)) << error;
    EXPECT_EQ(from_binary.soup.vertices, from_ascii.soup.vertices);
    EXPECT_EQ(from_binary.soup.triangles, from_ascii.soup.triangles);
    EXPECT_EQ(from_binary.soup.vertices.size(), sphere.n_vertices());
}

TEST(StlFormat, AFacetWithTwoEqualCornersIsRefusedNamingIt)
{
    std::vector<Corners> facets = facets_of(tetrahedron());
    facets.push_back({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}});
    const std::string e = read_error(ascii_stl(facets));
    EXPECT_TRUE(contains(e, "1 facets are degenerate")) << e;
    EXPECT_TRUE(contains(e, "facet 4 has corners 0 and 1 at (0, 0, 0)")) << e;
}

TEST(StlFormat, AFacetWhoseCornersMergeIsRefusedInsteadOfOpeningAHole)
{
    // one facet of a closed tetrahedron with a mangled corner: dropped, it left a hole
    std::vector<Corners> facets = facets_of(tetrahedron());
    facets[2][1] = facets[2][2];
    const std::string e = read_error(ascii_stl(facets));
    EXPECT_TRUE(contains(e, "facet 2 has corners 1 and 2 at")) << e;
}

TEST(StlFormat, BadFilesAreRefusedSayingWhy)
{
    EXPECT_TRUE(contains(read_error(std::string(200, 'x')), "not an STL file")) << read_error(std::string(200, 'x'));
    EXPECT_TRUE(contains(read_error("xyz"), "not an STL file"));
    std::vector<Corners> facets = facets_of(tetrahedron());
    facets[1].push_back({5, 5, 5});
    EXPECT_TRUE(contains(read_error(ascii_stl(facets)), "facet 1 has 4 vertices"));
    facets = facets_of(tetrahedron());
    std::string text = ascii_stl(facets);
    text.replace(text.find("vertex 1 0 0"), 12, "vertex 1 nan 0");
    EXPECT_TRUE(contains(read_error(text), "non-finite")) << read_error(text);
    EXPECT_TRUE(contains(read_error("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 q\n"), "unreadable"));
    // a binary header whose count disagrees with the size
    std::string binary = stl_bytes(mesh_of(tetrahedron()));
    binary.pop_back();
    EXPECT_TRUE(contains(read_error(binary), "4 facets, which take 284 bytes, but the file has 283")) << read_error(binary);
}

TEST(StlFormat, ACoordinateBeyondFloat32IsRefused)
{
    TriMesh mesh = mesh_of(tetrahedron());
    mesh.point(TriMesh::VertexHandle(2))[0] = 1e39;
    const std::string e = write_error(mesh);
    EXPECT_TRUE(contains(e, "1 vertices have a coordinate beyond float32's range")) << e;
    EXPECT_TRUE(contains(e, "vertex 2 at (1e+39, 1, 0)")) << e;
    EXPECT_TRUE(contains(e, "write OFF, OBJ or PLY")) << e;
}

TEST(StlFormat, DistinctVerticesAtOnePositionAreRefused)
{
    // two triangles that meet along an edge by position only, as at a cut
    TriMesh cut;
    std::vector<TriMesh::VertexHandle> v;
    for (const auto& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0, -1, 0)})
        v.push_back(cut.add_vertex(p));
    cut.add_face(v[0], v[1], v[2]);
    cut.add_face(v[3], v[4], v[5]);
    const std::string e = write_error(cut);
    EXPECT_TRUE(contains(e, "2 pairs of distinct vertices share one float32 position")) << e;
    EXPECT_TRUE(contains(e, "vertices 0 and 4 at (0, 0, 0)")) << e;
    EXPECT_TRUE(contains(e, "vertices 1 and 3 at (1, 0, 0)")) << e;
}

TEST(StlFormat, VerticesThatFloat32WouldMergeAreRefused)
{
    TriMesh near = mesh_of(grid(1, 1));  // 4 vertices
    near.point(TriMesh::VertexHandle(3)) = near.point(TriMesh::VertexHandle(1)) + Vec3(1e-12, 0, 0);
    EXPECT_TRUE(contains(write_error(near), "1 pairs of distinct vertices")) << write_error(near);
    TriMesh tiny = mesh_of(icosphere(0));  // under float32's smallest numbers: all at 0
    for (auto v : tiny.vertices()) tiny.point(v) *= 1e-50;
    EXPECT_TRUE(contains(write_error(tiny), "11 pairs of distinct vertices")) << write_error(tiny);
}

TEST(StlFormat, WriteMeshWritesNoFileWhenStlCannotHoldTheMesh)
{
    TriMesh mesh = mesh_of(tetrahedron());
    mesh.point(TriMesh::VertexHandle(0))[2] = -5e38;
    const std::string path = scratch_dir("stl_refused") + "/out.stl";
    EXPECT_THROW(write_mesh(mesh, path), InvalidInputError);
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(StlFormat, ReadMeshRefusesADegenerateFacetLikeTheOtherFormats)
{
    const std::string dir = scratch_dir("stl_degenerate");
    std::vector<Corners> facets = facets_of(tetrahedron());
    facets.push_back({{0, 1, 0}, {0, 0, 1}, {0, 1, 0}});
    const std::string stl = write_text(dir + "/t.stl", ascii_stl(facets));
    const std::string off = write_text(dir + "/t.off", "OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                                       "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n3 2 3 2\n");
    for (const std::string& path : {stl, off}) {
        SCOPED_TRACE(path);
        try {
            read_mesh(path);
            FAIL() << "read";
        } catch (const InvalidInputError& e) {
            EXPECT_TRUE(contains(e.what(), "degenerate")) << e.what();
        }
    }
}
