// The result's self-check on meshes built in code: each broken promise is found and named, a
// mesh that keeps them all passes, and remesh() does not return a result that fails.
#include "esr/pipeline/result_check.h"

#include "esr/core/errors.h"
#include "esr/pipeline/remesh.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace esr;
using namespace esr::test;

namespace {

// The promise a remesh of `input` to `target` vertices makes.
ResultPromise promise_of(const TriangleSoup& input, std::int64_t target)
{
    return {measure_topology(mesh_of(input)), target};
}

// The one broken promise of `result`, or a note that there is not exactly one.
std::string only_broken(const TriMesh& result, const ResultPromise& promise)
{
    const auto broken = broken_promises(result, promise);
    if (broken.size() != 1) return "expected one broken promise, got " + std::to_string(broken.size());
    return broken[0];
}

TriangleSoup without_last_face(TriangleSoup soup)
{
    soup.triangles.pop_back();
    return soup;
}

}  // namespace

TEST(ResultCheck, CountToleranceIsTheFractionRoundedDown)
{
    EXPECT_EQ(vertex_count_tolerance(64, 0.01), 0);
    EXPECT_EQ(vertex_count_tolerance(99, 0.01), 0);
    EXPECT_EQ(vertex_count_tolerance(100, 0.01), 1);
    EXPECT_EQ(vertex_count_tolerance(2000, 0.01), 20);
}

TEST(ResultCheck, AResultThatKeepsEveryPromisePasses)
{
    for (const TriangleSoup& soup : {tetrahedron(), icosphere(2), torus(12, 8), grid(4, 3)}) {
        const TriMesh mesh = mesh_of(soup);
        const auto n = static_cast<std::int64_t>(mesh.n_vertices());
        EXPECT_TRUE(broken_promises(mesh, promise_of(soup, n)).empty());
        EXPECT_NO_THROW(check_result(mesh, promise_of(soup, n)));
    }
}

TEST(ResultCheck, AHoleIsABoundaryLoopTheInputDidNotHave)
{
    const TriangleSoup closed = icosphere(1);
    const TriMesh holed = mesh_of(without_last_face(closed));
    const auto n = static_cast<std::int64_t>(holed.n_vertices());
    EXPECT_EQ(only_broken(holed, promise_of(closed, n)), "boundary loops 1 (the input has 0)");
}

TEST(ResultCheck, AChangedGenusIsNamed)
{
    const TriMesh ring = mesh_of(torus(12, 8));
    const auto n = static_cast<std::int64_t>(ring.n_vertices());
    EXPECT_EQ(only_broken(ring, promise_of(icosphere(1), n)), "genus 1 (the input has 0)");
}

TEST(ResultCheck, ASplitOffComponentIsNamed)
{
    TriangleSoup two = tetrahedron();
    for (auto p : tetrahedron().vertices) two.vertices.push_back({p[0] + 5.0, p[1], p[2]});
    for (auto t : tetrahedron().triangles) two.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
    EXPECT_EQ(only_broken(mesh_of(two), promise_of(tetrahedron(), 8)), "components 2 (the input has 1)");
}

TEST(ResultCheck, NonFiniteCoordinatesAreNamedWithTheirVertex)
{
    TriMesh mesh = mesh_of(icosphere(1));
    mesh.point(TriMesh::VertexHandle(7))[1] = std::numeric_limits<double>::quiet_NaN();
    mesh.point(TriMesh::VertexHandle(9))[2] = std::numeric_limits<double>::infinity();
    const auto n = static_cast<std::int64_t>(mesh.n_vertices());
    const std::string broken = only_broken(mesh, promise_of(icosphere(1), n));
    EXPECT_NE(broken.find("2 vertices have a non-finite coordinate"), std::string::npos) << broken;
    EXPECT_NE(broken.find("vertex 7 = ("), std::string::npos) << broken;
    EXPECT_NE(broken.find("vertex 9 = ("), std::string::npos) << broken;
}

TEST(ResultCheck, AVertexInNoFaceIsNamed)
{
    TriMesh mesh = mesh_of(tetrahedron());
    mesh.add_vertex(Vec3(2, 2, 2));
    const auto broken = broken_promises(mesh, promise_of(tetrahedron(), 5));
    ASSERT_EQ(broken.size(), 2u);  // and it is a component of its own
    EXPECT_EQ(broken[0], "1 vertices belong to no face: vertex 4");
    EXPECT_EQ(broken[1], "components 2 (the input has 1)");
}

TEST(ResultCheck, TwoFansAtOneVertexAreNonManifold)
{
    // two triangles that share only vertex 0 (OpenMesh keeps such a vertex with two gaps)
    TriMesh bowtie;
    std::vector<TriMesh::VertexHandle> v;
    for (const auto& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)})
        v.push_back(bowtie.add_vertex(p));
    ASSERT_TRUE(bowtie.add_face(v[0], v[1], v[2]).is_valid());
    ASSERT_TRUE(bowtie.add_face(v[0], v[3], v[4]).is_valid());
    ResultPromise promise{measure_topology(bowtie), 5};
    EXPECT_EQ(only_broken(bowtie, promise), "1 vertices are non-manifold (their faces form several fans): vertex 0");
}

TEST(ResultCheck, TheCountMustBeWithinOnePercentOfTheTargetOrOneVertex)
{
    const TriangleSoup small = grid(9, 9);  // 100 vertices: one vertex is more than 1 %
    const TriMesh hundred = mesh_of(small);
    for (std::int64_t target : {99, 100, 101}) EXPECT_TRUE(broken_promises(hundred, promise_of(small, target)).empty());
    EXPECT_EQ(only_broken(hundred, promise_of(small, 98)),
              "100 vertices for a target of 98 (+2.0 %; the promise is within 1 % or one vertex)");
    EXPECT_EQ(only_broken(hundred, promise_of(small, 64)),
              "100 vertices for a target of 64 (+56.2 %; the promise is within 1 % or one vertex)");

    const TriangleSoup large = grid(19, 19);  // 400 vertices: 4 off is within 1 % of 404, not of 396
    const TriMesh four_hundred = mesh_of(large);
    for (std::int64_t target : {397, 404}) EXPECT_TRUE(broken_promises(four_hundred, promise_of(large, target)).empty());
    for (std::int64_t target : {396, 405}) EXPECT_EQ(broken_promises(four_hundred, promise_of(large, target)).size(), 1u);
}

TEST(ResultCheck, CheckResultThrowsRemeshErrorNamingEveryBrokenPromise)
{
    const TriMesh holed = mesh_of(without_last_face(icosphere(1)));
    try {
        check_result(holed, promise_of(icosphere(1), 10));
        FAIL() << "no error";
    } catch (const RemeshError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("boundary loops 1 (the input has 0)"), std::string::npos) << what;
        EXPECT_NE(what.find("42 vertices for a target of 10"), std::string::npos) << what;
    }
}

TEST(ResultCheck, RemeshDoesNotReturnACountItCannotReach)
{
    // a tetrahedron has no fewer vertices: three is refused, by the check or before the work
    RemeshOptions options;
    options.target_vertex_count = 3;
    const TriMesh input = mesh_of(tetrahedron());
    bool refused = false;
    try {
        remesh(input, options);
    } catch (const RemeshError&) {
        refused = true;
    } catch (const InvalidInputError&) {
        refused = true;
    }
    EXPECT_TRUE(refused);
}
