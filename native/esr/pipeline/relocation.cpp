#include "esr/pipeline/relocation.h"

#include "esr/core/errors.h"
#include "esr/metrics/metrics.h"

#include <algorithm>
#include <cmath>

namespace esr {

void MoveStats::count(MoveRefusal r)
{
    switch (r) {
    case MoveRefusal::None: ++moved; break;
    case MoveRefusal::OutsideKernel: ++outside_kernel; break;
    case MoveRefusal::PatchFailed: ++patch_failed; break;
    case MoveRefusal::FoldOver: ++fold_over; break;
    case MoveRefusal::Inadmissible: ++inadmissible; break;
    case MoveRefusal::NoGain: ++no_gain; break;
    }
}

namespace {

constexpr double kMinScaledAngle = 1e-6;

Eigen::Vector2d polar(double r, double phi) { return {r * std::cos(phi), r * std::sin(phi)}; }

}  // namespace

VertexPlace VertexPlace::of(const WorkMesh& work, TriMesh::VertexHandle v)
{
    return {work.surface(v), work.surface_normal(v), work.arc(v), work.mesh.point(v)};
}

void VertexPlace::restore(WorkMesh& work, TriMesh::VertexHandle v) const
{
    work.set_surface(v, point, normal);
    if (work.type(v) == VertexType::Curve) work.set_curve_position(v, work.curve(v), arc);
    work.mesh.point(v) = x;
}

namespace {

// The outgoing halfedge of v the star's ring starts at, counter-clockwise: after the gap of a
// boundary fan; at a feature edge for a curve vertex, so that its curve neighbours land at
// phi = 0 and phi = pi; anywhere for a smooth vertex.
TriMesh::HalfedgeHandle ring_start(const WorkMesh& work, TriMesh::VertexHandle v, bool closed)
{
    const TriMesh& m = work.mesh;
    TriMesh::HalfedgeHandle start;
    if (!closed) {
        for (auto h : m.voh_range(v))
            if (!m.face_handle(h).is_valid()) start = m.ccw_rotated_halfedge_handle(h);
    } else if (work.type(v) == VertexType::Curve) {
        for (auto h : m.voh_range(v))
            if (work.is_feature(m.edge_handle(h))) {
                start = h;
                break;
            }
    } else {
        start = m.halfedge_handle(v);
    }
    return start;
}

// The ring of star.center from `start`, its radii and its curve neighbours, and in `theta` the
// 3-D angle at the centre of each star triangle (v, v_j, v_j+1).
void walk_ring(const WorkMesh& work, TriMesh::HalfedgeHandle start, StarMap& star, std::vector<double>& theta)
{
    const TriMesh& m = work.mesh;
    const bool curve = work.type(star.center) == VertexType::Curve;
    theta.clear();
    const Vec3& x = m.point(star.center);
    auto h = start;
    // once around (bounded as valence() is, though a valid mesh always comes back to start)
    for (std::size_t step = 0; step == 0 || (h != start && step < m.n_halfedges()); ++step) {
        star.ring.push_back(m.to_vertex_handle(h));
        star.radius.push_back((m.point(m.to_vertex_handle(h)) - x).norm());
        if (curve && work.is_feature(m.edge_handle(h))) {
            if (star.curve_forward < 0) star.curve_forward = static_cast<int>(star.ring.size() - 1);
            else star.curve_backward = static_cast<int>(star.ring.size() - 1);
        }
        if (m.face_handle(h).is_valid()) {
            const auto next = m.ccw_rotated_halfedge_handle(h);
            theta.push_back(angle_between(m.point(m.to_vertex_handle(h)) - x, m.point(m.to_vertex_handle(next)) - x));
        }
        h = m.ccw_rotated_halfedge_handle(h);
    }
}

// The star's angles scaled (paper §3.1): to 2 pi all round, to pi on each side of a curve, to pi
// for a boundary fan (whose ends become its curve neighbours). False when a scaled angle leaves
// (kMinScaledAngle, pi - kMinScaledAngle).
bool scale_angles(StarMap& star, bool curve, const std::vector<double>& theta, std::vector<double>& scaled)
{
    scaled.assign(theta.size(), 0.0);
    auto scale_range = [&](int from, int to, double total) {  // triangles [from, to)
        double sum = 0.0;
        for (int j = from; j < to; ++j) sum += theta[j];
        if (!(sum > 0.0)) return false;
        for (int j = from; j < to; ++j) scaled[j] = theta[j] * total / sum;
        return true;
    };
    const int n_tri = static_cast<int>(theta.size());
    bool ok;
    if (!star.closed) {
        // a boundary vertex of M is always a curve vertex (boundary edges are features)
        ok = scale_range(0, n_tri, M_PI);
        star.curve_forward = 0;
        star.curve_backward = static_cast<int>(star.ring.size()) - 1;
    } else if (curve) {
        ok = scale_range(0, star.curve_backward, M_PI) && scale_range(star.curve_backward, n_tri, M_PI);
    } else {
        ok = scale_range(0, n_tri, 2.0 * M_PI);
    }
    if (!ok) return false;
    for (double a : scaled)
        if (!(a > kMinScaledAngle && a < M_PI - kMinScaledAngle)) return false;
    return true;
}

}  // namespace

bool build_star_map(const WorkMesh& work, TriMesh::VertexHandle v, StarMap& star)
{
    const TriMesh& m = work.mesh;
    // reuse the vectors' storage: the star is rebuilt for every vertex of every pass
    star.ring.clear();
    star.p.clear();
    star.phi.clear();
    star.radius.clear();
    star.closed = true;
    star.curve_forward = star.curve_backward = -1;
    star.mean_radius = 0.0;
    star.center = v;
    const VertexType type = work.type(v);
    if (type == VertexType::Corner) return false;
    star.closed = !m.is_boundary(v);
    const TriMesh::HalfedgeHandle start = ring_start(work, v, star.closed);
    if (!start.is_valid()) return false;
    thread_local std::vector<double> theta, scaled;
    walk_ring(work, start, star, theta);
    const int k = static_cast<int>(star.ring.size());
    if (k < 2 || (star.closed && k < 3)) return false;
    if (type == VertexType::Curve && (star.curve_forward < 0 || star.curve_backward < 0)) return false;
    if (!scale_angles(star, type == VertexType::Curve, theta, scaled)) return false;

    star.phi.resize(k);
    star.p.resize(k);
    double phi = 0.0;
    for (int j = 0; j < k; ++j) {
        star.phi[j] = phi;
        star.p[j] = polar(star.radius[j], phi);
        if (j < static_cast<int>(theta.size())) phi += scaled[j];
    }
    double sum_r = 0.0;
    for (double r : star.radius) sum_r += r;
    star.mean_radius = sum_r / k;
    return true;
}

namespace {

// p lies strictly inside every star triangle's kernel condition.
bool in_kernel(const StarMap& star, const Eigen::Vector2d& p, double eps)
{
    const double min_area = eps * star.mean_radius * star.mean_radius;
    for (std::size_t j = 0; j < star.triangle_count(); ++j) {
        const int a = static_cast<int>(j), b = star.next(static_cast<int>(j));
        if (!(orient2d(p, star.p[a], star.p[b]) > min_area)) return false;
    }
    return true;
}

// The star triangle (by polar angle) that contains p, and p's barycentrics in (0, p_j, p_j+1).
int containing_triangle(const StarMap& star, const Eigen::Vector2d& p, Bary& b)
{
    double a = fast_atan2(p.y(), p.x());
    if (a < 0.0) a += 2.0 * M_PI;
    const int n = static_cast<int>(star.triangle_count());
    const int k = static_cast<int>(star.ring.size());
    int j = n - 1;
    for (int i = 0; i < n; ++i) {
        const double end = i + 1 < k ? star.phi[i + 1] : 2.0 * M_PI;  // the last one closes the ring
        if (a < end) {
            j = i;
            break;
        }
    }
    const Eigen::Vector2d o(0.0, 0.0);
    const Eigen::Vector2d& q1 = star.p[j];
    const Eigen::Vector2d& q2 = star.p[star.next(j)];
    const double area = orient2d(o, q1, q2);
    b = clamp_bary({orient2d(p, q1, q2) / area, orient2d(p, q2, o) / area, orient2d(p, o, q1) / area});
    return j;
}

// The side normals of a star's curve and corner vertices (SurfaceMap::append_side_normals),
// gathered once per vertex and move: each face of the star takes from each of its corners the
// one closest to its own normal, and a vertex is a corner of two faces (the centre of all of
// them) in every try of a move. A smooth vertex has one normal, cached in the work mesh, read
// as it is. The ring's stay while the centre moves; the centre's are gathered where it stands.
class StarNormals {
public:
    void begin_move(const StarMap& star)
    {
        normals_.clear();
        first_.assign(star.ring.size() + 1, -1);
        count_.assign(star.ring.size() + 1, 0);
    }
    void centre_moved(const StarMap& star) { first_[star.ring.size()] = -1; }
    /// Ring vertex j's normal facing `face_normal`; j = ring size for the centre.
    Vec3 facing(const WorkMesh& work, const SurfaceMap& map, const StarMap& star, std::size_t j, const Vec3& face_normal)
    {
        const auto u = j < star.ring.size() ? star.ring[j] : star.center;
        if (work.type(u) == VertexType::Smooth) return work.surface_normal(u);
        if (first_[j] < 0) {
            first_[j] = static_cast<int>(normals_.size());
            map.append_side_normals(work, u, normals_);
            count_[j] = static_cast<int>(normals_.size()) - first_[j];
        }
        const Vec3* first = normals_.data() + first_[j];
        return SurfaceMap::closest_normal(first, first + count_[j], face_normal);
    }

private:
    std::vector<Vec3> normals_;
    std::vector<int> first_, count_;  // vertex j's normals: count_[j] from first_[j], or first_[j] = -1
};

// Star triangle j with the centre at xv, and the surface normals facing it.
FaceSample star_face(const WorkMesh& work, const SurfaceMap& map, StarNormals& normals, const StarMap& star,
                     std::size_t j, const Vec3& xv)
{
    const TriMesh& m = work.mesh;
    const std::size_t next = static_cast<std::size_t>(star.next(static_cast<int>(j)));
    FaceSample f;
    f.x[0] = xv;
    f.x[1] = m.point(star.ring[j]);
    f.x[2] = m.point(star.ring[next]);
    Vec3 nf = (f.x[1] - f.x[0]) % (f.x[2] - f.x[0]);
    const double len = nf.norm();
    if (len > 0.0) nf /= len;
    f.n[0] = normals.facing(work, map, star, star.ring.size(), nf);
    f.n[1] = normals.facing(work, map, star, j, nf);
    f.n[2] = normals.facing(work, map, star, next, nf);
    return f;
}

// The star's worst fidelity error as it is, at least 1 (admissible stars count as 1).
double star_worst_error(const WorkMesh& work, const SurfaceMap& map, const StarMap& star, const FidelityThresholds& t,
                        StarNormals& normals)
{
    normals.centre_moved(star);
    double worst = 1.0;
    const Vec3 x = work.mesh.point(star.center);
    for (std::size_t j = 0; j < star.triangle_count(); ++j)
        worst = std::max(worst, fidelity_error(star_face(work, map, normals, star, j, x), t));
    return worst;
}

// The point of M_O a move of a curve vertex to `goal` (its x, in the map) reaches: by arc length
// along the original curve. Refused when one of its two curve edges would
// pass farther from the curve it stands for than Tuning::curve_chord_gap of its length (face
// normals do not see a chord cutting across a bend of a boundary spread over a few input edges:
// blobby_3cc, seed 42, had one 9.1e-3 of the diagonal off a boundary turning 100 deg over four
// edges), unless the gap shrinks (docs/DESIGN.md#curve-chords).
MoveRefusal lift_along_curve(const WorkMesh& work, SurfaceMap& map, const StarMap& star, const Eigen::Vector2d& goal,
                             const MoveOptions& options, SurfacePoint& new_point, double& new_arc)
{
    const TriMesh& m = work.mesh;
    const auto v = star.center;
    const double t = goal.x();
    const int toward = t > 0.0 ? star.curve_forward : star.curve_backward;
    const double r = star.radius[toward];
    const double lambda = std::min(r > 0.0 ? std::abs(t) / r : 0.0, 0.9);
    const double unwrapped = work.arc(v) + lambda * map.arc_offset(work, v, star.ring[toward]);
    new_arc = map.wrap_arc(work.curve(v), unwrapped);
    new_point = map.point_on_curve(work.curve(v), new_arc);
    const Vec3 moved = map.position(new_point);
    for (int side : {star.curve_forward, star.curve_backward}) {
        const auto u = star.ring[side];
        const double su = work.arc(v) + map.arc_offset(work, v, u);
        const Vec3& xu = m.point(u);
        const double gap = map.curve_chord_gap(work.curve(v), unwrapped, su, moved, xu);
        if (gap > options.curve_chord_gap * (xu - moved).norm() &&
            gap > map.curve_chord_gap(work.curve(v), work.arc(v), su, m.point(v), xu))
            return MoveRefusal::Inadmissible;
    }
    return MoveRefusal::None;
}

// With options.keep_min_angle: the star's smallest 3-D angle at new_x is not below the one at
// the vertex's place, or stays above the floor (smooth vertices only: with it, boundary vertices
// sliding along the rim raised the mushroom's error; docs/DESIGN.md#best-angle-passes).
// Smallest angles compared by their tangents (min_angle_tan).
bool keeps_min_angle(const TriMesh& m, const StarMap& star, const Vec3& new_x, const MoveOptions& options, bool on_curve)
{
    if (!options.keep_min_angle) return true;
    const Vec3& old_x = m.point(star.center);
    double before = HUGE_VAL, after = HUGE_VAL;
    for (std::size_t j = 0; j < star.triangle_count(); ++j) {
        const Vec3& xa = m.point(star.ring[j]);
        const Vec3& xb = m.point(star.ring[star.next(static_cast<int>(j))]);
        before = std::min(before, min_angle_tan(old_x, xa, xb));
        after = std::min(after, min_angle_tan(new_x, xa, xb));
    }
    const double floor = on_curve ? HUGE_VAL : min_angle_tan_bound(options.min_angle_floor_rad);
    return !(after < before && after < floor);
}

// One attempt of move_vertex at `goal` (inside the kernel): lift, validate, apply or leave v as
// it was. `old_worst`: star_worst_error before the move, for move_vertex's second try (faces no
// worse than it times 1 + no_worse_tolerance are accepted); 0 for the first try (admissible
// faces only).
MoveRefusal try_move(WorkMesh& work, SurfaceMap& map, const StarMap& star, const Eigen::Vector2d& goal,
                     const MoveOptions& options, double old_worst, StarNormals& normals)
{
    TriMesh& m = work.mesh;
    const auto v = star.center;
    const bool on_curve = work.type(v) == VertexType::Curve;
    // lift onto M_O
    SurfacePoint new_point;
    double new_arc = work.arc(v);
    if (on_curve) {
        const MoveRefusal r = lift_along_curve(work, map, star, goal, options, new_point, new_arc);
        if (r != MoveRefusal::None) return r;
    } else {
        Bary b;
        const int j = containing_triangle(star, goal, b);
        const auto lifted = map.lift(work, {v, star.ring[j], star.ring[star.next(j)]}, b, 0);
        if (!lifted) return MoveRefusal::PatchFailed;
        // A smooth vertex stays in its island: the chords of M along a zig-zag constraint curve
        // leave room in the star to step across the curve itself (docs/DESIGN.md#constraint-curves).
        if (!map.features().same_island(work.surface(v).face, lifted->face)) return MoveRefusal::OutsideKernel;
        new_point = *lifted;
    }
    const Vec3 new_x = map.position(new_point);

    // validate the 3-D star: no fold-over, every face admissible (paper §2.2)
    if (!keeps_min_angle(m, star, new_x, options, on_curve)) return MoveRefusal::NoGain;
    const VertexPlace old_place = VertexPlace::of(work, v);
    for (std::size_t j = 0; j < star.triangle_count(); ++j) {
        const auto a = star.ring[j], b = star.ring[star.next(static_cast<int>(j))];
        const Vec3 old_n = (m.point(a) - old_place.x) % (m.point(b) - old_place.x);
        const Vec3 new_n = (m.point(a) - new_x) % (m.point(b) - new_x);
        if (!((old_n | new_n) > 0.0)) return MoveRefusal::FoldOver;
    }
    // evaluate the side normals with the vertex at its new place
    work.set_surface(v, new_point, map.normal(new_point));
    if (on_curve) work.set_curve_position(v, work.curve(v), new_arc);
    m.point(v) = new_x;
    normals.centre_moved(star);
    bool admissible = true;
    for (std::size_t j = 0; j < star.triangle_count() && admissible; ++j) {
        const FaceSample f = star_face(work, map, normals, star, j, new_x);
        // Moves give admissible faces (a "no worse" rule for every move, as collapses have,
        // raised the error: docs/DESIGN.md#no-worse-rules), except in move_vertex's second try
        // (old_worst > 0), which checks the gap to M_O, for stars that fail the test already
        // (old_worst > 1) or, with a worsening tolerance, for any star: thin parts had stars just
        // admissible whose every move made one face a little worse than 1
        // (docs/DESIGN.md#worsening-tolerance).
        const bool relaxed = old_worst > 1.0 || (old_worst > 0.0 && options.no_worse_tolerance > 0.0);
        admissible = is_admissible(f, options.fidelity, map.min_twice_area()) ||
                     (relaxed && fidelity_error(f, options.fidelity) <= old_worst * (1.0 + options.no_worse_tolerance));
    }
    if (!admissible) {
        old_place.restore(work, v);
        return MoveRefusal::Inadmissible;
    }
    return MoveRefusal::None;
}

}  // namespace

double star_gap(const WorkMesh& work, SurfaceMap& map, TriMesh::VertexHandle v)
{
    const TriMesh& m = work.mesh;
    double gap = 0.0;
    for (auto h : m.voh_range(v)) {
        if (!m.face_handle(h).is_valid()) continue;
        const auto a = m.to_vertex_handle(h), b = m.to_vertex_handle(m.next_halfedge_handle(h));
        const auto lifted = map.lift(work, {v, a, b}, {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}, 0);
        if (!lifted) return HUGE_VAL;
        gap = std::max(gap, (map.position(*lifted) - (m.point(v) + m.point(a) + m.point(b)) / 3.0).norm());
    }
    return gap;
}

MoveRefusal move_vertex(WorkMesh& work, SurfaceMap& map, const StarMap& star, const Eigen::Vector2d& target,
                        const MoveOptions& options, MoveStats& stats)
{
    const auto v = star.center;
    const bool on_curve = work.type(v) == VertexType::Curve;
    Eigen::Vector2d goal = on_curve ? Eigen::Vector2d(target.x(), 0.0) : target;

    // back off towards the current position until the target is in the kernel
    bool inside = in_kernel(star, goal, options.kernel_epsilon);
    int halvings = 0;
    while (!inside && halvings < options.max_halvings) {
        goal *= 0.5;
        ++halvings;
        inside = in_kernel(star, goal, options.kernel_epsilon);
    }
    auto refuse = [&](MoveRefusal r) {
        stats.count(r);
        return r;
    };
    if (!inside) return refuse(MoveRefusal::OutsideKernel);
    thread_local StarNormals normals;  // every move of every pass: no allocation
    normals.begin_move(star);

    // A step refused for fidelity or for the smallest angle is retried at half length
    // (`refused_step_halvings` times): a shorter move in the same direction often passes
    // where the full one cannot, which is what a line search would find
    // (docs/DESIGN.md#step-halvings).
    auto attempts = [&](double old_worst) {
        MoveRefusal r = MoveRefusal::None;
        Eigen::Vector2d step = goal;
        for (int attempt = 0; attempt <= options.refused_step_halvings; ++attempt, step *= 0.5) {
            r = try_move(work, map, star, step, options, old_worst, normals);
            if (r != MoveRefusal::Inadmissible && r != MoveRefusal::NoGain) break;
        }
        return r;
    };
    MoveRefusal r = attempts(0.0);  // admissible faces only
    if (r == MoveRefusal::Inadmissible && options.relaxed_gap_fraction > 0.0) {
        // the second try: faces no worse than the star's worst, if the gap to M_O stays small
        const double limit = std::max(star_gap(work, map, v), options.relaxed_gap_fraction * star.mean_radius);
        const VertexPlace old_place = VertexPlace::of(work, v);
        r = attempts(star_worst_error(work, map, star, options.fidelity, normals));
        if (r == MoveRefusal::None && star_gap(work, map, v) > limit) {
            old_place.restore(work, v);
            r = MoveRefusal::Inadmissible;
        }
    }
    if (r != MoveRefusal::None) return refuse(r);
    if (halvings > 0) ++stats.backed_off;
    stats.count(MoveRefusal::None);
    return MoveRefusal::None;
}

bool area_target(const StarMap& star, const std::vector<double>& mu, Eigen::Vector2d& target)
{
    // A_i(x, y) = c_i + a_i x + b_i y, the signed area of (p, p_i, p_i+1); the total A = sum c_i
    // does not depend on (x, y), so Eq. 4 is linear least squares in (x, y).
    const std::size_t n = star.triangle_count();
    if (mu.size() != n || n == 0) return false;
    thread_local std::vector<double> a, b, c;  // every move of every pass: no allocation
    a.resize(n);
    b.resize(n);
    c.resize(n);
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& p = star.p[i];
        const Eigen::Vector2d& q = star.p[star.next(static_cast<int>(i))];
        c[i] = 0.5 * (p.x() * q.y() - q.x() * p.y());
        a[i] = 0.5 * (p.y() - q.y());
        b[i] = 0.5 * (q.x() - p.x());
        total += c[i];
    }
    double saa = 0.0, sab = 0.0, sbb = 0.0, sar = 0.0, sbr = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = mu[i] * total - c[i];
        saa += a[i] * a[i];
        sab += a[i] * b[i];
        sbb += b[i] * b[i];
        sar += a[i] * r;
        sbr += b[i] * r;
    }
    if (star.curve_forward >= 0) {  // curve vertex: the 1-D minimiser along the x-axis
        if (!(saa > 1e-12 * star.mean_radius * star.mean_radius * star.mean_radius * star.mean_radius)) return false;
        target = Eigen::Vector2d(sar / saa, 0.0);
        return true;
    }
    const double det = saa * sbb - sab * sab;
    if (!(det > 1e-12 * (saa + sbb) * (saa + sbb))) return false;
    target = Eigen::Vector2d((sbb * sar - sab * sbr) / det, (saa * sbr - sab * sar) / det);
    return true;
}

bool centroid_target(const StarMap& star, Eigen::Vector2d& target)
{
    Eigen::Vector2d sum(0.0, 0.0);
    double total = 0.0;
    for (std::size_t i = 0; i < star.triangle_count(); ++i) {
        const Eigen::Vector2d& p = star.p[i];
        const Eigen::Vector2d& q = star.p[star.next(static_cast<int>(i))];
        const double area = 0.5 * std::abs(p.x() * q.y() - q.x() * p.y());  // of (0, p, q)
        sum += area * (p + q) / 3.0;
        total += area;
    }
    if (!(total > 0.0)) return false;
    target = sum / total;
    if (star.curve_forward >= 0) target.y() = 0.0;  // curve vertices move along the x-axis
    return true;
}

namespace {

// star_angles with a bound: gives up (false) as soon as the sum cannot exceed `above`, no
// triangle's smallest angle being over pi / 3 (plus a margin far above atan2's rounding), so
// that best_angle_target evaluates only the candidates that can win in full; the sum of one
// that is evaluated in full is the same to the bit.
bool star_angles_above(const StarMap& star, const Eigen::Vector2d& c, double above, double& smallest, double& sum)
{
    constexpr double kLargestSmallestAngle = M_PI / 3.0 + 1e-9;
    double low = M_PI, total = 0.0;
    const std::size_t n = star.triangle_count();
    for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Vector2d& p = star.p[j];
        const Eigen::Vector2d& q = star.p[star.next(static_cast<int>(j))];
        const double twice_area = orient2d(c, p, q);
        if (!(twice_area > 0.0)) return false;
        // the smallest angle is opposite the shortest side (min_triangle_angle, in 2-D)
        const double cp = (p - c).squaredNorm(), pq = (q - p).squaredNorm(), qc = (c - q).squaredNorm();
        const double dot = pq <= cp && pq <= qc ? (p - c).dot(q - c) : qc <= cp ? (q - p).dot(c - p) : (c - q).dot(p - q);
        const double a = fast_atan2(twice_area, dot);
        low = std::min(low, a);
        total += a;
        if (total + static_cast<double>(n - j - 1) * kLargestSmallestAngle <= above) return false;
    }
    smallest = low;
    sum = total;
    return true;
}

}  // namespace

bool star_angles(const StarMap& star, const Eigen::Vector2d& c, double& smallest, double& sum)
{
    return star_angles_above(star, c, -HUGE_VAL, smallest, sum);
}

bool best_angle_target(const StarMap& star, Eigen::Vector2d& target)
{
    auto score = [&](const Eigen::Vector2d& c, double above) {
        double smallest, sum;
        return star_angles_above(star, c, above, smallest, sum) ? sum : -1.0;
    };
    double best = score(Eigen::Vector2d::Zero(), -HUGE_VAL) + 1e-3;
    bool found = false;
    for_each_nearby_point(star, {0.05, 0.15}, 6, [&](const Eigen::Vector2d& c) {
        const double s = score(c, best);
        if (s > best) {
            best = s;
            target = c;
            found = true;
        }
    });
    return found;
}

bool angle_target(const StarMap& star, Eigen::Vector2d& target)
{
    const int k = static_cast<int>(star.ring.size());
    const Eigen::Vector2d p(0.0, 0.0);
    Eigen::Vector2d sum(0.0, 0.0);
    double weights = 0.0;
    // in an open fan only the inner neighbours have two star triangles
    const int first = star.closed ? 0 : 1, last = star.closed ? k - 1 : k - 2;
    for (int j = first; j <= last; ++j) {
        const Eigen::Vector2d& pj = star.p[j];
        const Eigen::Vector2d& next = star.p[(j + 1) % k];
        const Eigen::Vector2d& prev = star.p[(j + k - 1) % k];
        const Eigen::Vector2d to_next = next - pj, to_p = p - pj, to_prev = prev - pj;
        // alpha: sweeping counter-clockwise at p_j from p_j+1 passes p, then reaches p_j-1. The
        // two parts are angles of the star triangles at p_j, each in (0, pi) for a valid star, so
        // alpha in (0, 2 pi) is the counter-clockwise angle from p_j+1 to p_j-1: one atan2, and
        // the half-angle rotation from cos alpha without sin/cos calls.
        const double len_next = to_next.norm(), len_prev = to_prev.norm();
        if (!(len_next > 0.0) || !(len_prev > 0.0)) return false;
        const Eigen::Vector2d dir = to_next / len_next, back = to_prev / len_prev;
        const double cos_a = std::clamp(dir.dot(back), -1.0, 1.0), sin_a = dir.x() * back.y() - dir.y() * back.x();
        double alpha = fast_atan2(sin_a, cos_a);
        if (alpha < 0.0) alpha += 2.0 * M_PI;
        if (!(alpha > 1e-9)) return false;
        const double cos_half = std::copysign(std::sqrt(0.5 * (1.0 + cos_a)), sin_a);
        const double sin_half = std::sqrt(0.5 * (1.0 - cos_a));
        const Eigen::Vector2d rotated(cos_half * dir.x() - sin_half * dir.y(), sin_half * dir.x() + cos_half * dir.y());
        const double w = 1.0 / (alpha * alpha);
        sum += w * (pj + to_p.norm() * rotated);
        weights += w;
    }
    if (!(weights > 0.0)) return false;
    target = sum / weights;
    if (star.curve_forward >= 0) target.y() = 0.0;  // curve vertices move along the x-axis
    return true;
}

}  // namespace esr
