// Fuzz target of the remesher, as a hostile user would drive it: one of a few shapes (closed,
// open, of genus one, an n-gon-capped cylinder like Blender's primitives), its vertices moved,
// piled onto one another or scaled from 1e-150 to 1e150, then remeshed with options taken
// anywhere in their ranges, painted weights and marked edges. remesh() either refuses
// (InvalidInputError), gives up or finds its result broke a promise (RemeshError), or returns
// a result that keeps every promise (result_check.h) and is the same when run again with the
// same seed. Anything else (another exception, a sanitizer report, a hang) is a bug.
#include "esr/core/errors.h"
#include "esr/io/mesh_io.h"
#include "esr/pipeline/remesh.h"
#include "esr/pipeline/result_check.h"
#include "fixtures.h"
#include "fuzz_bytes.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kMaxTarget = 60;  // vertices: a run takes a few milliseconds (a second under ASan)

[[noreturn]] void bug(const std::string& what)
{
    std::fprintf(stderr, "fuzz_remesh: %s\n", what.c_str());
    std::abort();
}

// A closed cylinder of `n` segments, quads split on the sides, each cap fanned from one of its
// vertices as Blender triangulates an n-gon.
esr::TriangleSoup capped_cylinder(int n)
{
    esr::TriangleSoup s;
    for (int ring = 0; ring < 2; ++ring)
        for (int k = 0; k < n; ++k)
            s.vertices.push_back({std::cos(2 * kPi * k / n), std::sin(2 * kPi * k / n), ring ? 1.0 : -1.0});
    for (int k = 0; k < n; ++k) {
        const std::int64_t a = k, b = (k + 1) % n, c = n + (k + 1) % n, d = n + k;
        s.triangles.push_back({a, b, c});
        s.triangles.push_back({a, c, d});
    }
    for (int k = 1; k + 1 < n; ++k) {
        s.triangles.push_back({0, k + 1, k});
        s.triangles.push_back({n, n + k, n + k + 1});
    }
    return s;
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
    default: return capped_cylinder(3 + static_cast<int>(in.below(30)));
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

esr::RemeshOptions options_from(esr::fuzz::Bytes& in, std::size_t input_vertices)
{
    esr::RemeshOptions o;
    o.target_vertex_count = in.flag() ? 0 : 1 + static_cast<std::int64_t>(in.below(kMaxTarget));
    if (o.target_vertex_count == 0 && static_cast<std::int64_t>(input_vertices) > kMaxTarget) o.target_vertex_count = kMaxTarget;
    o.feature_angle_rad = in.between(1e-3, kPi);
    o.keep_boundaries = in.flag();
    o.smoothness_angle_rad = in.between(1e-3, kPi - 1e-3);
    o.distance_angle_rad = in.between(1e-3, kPi - 1e-3);
    o.curvature_alpha = in.unit();
    o.density_contrast = in.flag() ? 0.0 : in.between(0.0, 4.0);
    o.painted_density_ratio = in.between(1.0, 100.0);
    o.density_smoothing_iterations = static_cast<int>(in.below(8));
    o.area_steps = 1 + static_cast<int>(in.below(6));
    o.area_iterations_per_step = 1 + static_cast<int>(in.below(3));
    o.regularize = !in.flag();
    o.angle_iterations = static_cast<int>(in.below(7));
    o.regularization_rounds = 1 + static_cast<int>(in.below(3));
    o.patch_lifetime_factor = in.between(0.01, 10.0);
    o.random_seed = in.below(1u << 30);
    return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    esr::fuzz::Bytes in(data, size);
    esr::TriangleSoup soup = shape(in);
    disturb(soup, in);
    esr::InputMesh input;
    try {
        input = esr::build_mesh(soup);
    } catch (const esr::InvalidInputError&) {
        return 0;
    }
    const esr::RemeshOptions options = options_from(in, input.mesh.n_vertices());
    std::vector<double> weights;
    if (in.flag())
        for (std::size_t i = 0; i < input.mesh.n_vertices(); ++i) weights.push_back(in.unit());
    std::vector<std::pair<int, int>> marked;  // vertex pairs, edges of the mesh or not
    for (std::size_t i = in.below(4); i > 0; --i)
        marked.emplace_back(static_cast<int>(in.below(input.mesh.n_vertices())), static_cast<int>(in.below(input.mesh.n_vertices())));
    const bool rerun = in.flag();

    esr::RemeshResult result;
    try {
        result = esr::remesh(input.mesh, options, marked, weights);
    } catch (const esr::InvalidInputError&) {
        return 0;
    } catch (const esr::RemeshError&) {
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
    return 0;
}
