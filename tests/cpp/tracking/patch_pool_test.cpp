// The patch pool of paper §4.3-4.4: look-ups hit and move to the front, the delta timer evicts
// the least recently used, and the lists L(f) stay consistent.
#include "esr/tracking/patch_pool.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

using namespace esr;
using namespace esr::test;

TEST(PatchPool, DeltaTimerEvictsTheLeastRecentlyUsed)
{
    const TriMesh m = mesh_of(icosphere(2));
    PatchPool pool(m, 3);
    std::array<int, 3> local{};
    auto touch = [&](int f) {
        const TriMesh::FaceHandle h(f);
        return pool.find_or_build(h, h, h, local) != nullptr;
    };
    // A, B, C, D with T = 3: A expires when D arrives
    ASSERT_TRUE(touch(0));
    ASSERT_TRUE(touch(10));
    ASSERT_TRUE(touch(20));
    EXPECT_EQ(pool.list_length(TriMesh::FaceHandle(0)), 1u);
    ASSERT_TRUE(touch(30));
    EXPECT_EQ(pool.list_length(TriMesh::FaceHandle(0)), 0u);
    EXPECT_EQ(pool.stats().evicted, 1u);
    EXPECT_EQ(pool.stats().alive, 3u);
    // re-accessing B before it expires keeps it
    ASSERT_TRUE(touch(10));
    EXPECT_EQ(pool.stats().hits, 1u);
    ASSERT_TRUE(touch(40));  // C expires here, B survives
    EXPECT_EQ(pool.list_length(TriMesh::FaceHandle(10)), 1u);
    EXPECT_EQ(pool.list_length(TriMesh::FaceHandle(20)), 0u);
    EXPECT_TRUE(pool.lists_consistent());
}

TEST(PatchPool, LookupsHitAndMoveToFrontAndListsStayConsistent)
{
    const TriMesh m = mesh_of(icosphere(3));
    PatchPool pool(m, 200);
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> face(0, static_cast<int>(m.n_faces()) - 1);
    std::array<int, 3> local{};
    for (int k = 0; k < 3000; ++k) {
        const TriMesh::FaceHandle f0(face(rng));
        std::vector<TriMesh::FaceHandle> near;
        for (auto g : m.ff_range(f0)) near.push_back(g);
        const auto f1 = near[k % near.size()], f2 = near[(k + 1) % near.size()];
        const Patch* p = pool.find_or_build(f0, f1, f2, local);
        ASSERT_NE(p, nullptr);
        EXPECT_EQ(p->faces[local[0]], f0);
        EXPECT_EQ(p->faces[local[1]], f1);
        EXPECT_EQ(p->faces[local[2]], f2);
        // the same look-up again is a first-element hit
        const std::size_t first = pool.stats().first_element_hits;
        ASSERT_EQ(pool.find_or_build(f0, f1, f2, local), p);
        EXPECT_EQ(pool.stats().first_element_hits, first + 1);
    }
    EXPECT_TRUE(pool.lists_consistent());
    EXPECT_GT(pool.stats().evicted, 0u);
    EXPECT_LE(pool.stats().alive, 200u);
}
