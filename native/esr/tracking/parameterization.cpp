#include "esr/tracking/parameterization.h"

#include "esr/core/errors.h"
#include "esr/core/random.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace esr {

const char* to_string(PatchFailure failure)
{
    switch (failure) {
    case PatchFailure::None: return "none";
    case PatchFailure::TooLarge: return "too large";
    case PatchFailure::Unreachable: return "unreachable";
    case PatchFailure::NotADisk: return "not a disk";
    case PatchFailure::Flattening: return "flattening folded";
    }
    return "?";
}

std::size_t Patch::memory_bytes() const
{
    return sizeof(Patch) + faces.capacity() * sizeof(faces[0]) + corners.capacity() * sizeof(corners[0]) +
           adjacent.capacity() * sizeof(adjacent[0]) + vertices.capacity() * sizeof(vertices[0]) +
           uv.capacity() * sizeof(uv[0]);
}

PatchBuilder::PatchBuilder(const TriMesh& original, PatchOptions options)
    : original_(original),
      options_(options),
      local_face_(original.n_faces(), -1),
      vertex_uses_(original.n_vertices(), 0),
      local_vertex_(original.n_vertices(), -1),
      seen_(original.n_faces(), 0),
      deferred_(original.n_faces(), 0)
{
}

void PatchBuilder::reset()
{
    for (auto f : members_)
        if (f.is_valid()) local_face_[f.idx()] = -1;
    for (auto v : touched_vertices_) {
        vertex_uses_[v.idx()] = 0;
        local_vertex_[v.idx()] = -1;
    }
    members_.clear();
    touched_vertices_.clear();
}

// The disk test of the BFS (paper §4.1: adding a face must keep the patch a disk): with s the
// number of edges g shares with D, accept s = 1 when g's third vertex is new, and s = 2 (two
// consecutive boundary edges of D close up).
bool PatchBuilder::can_add(TriMesh::FaceHandle g) const
{
    if (members_.empty()) return true;
    int shared = 0;
    TriMesh::VertexHandle opposite;  // for s = 1: the vertex opposite the shared edge
    for (auto h : original_.fh_range(g)) {
        const auto o = original_.opposite_face_handle(h);
        if (o.is_valid() && local_face_[o.idx()] >= 0) {
            ++shared;
            opposite = original_.to_vertex_handle(original_.next_halfedge_handle(h));
        }
    }
    if (shared == 2) return true;
    return shared == 1 && vertex_uses_[opposite.idx()] == 0;
}

void PatchBuilder::add(TriMesh::FaceHandle g)
{
    local_face_[g.idx()] = static_cast<int>(members_.size());
    members_.push_back(g);
    for (auto v : original_.fv_range(g)) {
        if (vertex_uses_[v.idx()]++ == 0) touched_vertices_.push_back(v);
    }
}

void PatchBuilder::remove(TriMesh::FaceHandle g)
{
    const int i = local_face_[g.idx()];
    members_[i] = TriMesh::FaceHandle();
    local_face_[g.idx()] = -1;
    for (auto v : original_.fv_range(g)) --vertex_uses_[v.idx()];
}

bool PatchBuilder::grow(const std::array<TriMesh::FaceHandle, 3>& seeds, PatchFailure& failure)
{
    auto& ring = ring_;
    auto& next_ring = next_ring_;
    auto& retry = retry_;
    for (int i = 0; i < 3; ++i) {
        const auto source = seeds[i];
        const auto t1 = seeds[(i + 1) % 3], t2 = seeds[(i + 2) % 3];
        ++stamp_;
        ring.assign(1, source);
        seen_[source.idx()] = stamp_;
        // One BFS ring at a time, so the ball around the source is round; stop after the ring
        // in which both targets are in D.
        for (;;) {
            next_ring.clear();
            for (auto g : ring) {
                if (local_face_[g.idx()] < 0) {
                    if (can_add(g)) {
                        add(g);
                        // Faces refused earlier may fit now that g is in: retry g's neighbours.
                        retry.assign(1, g);
                        while (!retry.empty()) {
                            const auto x = retry.back();
                            retry.pop_back();
                            for (auto y : original_.ff_range(x))
                                if (deferred_[y.idx()] == stamp_ && local_face_[y.idx()] < 0 && can_add(y)) {
                                    add(y);
                                    retry.push_back(y);
                                }
                        }
                    } else {
                        deferred_[g.idx()] = stamp_;
                    }
                }
                for (auto y : original_.ff_range(g))
                    if (seen_[y.idx()] != stamp_) {
                        seen_[y.idx()] = stamp_;
                        next_ring.push_back(y);
                    }
            }
            if (members_.size() > options_.max_faces) {
                failure = PatchFailure::TooLarge;
                return false;
            }
            if (local_face_[t1.idx()] >= 0 && local_face_[t2.idx()] >= 0) break;
            if (next_ring.empty()) {
                failure = PatchFailure::Unreachable;
                return false;
            }
            ring.swap(next_ring);
        }
    }
    return true;
}

// Removes true ears (two boundary edges) other than the seeds, in one pass over the initial
// ear list (paper §4.1): bridges and iterated trimming would break the disk or eat strips.
void PatchBuilder::trim_ears(const std::array<TriMesh::FaceHandle, 3>& keep)
{
    auto boundary_edges = [&](TriMesh::FaceHandle g) {
        int n = 0;
        for (auto h : original_.fh_range(g)) {
            const auto o = original_.opposite_face_handle(h);
            n += !(o.is_valid() && local_face_[o.idx()] >= 0);
        }
        return n;
    };
    auto& ears = ears_;
    ears.clear();
    for (auto g : members_)
        if (g.is_valid() && boundary_edges(g) == 2 && g != keep[0] && g != keep[1] && g != keep[2]) ears.push_back(g);
    std::size_t alive = 0;
    for (auto g : members_) alive += g.is_valid();
    for (auto g : ears) {
        if (alive <= 3) break;  // keep at least a few faces around the seeds
        if (local_face_[g.idx()] >= 0 && boundary_edges(g) == 2) {
            remove(g);
            --alive;
        }
    }
}

namespace {

// tan(alpha / 2) of the angle alpha between a and b, capped at 1e8 (a degenerate angle)
double half_tan(const Vec3& a, const Vec3& b)
{
    const double denom = a.norm() * b.norm() + (a | b);
    const double t = denom > 0.0 ? (a % b).norm() / denom : 1e8;
    return std::min(t, 1e8);
}

// Solves A x = rhs for both columns. The rows are convex combinations (an M-matrix with unit
// diagonal): BiCGSTAB with a diagonal preconditioner converges in a few dozen iterations on
// patches of this size, far cheaper than a sparse LU's ordering. LU is the fallback when it
// does not.
bool solve_patch_system(const Eigen::SparseMatrix<double>& A, const Eigen::MatrixXd& rhs, Eigen::MatrixXd& x)
{
    const auto n = A.rows();
    x.resize(n, 2);
    {
        Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::DiagonalPreconditioner<double>> it;
        it.setTolerance(1e-13);
        it.setMaxIterations(4 * static_cast<int>(n) + 50);
        it.compute(A);
        if (it.info() == Eigen::Success) {
            bool solved = true;
            for (int c = 0; c < 2 && solved; ++c) {
                x.col(c) = it.solve(rhs.col(c));
                solved = it.info() == Eigen::Success && x.col(c).allFinite();
            }
            if (solved) return true;
        }
    }
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success) return false;
    x = lu.solve(rhs);
    return lu.info() == Eigen::Success && x.allFinite();
}

// Every local face counter-clockwise in the plane, not degenerate.
bool embedded(const Patch& patch)
{
    for (const auto& c : patch.corners)
        if (!(orient2d(patch.uv[c[0]], patch.uv[c[1]], patch.uv[c[2]]) > 1e-14)) return false;
    return true;
}

}  // namespace

int PatchBuilder::number_locally(Patch& out, TriMesh::HalfedgeHandle& boundary_start)
{
    out = Patch{};
    // compact faces and local vertex numbering
    for (auto g : members_)
        if (g.is_valid()) {
            local_face_[g.idx()] = static_cast<int>(out.faces.size());
            out.faces.push_back(g);
        }
    for (auto v : touched_vertices_)
        if (vertex_uses_[v.idx()] > 0) {
            local_vertex_[v.idx()] = static_cast<int>(out.vertices.size());
            out.vertices.push_back(v);
        }
    const int nf = static_cast<int>(out.faces.size());
    out.corners.resize(nf);
    out.adjacent.resize(nf);
    int boundary_halfedges = 0;
    for (int i = 0; i < nf; ++i) {
        const auto h = face_corners(original_, out.faces[i]);
        for (int c = 0; c < 3; ++c) {
            out.corners[i][c] = local_vertex_[original_.to_vertex_handle(h[c]).idx()];
            // The edge opposite corner c is the halfedge h[(c + 2) % 3].
            const auto edge = h[(c + 2) % 3];
            const auto o = original_.opposite_face_handle(edge);
            const int adj = o.is_valid() ? local_face_[o.idx()] : -1;
            out.adjacent[i][c] = adj;
            if (adj < 0) {
                ++boundary_halfedges;
                boundary_start = edge;
            }
        }
    }
    return boundary_halfedges;
}

bool PatchBuilder::trace_boundary(const Patch& out, TriMesh::HalfedgeHandle boundary_start, int boundary_halfedges)
{
    // the boundary loop, patch on its left (faces are CCW), so the loop is CCW in the plane
    auto& loop = loop_;
    loop.clear();
    auto in_patch = [&](TriMesh::FaceHandle f) { return f.is_valid() && local_face_[f.idx()] >= 0; };
    if (boundary_start.is_valid()) {
        auto h = boundary_start;
        for (int step = 0; step <= boundary_halfedges; ++step) {
            loop.push_back(h);
            auto g = original_.next_halfedge_handle(h);
            for (std::size_t turn = 0; turn < original_.n_halfedges() && in_patch(original_.opposite_face_handle(g)); ++turn)
                g = original_.next_halfedge_handle(original_.opposite_halfedge_handle(g));
            h = g;
            if (h == boundary_start) break;
        }
    }
    const int nv = static_cast<int>(out.vertices.size()), nf = static_cast<int>(out.faces.size());
    const int ne = (3 * nf + boundary_halfedges) / 2;
    return static_cast<int>(loop.size()) == boundary_halfedges && loop.size() >= 3 && nv - ne + nf == 1;
}

void PatchBuilder::place_boundary(Patch& out)
{
    // boundary on the unit circle, arc angles proportional to 3-D edge lengths (paper §4.2)
    const int nv = static_cast<int>(out.vertices.size());
    out.uv.assign(nv, Eigen::Vector2d::Zero());
    on_boundary_.assign(nv, 0);
    double total = 0.0;
    for (auto h : loop_) total += original_.calc_edge_length(original_.edge_handle(h));
    double run = 0.0;
    for (auto h : loop_) {
        const int lv = local_vertex_[original_.from_vertex_handle(h).idx()];
        const double phi = total > 0.0 ? 2.0 * M_PI * run / total : 0.0;
        out.uv[lv] = Eigen::Vector2d(std::cos(phi), std::sin(phi));
        on_boundary_[lv] = 1;
        run += original_.calc_edge_length(original_.edge_handle(h));
    }
    // the others are the unknowns of the interior's system
    interior_index_.assign(nv, -1);
    n_interior_ = 0;
    for (int i = 0; i < nv; ++i)
        if (!on_boundary_[i]) interior_index_[i] = n_interior_++;
}

bool PatchBuilder::weight_rows(const Patch& out, Weights weights, Eigen::MatrixXd& rhs)
{
    const bool mean_value = weights == Weights::MeanValue;
    auto& entries = entries_;
    entries.clear();
    rhs = Eigen::MatrixXd::Zero(n_interior_, 2);
    for (int i = 0; i < static_cast<int>(out.vertices.size()); ++i) {
        if (on_boundary_[i]) continue;
        const int row = interior_index_[i];
        const auto vi = out.vertices[i];
        const Vec3& xi = original_.point(vi);
        // tan(alpha / 2) of vi's angle in each face around it, once per face: the weight of
        // edge h uses face(h) and face(opposite(h)), the face of next(opposite(h))
        spokes_.clear();
        half_tan_.clear();
        for (auto h : original_.voh_range(vi)) {
            spokes_.push_back(h);
            half_tan_.push_back(mean_value ? half_tan(original_.point(original_.to_vertex_handle(h)) - xi,
                                                      original_.point(original_.to_vertex_handle(original_.next_halfedge_handle(h))) - xi)
                                           : 0.0);
        }
        auto tan_in_face_of = [&](TriMesh::HalfedgeHandle g) {
            return half_tan_[std::find(spokes_.begin(), spokes_.end(), g) - spokes_.begin()];
        };
        double sum = 0.0;
        const std::size_t first = entries.size();
        entries.emplace_back(row, row, 1.0);
        for (std::size_t j = 0; j < spokes_.size(); ++j) {
            const auto h = spokes_[j];
            const auto vj = original_.to_vertex_handle(h);
            double w = 1.0;
            if (mean_value) {
                const double len = (original_.point(vj) - xi).norm();
                const double t = half_tan_[j] + tan_in_face_of(original_.next_halfedge_handle(original_.opposite_halfedge_handle(h)));
                w = len > 0.0 ? std::min(t / len, 1e8) : 1e8;
            }
            entries.emplace_back(row, local_vertex_[vj.idx()], w);  // normalised below
            sum += w;
        }
        if (!(sum > 0.0)) return false;
        // normalise, and move the boundary columns to the right-hand side
        std::size_t keep = first + 1;
        for (std::size_t q = first + 1; q < entries.size(); ++q) {
            const int col = entries[q].col();
            const double w = entries[q].value();
            if (on_boundary_[col]) {
                rhs.row(row) += (w / sum) * out.uv[col].transpose();
            } else {
                entries[keep++] = Eigen::Triplet<double>(row, interior_index_[col], -w / sum);
            }
        }
        entries.resize(keep);
    }
    return true;
}

bool PatchBuilder::place_interior(Patch& out, Weights weights)
{
    if (n_interior_ == 0) return true;
    Eigen::MatrixXd rhs;
    if (!weight_rows(out, weights, rhs)) return false;
    // Rows come in order and a row names each column once, so inserting into reserved
    // columns builds what setFromTriplets would (rows sorted within each column, the same
    // values, so the solve is bit for bit the same) without its transposed copy: feline
    // 2.34 -> 2.30 s (five alternating runs), where building patches is a quarter of the run.
    Eigen::SparseMatrix<double> A(n_interior_, n_interior_);
    column_sizes_.setZero(n_interior_);
    for (const auto& e : entries_) ++column_sizes_[e.col()];
    A.reserve(column_sizes_);
    for (const auto& e : entries_) A.insert(e.row(), e.col()) = e.value();
    A.makeCompressed();
    Eigen::MatrixXd x;
    if (!solve_patch_system(A, rhs, x)) return false;
    for (int i = 0; i < static_cast<int>(out.vertices.size()); ++i)
        if (!on_boundary_[i]) out.uv[i] = x.row(interior_index_[i]).transpose();
    return true;
}

bool PatchBuilder::flatten(Patch& out, PatchFailure& failure)
{
    TriMesh::HalfedgeHandle boundary_start;
    const int boundary_halfedges = number_locally(out, boundary_start);
    if (!trace_boundary(out, boundary_start, boundary_halfedges)) {
        failure = PatchFailure::NotADisk;
        return false;
    }
    place_boundary(out);
    // interior by mean-value coordinates (Floater 2003), Tutte weights as the fallback
    bool ok = place_interior(out, Weights::MeanValue) && embedded(out);
    if (!ok) {
        out.used_tutte_fallback = true;
        ok = place_interior(out, Weights::Tutte) && embedded(out);
    }
    if (!ok) {
        failure = PatchFailure::Flattening;
        return false;
    }
    return true;
}

bool PatchBuilder::build(TriMesh::FaceHandle f1, TriMesh::FaceHandle f2, TriMesh::FaceHandle f3, Patch& out,
                         PatchFailure& failure)
{
    failure = PatchFailure::None;
    reset();
    const std::array<TriMesh::FaceHandle, 3> seeds{f1, f2, f3};
    bool ok = grow(seeds, failure);
    if (ok) {
        trim_ears(seeds);
        ok = flatten(out, failure);
    }
    reset();
    return ok;
}

// ---------------------------------------------------------------------------------------------

namespace {

Bary barycentric(const Patch& p, int face, const Eigen::Vector2d& q)
{
    const auto& c = p.corners[face];
    const Eigen::Vector2d& a = p.uv[c[0]];
    const Eigen::Vector2d& b = p.uv[c[1]];
    const Eigen::Vector2d& d = p.uv[c[2]];
    const double area = orient2d(a, b, d);
    return {orient2d(q, b, d) / area, orient2d(q, d, a) / area, orient2d(q, a, b) / area};
}

// Barycentrics of the closest point to q on the edge of `face` opposite corner `corner`.
Bary project_on_edge(const Patch& p, int face, int corner, const Eigen::Vector2d& q)
{
    const auto& c = p.corners[face];
    const int i = (corner + 1) % 3, j = (corner + 2) % 3;
    const Eigen::Vector2d& a = p.uv[c[i]];
    const Eigen::Vector2d& b = p.uv[c[j]];
    const Eigen::Vector2d d = b - a;
    const double dd = d.squaredNorm();
    const double t = dd > 0.0 ? std::clamp((q - a).dot(d) / dd, 0.0, 1.0) : 0.0;
    Bary out{0.0, 0.0, 0.0};
    out[i] = 1.0 - t;
    out[j] = t;
    return out;
}

}  // namespace

PatchLocation locate_in_patch(const Patch& patch, const Eigen::Vector2d& q, int start, std::uint64_t& random_state)
{
    constexpr double kEps = 1e-12;
    PatchLocation loc;
    const int nf = static_cast<int>(patch.faces.size());
    if (nf == 0) return loc;
    int t = (start >= 0 && start < nf) ? start : 0;
    int came_from = -1;  // the face we just left
    const int max_steps = 4 * nf;
    for (int steps = 0; steps < max_steps; ++steps) {
        ++loc.faces_visited;
        const Bary l = barycentric(patch, t, q);
        if (l[0] >= -kEps && l[1] >= -kEps && l[2] >= -kEps) {
            loc.local_face = t;
            loc.bary = clamp_bary(l);
            return loc;
        }
        const int r = static_cast<int>(splitmix64(random_state) % 3);
        int next = -2;
        for (int k = 0; k < 3; ++k) {
            const int i = (r + k) % 3;
            if (!(l[i] < -kEps)) continue;
            const int across = patch.adjacent[t][i];
            if (across == came_from && across >= 0) continue;
            if (across < 0) {
                // q lies beyond the patch boundary (rounding outside the convex disk)
                loc.local_face = t;
                loc.bary = project_on_edge(patch, t, i, q);
                loc.outside = true;
                return loc;
            }
            next = across;
            break;
        }
        if (next == -2) {
            // the only way out is back where we came from: go there
            for (int i = 0; i < 3; ++i)
                if (l[i] < -kEps && patch.adjacent[t][i] >= 0) next = patch.adjacent[t][i];
            if (next < 0) break;
        }
        came_from = t;
        t = next;
    }
    // brute force: the face with the largest minimum barycentric coordinate
    double best = -std::numeric_limits<double>::infinity();
    for (int f = 0; f < nf; ++f) {
        const Bary l = barycentric(patch, f, q);
        const double worst = std::min({l[0], l[1], l[2]});
        if (worst > best) {
            best = worst;
            loc.local_face = f;
            loc.bary = clamp_bary(l);
        }
    }
    loc.faces_visited += nf;
    loc.outside = best < -kEps;
    return loc;
}

}  // namespace esr
