#include "esr/surface/density.h"

#include "esr/core/angles.h"
#include "esr/core/errors.h"

#include <algorithm>
#include <cmath>

namespace esr {

Curvature discrete_curvature(const TriMesh& m)
{
    Curvature c;
    c.gaussian.assign(m.n_vertices(), 0.0);
    c.mean_abs.assign(m.n_vertices(), 0.0);
    std::vector<Vec3> fn(m.n_faces());
    for (auto f : m.faces()) fn[f.idx()] = face_normal(m, f);
    for (auto v : m.vertices()) {
        if (m.is_boundary(v)) continue;
        double angle_sum = 0.0, area = 0.0, mean = 0.0;
        for (auto h : m.vih_range(v)) {  // h ends at v, in face(h)
            angle_sum += corner_angle(m, h);
            area += m.calc_face_area(m.face_handle(h));
        }
        for (auto h : m.voh_range(v)) {
            const auto e = m.edge_handle(h);
            const Vec3 n0 = fn[m.face_handle(h).idx()];
            const Vec3 n1 = fn[m.opposite_face_handle(h).idx()];
            const double beta = angle_between(n0, n1);
            mean += m.calc_edge_length(e) * beta;
        }
        const double vertex_area = area / 3.0;  // v's third of its faces
        if (!(vertex_area > 0.0)) continue;
        c.gaussian[v.idx()] = (2.0 * M_PI - angle_sum) / vertex_area;
        c.mean_abs[v.idx()] = 0.25 * mean / vertex_area;
    }
    return c;
}

namespace {
double percentile(std::vector<double> values, double q)
{
    if (values.empty()) return 0.0;
    const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(q * (values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}
}  // namespace

Density::Density(const TriMesh& m, const Features& features, const DensityOptions& o,
                 const std::vector<double>& painted)
    : psi_(m.n_vertices(), 1.0)
{
    if (!painted.empty() && painted.size() != m.n_vertices())
        throw InvalidInputError("density_weights has " + std::to_string(painted.size()) + " values for " +
                                std::to_string(m.n_vertices()) + " vertices");
    for (std::size_t i = 0; i < painted.size(); ++i)
        if (!(painted[i] >= 0.0 && painted[i] <= 1.0))
            throw InvalidInputError("density_weights[" + std::to_string(i) + "] = " + std::to_string(painted[i]) +
                                    " is outside [0, 1]");
    const bool curvature_adaptive = o.contrast > 0.0;
    bool any_paint = false;
    for (double w : painted) any_paint |= w > 0.0;
    uniform_ = !curvature_adaptive && !any_paint;
    if (uniform_) return;

    if (curvature_adaptive) {
        // 1. c = alpha |K| + beta H^2 at smooth vertices, truncated (the rho_max floor matters on
        //    CAD meshes where most c are 0), Psi = 1 / c
        const Curvature k = discrete_curvature(m);
        std::vector<double> c(m.n_vertices(), 0.0), smooth_values;
        for (auto v : m.vertices()) {
            const double h = k.mean_abs[v.idx()];
            c[v.idx()] = o.curvature_alpha * std::abs(k.gaussian[v.idx()]) + (1.0 - o.curvature_alpha) * h * h;
            if (features.type(v) == VertexType::Smooth) smooth_values.push_back(c[v.idx()]);
        }
        const double hi = percentile(smooth_values, o.high_percentile);
        const double lo = std::max(percentile(smooth_values, o.low_percentile), hi / o.max_ratio);
        std::vector<char> known(m.n_vertices(), 0);
        for (auto v : m.vertices())
            if (features.type(v) == VertexType::Smooth && hi > 0.0) {
                psi_[v.idx()] = 1.0 / std::clamp(c[v.idx()], lo, hi);
                known[v.idx()] = 1;
            }
        // 2. feature and boundary vertices: mean over smooth neighbours, then over any assigned
        //    neighbour, else the median
        const double median = smooth_values.empty() || !(hi > 0.0) ? 1.0 : 1.0 / std::clamp(percentile(smooth_values, 0.5), lo, hi);
        for (int round = 0; round < 2; ++round)
            for (auto v : m.vertices()) {
                if (known[v.idx()]) continue;
                double sum = 0.0;
                int n = 0;
                for (auto u : m.vv_range(v))
                    if (known[u.idx()] == 1 || (round == 1 && known[u.idx()])) {
                        sum += psi_[u.idx()];
                        ++n;
                    }
                if (n > 0) {
                    psi_[v.idx()] = sum / n;
                    known[v.idx()] = 2;
                }
            }
        for (auto v : m.vertices())
            if (!known[v.idx()]) psi_[v.idx()] = median;
        // 3. Laplacian smoothing (Jacobi)
        std::vector<double> next(psi_.size());
        for (int it = 0; it < o.smoothing_iterations; ++it) {
            for (auto v : m.vertices()) {
                double sum = 0.0;
                int n = 0;
                for (auto u : m.vv_range(v)) {
                    sum += psi_[u.idx()];
                    ++n;
                }
                next[v.idx()] = n ? (1.0 - o.smoothing_step) * psi_[v.idx()] + o.smoothing_step * sum / n : psi_[v.idx()];
            }
            psi_.swap(next);
        }
        // 4. normalise and apply the contrast
        const double max_psi = *std::max_element(psi_.begin(), psi_.end());
        for (double& p : psi_) p = std::pow(p / max_psi, o.contrast);
    }
    // painted density: weight w asks for ratio^w times the vertex density, i.e. 1/ratio^w the area
    for (std::size_t i = 0; i < painted.size(); ++i) psi_[i] *= std::pow(o.painted_density_ratio, -painted[i]);
}

double Density::at(const TriMesh& m, TriMesh::FaceHandle f, const Bary& b) const
{
    if (uniform_) return 1.0;
    const auto c = face_corners(m, f);
    return b[0] * psi_[m.to_vertex_handle(c[0]).idx()] + b[1] * psi_[m.to_vertex_handle(c[1]).idx()] +
           b[2] * psi_[m.to_vertex_handle(c[2]).idx()];
}

}  // namespace esr
