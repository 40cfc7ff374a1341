#include "esr/metrics/metrics.h"

#include "esr/core/errors.h"
#include "esr/core/random.h"
#include "esr/metrics/triangle_tree.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>

namespace esr {
namespace {

Eigen::Vector3d to_eigen(const Vec3& p) { return {p[0], p[1], p[2]}; }

// Reproducible uniform numbers in [0, 1) independent of the standard library (splitmix64).
class UniformRandom {
public:
    explicit UniformRandom(std::uint64_t seed) : state_(seed) {}
    double next() { return unit_interval(splitmix64(state_)); }

private:
    std::uint64_t state_;
};

struct OneSided {
    double max = 0.0, sum = 0.0, sum_squares = 0.0;
    Eigen::Vector3d max_at = Eigen::Vector3d::Zero();  // the sample farthest from the other mesh
    std::size_t samples = 0;
};

// Distances from samples of `from` to the surface of `to`. Samples come face by face, so
// consecutive queries are close and the previous answer bounds the next one.
OneSided sample_distances(const TriMesh& from, const TriMesh& to, const DistanceOptions& options)
{
    const TriangleTree tree(to);
    OneSided out;
    Eigen::Vector3d previous_q = Eigen::Vector3d::Zero();
    double previous_d = std::numeric_limits<double>::infinity();
    auto measure = [&](const Eigen::Vector3d& q) {
        double bound = std::numeric_limits<double>::infinity();
        if (std::isfinite(previous_d)) {
            const double b = (previous_d + (q - previous_q).norm()) * (1.0 + 1e-12) + 1e-300;
            bound = b * b;
        }
        const double d = std::sqrt(tree.nearest(q, bound).squared_distance);
        if (d > out.max) {
            out.max = d;
            out.max_at = q;
        }
        out.sum += d;
        out.sum_squares += d * d;
        ++out.samples;
        previous_q = q;
        previous_d = d;
    };

    for (auto v : from.vertices()) measure(to_eigen(from.point(v)));
    for (auto e : from.edges()) {
        const auto h = from.halfedge_handle(e, 0);
        measure(0.5 * (to_eigen(from.point(from.from_vertex_handle(h))) +
                       to_eigen(from.point(from.to_vertex_handle(h)))));
    }

    double total_area = 0.0;
    std::size_t face_count = 0;
    for (auto f : from.faces()) {
        total_area += from.calc_face_area(f);
        ++face_count;
    }
    const double wanted = static_cast<double>(
        std::max(options.area_samples_per_face * face_count, options.min_area_samples));
    UniformRandom random(options.random_seed);
    for (auto f : from.faces()) {
        auto fv = from.cfv_iter(f);
        const Eigen::Vector3d a = to_eigen(from.point(*fv++));
        const Eigen::Vector3d b = to_eigen(from.point(*fv++));
        const Eigen::Vector3d c = to_eigen(from.point(*fv));
        // Stratified by face: the expected count is exactly proportional to the area.
        const double share = total_area > 0.0 ? from.calc_face_area(f) / total_area
                                              : 1.0 / static_cast<double>(face_count);
        const auto count = static_cast<std::size_t>(std::floor(wanted * share + random.next()));
        for (std::size_t k = 0; k < count; ++k) {
            double r1 = random.next(), r2 = random.next();
            if (r1 + r2 > 1.0) {  // reflect into the triangle: uniform by area
                r1 = 1.0 - r1;
                r2 = 1.0 - r2;
            }
            measure(a + r1 * (b - a) + r2 * (c - a));
        }
    }
    return out;
}

}  // namespace

double bbox_diagonal(const TriMesh& mesh)
{
    bool any = false;
    Vec3 lo(0.0), hi(0.0);
    for (auto v : mesh.vertices()) {
        const Vec3& p = mesh.point(v);
        if (!any) lo = hi = p;
        lo.minimize(p);
        hi.maximize(p);
        any = true;
    }
    return any ? (hi - lo).norm() : 0.0;
}

void triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c, double angles_rad[3])
{
    angles_rad[0] = angle_between(b - a, c - a);
    angles_rad[1] = angle_between(c - b, a - b);
    angles_rad[2] = angle_between(a - c, b - c);
}

Topology measure_topology(const TriMesh& mesh)
{
    // Component of every vertex by an iterative flood fill over edges.
    std::vector<int> component(mesh.n_vertices(), -1);
    std::vector<TriMesh::VertexHandle> stack;
    int n_components = 0;
    for (auto seed : mesh.vertices()) {
        if (component[seed.idx()] >= 0) continue;
        component[seed.idx()] = n_components;
        stack.push_back(seed);
        while (!stack.empty()) {
            const auto v = stack.back();
            stack.pop_back();
            for (auto w : mesh.vv_range(v))
                if (component[w.idx()] < 0) {
                    component[w.idx()] = n_components;
                    stack.push_back(w);
                }
        }
        ++n_components;
    }

    std::vector<std::int64_t> chi(n_components, 0), loops(n_components, 0);
    for (auto v : mesh.vertices()) ++chi[component[v.idx()]];
    for (auto e : mesh.edges()) --chi[component[mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx()]];
    for (auto f : mesh.faces()) ++chi[component[mesh.to_vertex_handle(mesh.halfedge_handle(f)).idx()]];

    // Boundary loops: follow next_halfedge along unvisited boundary halfedges. Each step marks
    // one halfedge, so the walks take at most n_halfedges steps in all.
    std::vector<char> visited(mesh.n_halfedges(), 0);
    for (auto h : mesh.halfedges()) {
        if (!mesh.is_boundary(h) || visited[h.idx()]) continue;
        ++loops[component[mesh.from_vertex_handle(h).idx()]];
        auto g = h;
        for (std::size_t steps = 0; steps <= mesh.n_halfedges() && !visited[g.idx()]; ++steps) {
            visited[g.idx()] = 1;
            g = mesh.next_halfedge_handle(g);
        }
        ESR_CHECK(g == h, "boundary loop starting at halfedge " << h.idx() << " does not close");
    }

    Topology t;
    t.components = static_cast<std::size_t>(n_components);
    for (int c = 0; c < n_components; ++c) {
        t.euler_characteristic += chi[c];
        t.boundary_loops += static_cast<std::size_t>(loops[c]);
        t.genus += (2 - chi[c] - loops[c]) / 2;
    }
    return t;
}

MeshQuality measure_quality(const TriMesh& mesh, Progress* progress)
{
    Poller poll(progress);
    MeshQuality q;
    for (auto v : mesh.vertices()) {
        poll();
        const std::size_t n = valence(mesh, v);
        const bool boundary = mesh.is_boundary(v);
        ++q.vertex_count;
        if (boundary) ++q.boundary_vertex_count;
        if (static_cast<int>(n) != optimal_valence(boundary)) ++q.irregular_vertex_count;
        if (q.valence_histogram.size() <= n) q.valence_histogram.resize(n + 1, 0);
        ++q.valence_histogram[n];
    }
    for (auto e : mesh.edges()) {
        (void)e;
        ++q.edge_count;
    }
    q.irregular_vertex_percent =
        q.vertex_count ? 100.0 * static_cast<double>(q.irregular_vertex_count) / static_cast<double>(q.vertex_count)
                       : 0.0;

    double min_angle = std::numeric_limits<double>::infinity(), max_angle = 0.0, sum_min = 0.0;
    std::size_t below_30 = 0;
    for (auto f : mesh.faces()) {
        poll();
        auto fv = mesh.cfv_iter(f);
        const Vec3& a = mesh.point(*fv++);
        const Vec3& b = mesh.point(*fv++);
        const Vec3& c = mesh.point(*fv);
        double angles[3];
        triangle_angles(a, b, c, angles);
        const double lo = std::min({angles[0], angles[1], angles[2]});
        const double hi = std::max({angles[0], angles[1], angles[2]});
        min_angle = std::min(min_angle, lo);
        max_angle = std::max(max_angle, hi);
        sum_min += lo;
        if (degrees(lo) < 30.0) ++below_30;
        ++q.face_count;
    }
    if (q.face_count > 0) {
        q.min_angle_deg = degrees(min_angle);
        q.max_angle_deg = degrees(max_angle);
        q.mean_min_angle_deg = degrees(sum_min / static_cast<double>(q.face_count));
        q.percent_min_angle_below_30 = 100.0 * static_cast<double>(below_30) / static_cast<double>(q.face_count);
    }
    q.bbox_diagonal = bbox_diagonal(mesh);
    poll.now();
    q.topology = measure_topology(mesh);
    return q;
}

void validate(const DistanceOptions& options)
{
    if (options.min_area_samples > kMaxAreaSamples)
        throw InvalidInputError("samples must be in [0, " + std::to_string(kMaxAreaSamples) + "], got " +
                                std::to_string(options.min_area_samples));
    if (options.area_samples_per_face > kMaxAreaSamplesPerFace)
        throw InvalidInputError("area_samples_per_face must be in [0, " + std::to_string(kMaxAreaSamplesPerFace) +
                                "], got " + std::to_string(options.area_samples_per_face));
}

SurfaceDistance surface_distance(const TriMesh& reference, const TriMesh& other,
                                 const DistanceOptions& options)
{
    validate(options);
    if (reference.n_faces() == 0 || other.n_faces() == 0)
        throw InvalidInputError("surface_distance needs two meshes with faces");
    // The two directions are independent: run the backward one on a second thread.
    auto backward = std::async(std::launch::async, [&] { return sample_distances(other, reference, options); });
    const OneSided fwd = sample_distances(reference, other, options);
    const OneSided bwd = backward.get();

    SurfaceDistance d;
    d.reference_bbox_diagonal = bbox_diagonal(reference);
    const double scale = d.reference_bbox_diagonal > 0.0 ? 1.0 / d.reference_bbox_diagonal : 1.0;
    auto mean = [](const OneSided& s) { return s.samples ? s.sum / static_cast<double>(s.samples) : 0.0; };
    auto rms = [](const OneSided& s) {
        return s.samples ? std::sqrt(s.sum_squares / static_cast<double>(s.samples)) : 0.0;
    };
    d.forward_max = fwd.max * scale;
    d.backward_max = bwd.max * scale;
    d.forward_max_at = Vec3(fwd.max_at.x(), fwd.max_at.y(), fwd.max_at.z());
    d.backward_max_at = Vec3(bwd.max_at.x(), bwd.max_at.y(), bwd.max_at.z());
    d.forward_mean = mean(fwd) * scale;
    d.backward_mean = mean(bwd) * scale;
    d.forward_rms = rms(fwd) * scale;
    d.backward_rms = rms(bwd) * scale;
    d.forward_samples = fwd.samples;
    d.backward_samples = bwd.samples;
    d.hausdorff = std::max(d.forward_max, d.backward_max);
    d.rms = std::max(d.forward_rms, d.backward_rms);
    d.mean = std::max(d.forward_mean, d.backward_mean);
    return d;
}

}  // namespace esr
