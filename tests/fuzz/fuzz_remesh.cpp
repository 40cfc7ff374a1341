// Fuzz target of the remesher, as a hostile user would drive it: one of a few shapes (closed,
// open, of genus one, an n-gon-capped cylinder like Blender's primitives), its vertices moved,
// piled onto one another or scaled from 1e-150 to 1e150, then remeshed with options taken
// anywhere in their ranges, painted weights and marked edges (now and then a vertex pair that
// is no edge). remesh() either refuses
// (InvalidInputError), gives up or finds its result broke a promise (RemeshError), or returns
// a result that keeps every promise (result_check.h) and is the same when run again with the
// same seed. Anything else (another exception, a sanitizer report, a hang) is a bug.
#include "esr/core/errors.h"
#include "esr/io/mesh_io.h"
#include "esr/pipeline/remesh.h"
#include "esr/pipeline/result_check.h"
#include "fixtures.h"
#include "fuzz_bytes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <type_traits>

namespace {

constexpr std::int64_t kMaxTarget = 60;  // vertices: a run takes a few milliseconds (a second under ASan)

[[noreturn]] void bug(const std::string& what)
{
    std::fprintf(stderr, "fuzz_remesh: %s\n", what.c_str());
    std::abort();
}

// With ESR_FUZZ_VERBOSE set, one line per input saying how it ended (to see what a corpus
// exercises: a corpus refused at the door tests little).
void outcome(const char* how, const std::string& detail = "")
{
    static const bool verbose = std::getenv("ESR_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "fuzz_remesh: %s%s%s\n", how, detail.empty() ? "" : ": ", detail.c_str());
}

esr::TriangleSoup shape(esr::fuzz::Bytes& in)
{
    using namespace esr::test;
    switch (in.below(8)) {
    case 0: return tetrahedron();
    case 1: return cube();
    case 2: return icosphere(static_cast<int>(in.below(2)));
    case 3: return grid(1 + static_cast<int>(in.below(5)), 1 + static_cast<int>(in.below(5)));
    case 4: return torus(4 + static_cast<int>(in.below(5)), 3 + static_cast<int>(in.below(4)));
    case 5: return cube_grid(1 + static_cast<int>(in.below(3)));
    case 6: return fan(3 + static_cast<int>(in.below(10)));
    default: return ngon_cylinder(3 + static_cast<int>(in.below(30)));
    }
}

// Moves, piles up and scales the vertices as the input says.
void disturb(esr::TriangleSoup& soup, esr::fuzz::Bytes& in)
{
    const std::size_t moves = in.below(8);
    for (std::size_t i = 0; i < moves && !soup.vertices.empty(); ++i) {
        auto& p = soup.vertices[in.below(soup.vertices.size())];
        switch (in.below(3)) {
        case 0:  // nudged
            for (double& x : p) x += in.between(-0.5, 0.5);
            break;
        case 1:  // onto another vertex: zero-area faces
            p = soup.vertices[in.below(soup.vertices.size())];
            break;
        default:  // far away: a spike
            for (double& x : p) x *= in.between(-50.0, 50.0);
        }
    }
    static const double scales[] = {1.0, 1e-150, 1e-30, 1e-8, 1e8, 1e30, 1e150};
    const double scale = scales[in.below(sizeof scales / sizeof scales[0])];
    for (auto& p : soup.vertices)
        for (double& x : p) x *= scale;
}

// The options come first in the input, so that every input sets all of them (the shape and
// its disturbances take as many bytes as they need after them). Each is taken anywhere in its
// range as the option's own definition gives it (options.h), the counts of passes and rounds
// in the first few of their usual range (a run stays in milliseconds). Target 0 keeps the
// input's count.
esr::RemeshOptions options_from(esr::fuzz::Bytes& in)
{
    constexpr std::int64_t kMaxPasses = 6;  // above the usual range's start, for the counts
    esr::RemeshOptions o;
    esr::for_each_option([&](const auto& spec) {
        using T = std::remove_reference_t<decltype(o.*spec.member)>;
        T& value = o.*spec.member;
        if constexpr (std::is_same_v<T, bool>) {
            value = in.flag();
        } else if constexpr (std::is_floating_point_v<T>) {
            value = in.between(spec.min, spec.max);
        } else if (std::string_view(spec.name) == "target_vertex_count") {
            value = static_cast<T>(in.below(kMaxTarget + 1));
        } else if (std::string_view(spec.name) == "random_seed") {
            value = static_cast<T>(in.below(1u << 30));
        } else {
            const auto lo = static_cast<std::int64_t>(spec.soft_min);
            const auto hi = std::min<std::int64_t>(static_cast<std::int64_t>(spec.soft_max), lo + kMaxPasses);
            value = static_cast<T>(lo + static_cast<std::int64_t>(in.below(static_cast<std::size_t>(hi - lo + 1))));
        }
    });
    return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    esr::fuzz::Bytes in(data, size);
    esr::RemeshOptions options = options_from(in);
    esr::TriangleSoup soup = shape(in);
    disturb(soup, in);
    esr::InputMesh input;
    try {
        input = esr::build_mesh(soup);
    } catch (const esr::InvalidInputError& e) {
        outcome("input refused", e.what());
        return 0;
    }
    if (options.target_vertex_count == 0) options.target_vertex_count = std::min<std::int64_t>(kMaxTarget, input.mesh.n_vertices());
    std::vector<double> weights;
    if (in.flag())
        for (std::size_t i = 0; i < input.mesh.n_vertices(); ++i) weights.push_back(in.unit());
    std::vector<std::pair<int, int>> marked;  // edges of the mesh, and at times a pair that is not one
    for (std::size_t i = in.below(6); i > 0; --i) {
        const auto h = input.mesh.halfedge_handle(esr::TriMesh::EdgeHandle(static_cast<int>(in.below(input.mesh.n_edges()))), 0);
        marked.emplace_back(input.mesh.from_vertex_handle(h).idx(), input.mesh.to_vertex_handle(h).idx());
    }
    if (in.below(16) == 15)
        marked.emplace_back(static_cast<int>(in.below(input.mesh.n_vertices())), static_cast<int>(in.below(input.mesh.n_vertices())));
    const bool rerun = in.flag();

    esr::RemeshResult result;
    try {
        result = esr::remesh(input.mesh, options, marked, weights);
    } catch (const esr::InvalidInputError& e) {
        outcome("options refused", e.what());
        return 0;
    } catch (const esr::RemeshError& e) {
        outcome("remesh failed", e.what());
        return 0;
    }
    // remesh() checked its result; check it again from outside, and its determinism
    const auto broken = esr::broken_promises(result.mesh, {esr::measure_topology(input.mesh), result.stats.target_vertex_count});
    if (!broken.empty()) bug("a result that breaks a promise was returned: " + broken[0]);
    if (rerun) {
        const esr::RemeshResult again = esr::remesh(input.mesh, options, marked, weights);
        if (again.mesh.n_vertices() != result.mesh.n_vertices() || again.mesh.n_faces() != result.mesh.n_faces())
            bug("two runs with one seed gave different counts");
        for (auto v : result.mesh.vertices())
            if (again.mesh.point(v) != result.mesh.point(v)) bug("two runs with one seed gave different positions");
    }
    outcome("remeshed", std::to_string(result.mesh.n_vertices()) + " vertices for " +
                            std::to_string(result.stats.target_vertex_count));
    return 0;
}
