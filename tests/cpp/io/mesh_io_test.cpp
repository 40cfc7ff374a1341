#include "esr/core/errors.h"
#include "esr/io/mesh_io.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>

using namespace esr;
using namespace esr::test;

namespace {

std::string build_error(const TriangleSoup& soup)
{
    return error_of([&] { build_mesh(soup); });
}

}  // namespace

TEST(MeshIO, BuildsClosedTetrahedron)
{
    const InputMesh m = build_mesh(tetrahedron());
    EXPECT_EQ(m.mesh.n_vertices(), 4u);
    EXPECT_EQ(m.mesh.n_faces(), 4u);
    EXPECT_EQ(m.mesh.n_edges(), 6u);
    EXPECT_TRUE(m.report.warnings.empty());
    for (auto v : m.mesh.vertices()) EXPECT_FALSE(m.mesh.is_boundary(v));
}

// The result's map names faces and corner orders of the mesh as rows of the soup and their
// order (docs/DESIGN.md#result-map): face t is row t, its circulator starts at the row's first
// corner, also when an isolated vertex before them was dropped.
TEST(MeshIO, FaceTIsRowTInTheRowsCornerOrder)
{
    TriangleSoup soup = cube();
    soup.vertices.insert(soup.vertices.begin(), {9.0, 9.0, 9.0});  // isolated, dropped
    for (auto& t : soup.triangles)
        for (auto& i : t) ++i;
    const InputMesh m = build_mesh(soup);
    ASSERT_EQ(m.mesh.n_faces(), soup.triangles.size());
    for (auto f : m.mesh.faces()) {
        int k = 0;
        for (auto v : m.mesh.fv_range(f)) EXPECT_EQ(m.input_vertex_of[v.idx()], soup.triangles[f.idx()][k++]);
    }
}

TEST(MeshIO, BuildingPollsTheProgressAndCanBeCancelled)
{
    // 1.75 s for 1.6 million faces: the Python module passes its progress in
    struct Count : Progress {
        bool cancel_requested() override { return ++polls < 0; }
        int polls = 0;
    } count;
    const TriangleSoup s = icosphere(5);  // 20,480 faces
    build_mesh(s, {}, &count);
    EXPECT_GT(count.polls, 3 * 20480 / 256);
    struct Stop : Progress {
        bool cancel_requested() override { return true; }
    } stop;
    EXPECT_THROW(build_mesh(s, {}, &stop), Cancelled);
}

TEST(MeshIO, EmptyInputIsRejected)
{
    EXPECT_NE(build_error(TriangleSoup{}).find("no vertices"), std::string::npos);
    TriangleSoup no_faces = single_triangle();
    no_faces.triangles.clear();
    EXPECT_NE(build_error(no_faces).find("no faces"), std::string::npos);
}

TEST(MeshIO, NonFiniteCoordinateNamesTheVertex)
{
    TriangleSoup s = tetrahedron();
    s.vertices[2][1] = std::numeric_limits<double>::quiet_NaN();
    const std::string e = build_error(s);
    EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
    EXPECT_NE(e.find("vertex 2"), std::string::npos) << e;
    s.vertices[2][1] = std::numeric_limits<double>::infinity();
    EXPECT_NE(build_error(s).find("vertex 2"), std::string::npos);
}

TEST(MeshIO, OutOfRangeAndNegativeIndicesNameTheFace)
{
    TriangleSoup s = tetrahedron();
    s.triangles[3] = {0, 3, 7};
    std::string e = build_error(s);
    EXPECT_NE(e.find("out of range [0, 4)"), std::string::npos) << e;
    EXPECT_NE(e.find("face 3 = (0, 3, 7) has index 7"), std::string::npos) << e;
    s.triangles[3] = {0, -1, 2};
    e = build_error(s);
    EXPECT_NE(e.find("face 3 = (0, -1, 2) has index -1"), std::string::npos) << e;
}

TEST(MeshIO, DegenerateFaceIsNamed)
{
    TriangleSoup s = tetrahedron();
    s.triangles.push_back({3, 3, 1});
    const std::string e = build_error(s);
    EXPECT_NE(e.find("degenerate"), std::string::npos) << e;
    EXPECT_NE(e.find("face 4 = (3, 3, 1)"), std::string::npos) << e;
}

TEST(MeshIO, DuplicateFacesAreNamedInAnyOrder)
{
    TriangleSoup s = grid(2, 2);
    s.triangles.push_back(s.triangles[1]);
    std::string e = build_error(s);
    EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
    EXPECT_NE(e.find("face 8"), std::string::npos) << e;
    EXPECT_NE(e.find("repeats face 1"), std::string::npos) << e;
    // The same vertices in reversed order are a duplicate too.
    s.triangles.back() = {s.triangles[1][2], s.triangles[1][1], s.triangles[1][0]};
    EXPECT_NE(build_error(s).find("duplicate"), std::string::npos);
}

TEST(MeshIO, NonManifoldEdgeIsNamed)
{
    // Three triangles on the edge (0, 1).
    TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}};
    const std::string e = build_error(s);
    EXPECT_NE(e.find("non-manifold"), std::string::npos) << e;
    EXPECT_NE(e.find("edge (0, 1) in faces 0 1 2"), std::string::npos) << e;
}

TEST(MeshIO, InconsistentOrientationIsNamed)
{
    TriangleSoup s = grid(1, 1);  // two triangles sharing the diagonal (0, 3)
    std::swap(s.triangles[1][1], s.triangles[1][2]);
    const std::string e = build_error(s);
    EXPECT_NE(e.find("inconsistent orientation"), std::string::npos) << e;
    EXPECT_NE(e.find("edge (0, 3) in faces 0 1"), std::string::npos) << e;
}

TEST(MeshIO, NonManifoldVertexIsNamed)
{
    // A bow tie: two triangles touching only at vertex 0.
    TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}};
    const std::string e = build_error(s);
    EXPECT_NE(e.find("non-manifold"), std::string::npos) << e;
    EXPECT_NE(e.find("vertex 0 joins 2 fans"), std::string::npos) << e;
}

TEST(MeshIO, TwoClosedFansAtOneVertexAreNonManifold)
{
    // Two tetrahedra sharing one apex: every edge is fine, the shared vertex is not.
    TriangleSoup s = tetrahedron();
    const TriangleSoup t = tetrahedron();
    for (int i = 1; i < 4; ++i) s.vertices.push_back({t.vertices[i][0] + 2, t.vertices[i][1], t.vertices[i][2]});
    auto remap = [](std::int64_t i) { return i == 0 ? std::int64_t(0) : i + 3; };
    for (const auto& f : t.triangles) s.triangles.push_back({remap(f[0]), remap(f[1]), remap(f[2])});
    EXPECT_NE(build_error(s).find("vertex 0 joins 2 fans"), std::string::npos);
}

TEST(MeshIO, IsolatedVerticesAreDroppedWithAWarning)
{
    TriangleSoup s = tetrahedron();
    s.vertices.insert(s.vertices.begin() + 1, {5, 5, 5});  // input vertex 1 is unused now
    for (auto& f : s.triangles)
        for (auto& i : f)
            if (i >= 1) ++i;
    const InputMesh m = build_mesh(s);
    EXPECT_EQ(m.mesh.n_vertices(), 4u);
    EXPECT_EQ(m.report.isolated_vertices_dropped, 1u);
    ASSERT_EQ(m.report.warnings.size(), 1u);
    EXPECT_NE(m.report.warnings[0].find("isolated"), std::string::npos);
    EXPECT_EQ(m.input_vertex_of, (std::vector<std::int64_t>{0, 2, 3, 4}));
    // values given per input vertex (painted weights) follow the vertices that stay
    EXPECT_EQ(per_mesh_vertex(m, {0.0, 0.1, 0.2, 0.3, 0.4}), (std::vector<double>{0.0, 0.2, 0.3, 0.4}));
    EXPECT_THROW(per_mesh_vertex(m, {0.0, 0.2, 0.3, 0.4}), RemeshError);
}

TEST(MeshIO, CoincidentVerticesOfAManifoldMeshAreKept)
{
    // As in the cow: two vertices at one position, connected as a manifold. Nothing is merged.
    TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {0, -1, 0}}, {{0, 1, 2}, {3, 4, 5}}};
    const InputMesh m = build_mesh(s);
    EXPECT_EQ(m.mesh.n_vertices(), 6u);
}

TEST(MeshIO, ZeroAreaFacesAreKeptWithAWarning)
{
    TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}, {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}}};
    const InputMesh m = build_mesh(s);
    EXPECT_EQ(m.report.zero_area_faces, 1u);
    EXPECT_EQ(m.mesh.n_faces(), 3u);
}

TEST(MeshIO, SourceFaceIndicesAppearInMessages)
{
    TriangleSoup s = tetrahedron();
    s.triangles[2] = {1, 1, 3};
    EXPECT_NE(error_of([&] { build_mesh(s, {10, 11, 12, 12}); }).find("face 12 = (1, 1, 3)"), std::string::npos);
}

TEST(MeshIO, OffIsReadInFullDoublePrecision)
{
    const std::string dir = scratch_dir("off_precision");
    const std::string path = write_text(dir + "/t.off",
                                        "OFF\n# a comment\n3 1 0\n0.1234567890123456789 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const InputMesh m = read_mesh(path);
    EXPECT_EQ(m.mesh.point(TriMesh::VertexHandle(0))[0], std::stod("0.1234567890123456789"));
}

TEST(MeshIO, OffSignsCommentsExtrasAndUnderflow)
{
    // a '+' sign, comments after values, per-vertex colours and a face colour, an underflowing
    // coordinate (0, as strtod reads it) and an overflowing one (not finite: named)
    const std::string dir = scratch_dir("off_tokens");
    const InputMesh m = read_mesh(write_text(
        dir + "/t.off", "OFF 3 1 0 # counts\n+1.5 1e-400 0 255 0 0\n1 0 0 # x\n0 1 0\n3 0 1 2 7 7 7\n"));
    EXPECT_EQ(m.mesh.point(TriMesh::VertexHandle(0))[0], 1.5);
    EXPECT_EQ(m.mesh.point(TriMesh::VertexHandle(0))[1], 0.0);
    EXPECT_EQ(m.mesh.n_faces(), 1u);
    const std::string e = error_of([&] { read_mesh(write_text(dir + "/o.off", "OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n")); });
    EXPECT_NE(e.find("vertex 1"), std::string::npos) << e;
}

TEST(MeshIO, OffWithNanNamesTheVertex)
{
    const std::string dir = scratch_dir("off_nan");
    const std::string path = write_text(dir + "/nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
    const std::string e = error_of([&] { read_mesh(path); });
    EXPECT_NE(e.find("vertex 1"), std::string::npos) << e;
    EXPECT_NE(e.find("nan.off"), std::string::npos) << e;
}

TEST(MeshIO, OffTruncatedOrGarbledIsAnError)
{
    const std::string dir = scratch_dir("off_garbled");
    EXPECT_NE(error_of([&] { read_mesh(write_text(dir + "/a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n")); }).find("ends"),
              std::string::npos);
    EXPECT_NE(error_of([&] { read_mesh(write_text(dir + "/b.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n")); })
                  .find("unreadable coordinate 'x'"),
              std::string::npos);
    EXPECT_NE(error_of([&] { read_mesh(write_text(dir + "/c.off", "")); }).find("empty"), std::string::npos);
}

TEST(MeshIO, QuadsAreTriangulated)
{
    const std::string dir = scratch_dir("quads");
    const std::string off = write_text(dir + "/q.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    const InputMesh a = read_mesh(off);
    EXPECT_EQ(a.mesh.n_faces(), 2u);
    EXPECT_EQ(a.report.polygons_triangulated, 1u);
    EXPECT_EQ(a.report.input_face_count, 1u);
    const std::string obj = write_text(dir + "/q.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\nf 1 2 3 4\nf 4 3 5\n");
    const InputMesh b = read_mesh(obj);
    EXPECT_EQ(b.mesh.n_faces(), 3u);
    EXPECT_EQ(b.report.polygons_triangulated, 1u);
}

TEST(MeshIO, ObjNonManifoldEdgeIsNamedNotSilentlySplit)
{
    const std::string dir = scratch_dir("obj_nonmanifold");
    const std::string obj = write_text(dir + "/n.obj",
                                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
    const std::string e = error_of([&] { read_mesh(obj); });
    EXPECT_NE(e.find("edge (0, 1) in faces 0 1 2"), std::string::npos) << e;
}

TEST(MeshIO, WriteAndReadBackEveryFormat)
{
    const std::string dir = scratch_dir("roundtrip");
    const TriMesh sphere = mesh_of(icosphere(2));
    for (const char* ext : {"off", "obj", "ply", "stl"}) {
        SCOPED_TRACE(ext);
        const std::string path = dir + "/sphere." + ext;
        write_mesh(sphere, path);
        const InputMesh back = read_mesh(path);
        EXPECT_EQ(back.mesh.n_vertices(), sphere.n_vertices());  // STL is re-indexed by position
        EXPECT_EQ(back.mesh.n_faces(), sphere.n_faces());
    }
}

TEST(MeshIO, OffObjAndPlyKeepEveryDigitOfADouble)
{
    // OpenMesh's readers and writers went through float (0.1 + 1e-12 came back as 0.100000001);
    // ours do not
    TriMesh mesh = mesh_of(icosphere(1));
    for (auto v : mesh.vertices()) mesh.point(v) = mesh.point(v) * (1.0 / 3.0) + Vec3(1e-12, 0.1, -1e5);
    const std::string dir = scratch_dir("digits");
    for (const char* ext : {"off", "obj", "ply"}) {
        SCOPED_TRACE(ext);
        const std::string path = dir + "/sphere." + ext;
        write_mesh(mesh, path);
        const InputMesh back = read_mesh(path);
        ASSERT_EQ(back.mesh.n_vertices(), mesh.n_vertices());
        for (auto v : mesh.vertices()) EXPECT_EQ(back.mesh.point(v), mesh.point(v)) << "vertex " << v.idx();
        for (auto f : mesh.faces()) {
            auto a = mesh.fv_range(f).begin();
            auto b = back.mesh.fv_range(f).begin();
            for (int k = 0; k < 3; ++k, ++a, ++b) EXPECT_EQ((*a).idx(), (*b).idx());
        }
    }
}

TEST(MeshIO, ObjCornerFormsNegativeIndicesAndOtherStatements)
{
    // v/vt/vn corners, negative indices, texture and normal lines, groups, a w coordinate,
    // CRLF line ends, a comment after a value and a statement continued over two lines
    const std::string dir = scratch_dir("obj_forms");
    const InputMesh m = read_mesh(write_text(dir + "/t.obj",
                                             "# a tetrahedron\r\nmtllib x.mtl\r\no tet\r\n"
                                             "v 0.1234567890123456789 0 0 1\r\nv 1 0 0 # x\r\nv 0 1 0\r\nv 0 0 1\r\n"
                                             "vt 0 0\r\nvn 0 0 1\r\ns off\r\nusemtl m\r\n"
                                             "f 1/1/1 3/1/1 2/1/1\r\nf 1//1 2//1 4//1\r\nf -4 -1 \\\r\n -2\r\nf 2/1 3/1 4/1\r\n"));
    EXPECT_EQ(m.mesh.n_vertices(), 4u);
    EXPECT_EQ(m.mesh.n_faces(), 4u);
    EXPECT_EQ(m.mesh.point(TriMesh::VertexHandle(0))[0], std::stod("0.1234567890123456789"));
    EXPECT_TRUE(m.report.warnings.empty());
}

TEST(MeshIO, ObjErrorsNameTheLine)
{
    const std::string dir = scratch_dir("obj_errors");
    auto error = [&](const std::string& name, const std::string& text) {
        return error_of([&] { read_mesh(write_text(dir + "/" + name, text)); });
    };
    const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    EXPECT_NE(error("zero.obj", v + "f 0 1 2\n").find("line 4: face 0 has an unreadable corner '0'"), std::string::npos);
    EXPECT_NE(error("two.obj", v + "f 1 2\n").find("line 4: face 0 has only 2 corners"), std::string::npos);
    EXPECT_NE(error("coord.obj", "v 0 0 x\n").find("line 1: vertex 0 has an unreadable coordinate 'x'"), std::string::npos);
    EXPECT_NE(error("short.obj", "v 0 0\n").find("vertex 0 has fewer than three coordinates"), std::string::npos);
    EXPECT_NE(error("range.obj", v + "f 1 2 9\n").find("face 0"), std::string::npos);  // by build_mesh
    EXPECT_NE(error("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n").find("vertex 1"), std::string::npos);
}

namespace {
// PLY binary bodies, written byte by byte in either order
template <class T>
void put(std::string& s, T value, bool big_endian)
{
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
}
}  // namespace

TEST(MeshIO, PlyAsciiAndBinaryWithOtherPropertiesAndElements)
{
    const std::string dir = scratch_dir("ply_forms");
    const double x0 = 0.1234567890123456789;
    // ASCII: a normal and a colour per vertex, an element before the faces, a face flag
    const InputMesh a = read_mesh(write_text(
        dir + "/a.ply",
        "ply\r\nformat ascii 1.0\r\ncomment hi\r\nelement vertex 4\r\nproperty float nx\r\nproperty double x\r\n"
        "property double y\r\nproperty double z\r\nproperty uchar red\r\nelement edge 1\r\nproperty int vertex1\r\n"
        "property int vertex2\r\nelement face 2\r\nproperty list uchar int vertex_indices\r\nproperty int flags\r\n"
        "end_header\r\n9 0.1234567890123456789 0 0 255\r\n9 1 0 0 0\r\n9 1 1 0 0\r\n9 0 1 0 0\r\n0 1\r\n"
        "3 0 1 2 7\r\n3 0 2 3 7\r\n"));
    EXPECT_EQ(a.mesh.n_faces(), 2u);
    EXPECT_EQ(a.mesh.point(TriMesh::VertexHandle(0))[0], x0);
    EXPECT_EQ(a.mesh.point(TriMesh::VertexHandle(2)), Vec3(1, 1, 0));
    // binary, both byte orders: double or float coordinates, a quad with a ushort count and uint indices
    for (bool big : {false, true}) {
        SCOPED_TRACE(big ? "big endian" : "little endian");
        std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty float z\n"
                        "element face 1\nproperty uchar flags\nproperty list ushort uint vertex_index\nend_header\n";
        const double xy[4][2] = {{x0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (const auto& p : xy) {
            put(s, p[0], big);
            put(s, p[1], big);
            put(s, 0.5f, big);
        }
        put(s, std::uint8_t(1), big);
        put(s, std::uint16_t(4), big);
        for (std::uint32_t i : {0u, 1u, 2u, 3u}) put(s, i, big);
        const InputMesh b = read_mesh(write_text(dir + (big ? "/big.ply" : "/little.ply"), s));
        EXPECT_EQ(b.mesh.n_faces(), 2u);
        EXPECT_EQ(b.report.polygons_triangulated, 1u);
        EXPECT_EQ(b.mesh.point(TriMesh::VertexHandle(0)), Vec3(x0, 0, 0.5));
        // cut inside the face
        const std::string e = error_of([&] { read_mesh(write_text(dir + "/cut.ply", s.substr(0, s.size() - 2))); });
        EXPECT_NE(e.find("the file ends inside or has a bad value in face 0"), std::string::npos) << e;
    }
}

TEST(MeshIO, PlyHeaderErrorsAreNamed)
{
    const std::string dir = scratch_dir("ply_errors");
    auto error = [&](const std::string& name, const std::string& text) {
        return error_of([&] { read_mesh(write_text(dir + "/" + name, text)); });
    };
    const std::string vertex = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
    EXPECT_NE(error("a.ply", "solid x\n").find("not a PLY file"), std::string::npos);
    EXPECT_NE(error("b.ply", "ply\nformat ascii 1.0\n" + vertex + face).find("no end_header"), std::string::npos);
    EXPECT_NE(error("c.ply", "ply\nformat binary_middle_endian 1.0\n").find("unsupported PLY format"), std::string::npos);
    EXPECT_NE(error("d.ply", "ply\nformat ascii 1.0\n" + vertex + "end_header\n0 0 0\n1 0 0\n0 1 0\n")
                  .find("no face element"),
              std::string::npos);
    EXPECT_NE(error("e.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" + face +
                                 "end_header\n")
                  .find("no property z"),
              std::string::npos);
    EXPECT_NE(error("f.ply", "ply\nformat ascii 1.0\n" + vertex + "property quad w\n" + face + "end_header\n")
                  .find("bad PLY property"),
              std::string::npos);
    EXPECT_NE(error("g.ply", "ply\nformat ascii 1.0\n" + vertex + face + "end_header\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n")
                  .find("face 0 has only 2 corners"),
              std::string::npos);
    // counts far beyond the file's size are refused before anything is allocated
    EXPECT_NE(error("h.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                             "property float y\nproperty float z\n" + face + "end_header\n")
                  .find("more elements than the file holds"),
              std::string::npos);
    EXPECT_NE(error("i.off", "OFF\n2000000000 1 0\n0 0 0\n").find("more than the file holds"), std::string::npos);
}

TEST(MeshIO, BadPathsAreInvalidInput)
{
    EXPECT_NE(error_of([] { read_mesh("/nonexistent/x.off"); }).find("does not exist"), std::string::npos);
    EXPECT_NE(error_of([] { read_mesh("/tmp/x.blend"); }).find("unsupported file type 'blend'"), std::string::npos);
    EXPECT_NE(error_of([] { read_mesh("/tmp/noextension"); }).find("unsupported"), std::string::npos);
    // a folder named like a mesh (it once failed inside std::string with "basic_string::_M_create")
    const std::string folder = scratch_dir("folder_input") + "/meshes.off";
    std::filesystem::create_directory(folder);
    EXPECT_EQ(error_of([&] { read_mesh(folder); }), "cannot read: '" + folder + "' is a folder, not a file");
}
