// esr/pipeline/relocation.h: the local 2-D map of a vertex star (paper §3.1) and the relocation
// primitive that moves a vertex inside that map and lifts it back onto M_O (§3.2), with the
// targets of the stages (docs/DESIGN.md#relocation).
#pragma once

#include "esr/core/stats_fields.h"
#include "esr/core/tuning.h"
#include "esr/surface/fidelity.h"
#include "esr/tracking/surface_map.h"
#include "esr/tracking/work_mesh.h"

#include <Eigen/Core>

#include <cstddef>
#include <cmath>
#include <initializer_list>
#include <vector>

namespace esr {

/// The star of a vertex v of M flattened around v = (0, 0): edge lengths kept, angles at v
/// scaled to sum 2 pi (interior), or pi per side of a feature curve, or pi for a boundary fan.
struct StarMap {
    TriMesh::VertexHandle center;
    std::vector<TriMesh::VertexHandle> ring;  // neighbours v_0..v_{k-1}, counter-clockwise
    std::vector<Eigen::Vector2d> p;           // their positions in the map
    std::vector<double> phi;                  // their polar angles, phi[0] = 0, increasing
    std::vector<double> radius;               // |x(v_j) - x(v)|
    bool closed = true;  // false for a boundary fan: triangles (v, v_j, v_j+1) for j < k - 1
    /// Curve vertices: the ring indices of the two curve neighbours, at phi = 0 and phi = pi.
    int curve_forward = -1, curve_backward = -1;
    double mean_radius = 0.0;

    std::size_t triangle_count() const { return closed ? ring.size() : ring.size() - 1; }
    int next(int j) const { return (j + 1) % static_cast<int>(ring.size()); }
};

/// Builds the map of `v`. False (and no map) for corners and for stars whose scaled angles
/// fall outside (1e-6, pi - 1e-6), e.g. a valence-3 vertex with one dominant angle.
bool build_star_map(const WorkMesh& work, TriMesh::VertexHandle v, StarMap& star);

/// Where a vertex of M is, on M_O (surface point and normal), along its curve and in 3-D: what
/// a move changes, so that a move taken back is exactly undone.
struct VertexPlace {
    SurfacePoint point;
    Vec3 normal;
    double arc = 0.0;
    Vec3 x;

    static VertexPlace of(const WorkMesh& work, TriMesh::VertexHandle v);
    void restore(WorkMesh& work, TriMesh::VertexHandle v) const;
};

/// Why a move was not made. A refused move leaves M exactly as it was.
enum class MoveRefusal {
    None,
    OutsideKernel,  // the 2-D target folds a star triangle (even after back-off), or its lift
                    // leaves a smooth vertex's island (docs/DESIGN.md#constraint-curves)
    PatchFailed,    // no patch could be built to lift the point
    FoldOver,       // a star face would turn over in 3-D
    Inadmissible,   // a star face would fail E_smth or E_dist
    NoGain,         // the star's smallest angle would shrink (when keep_min_angle is set)
};

struct MoveStats {
    std::size_t moved = 0;
    std::size_t outside_kernel = 0;
    std::size_t patch_failed = 0;
    std::size_t fold_over = 0;
    std::size_t inadmissible = 0;
    std::size_t no_gain = 0;
    std::size_t backed_off = 0;  // moved, but only part of the way (the target halved into the kernel)

    std::size_t refused() const { return outside_kernel + patch_failed + fold_over + inadmissible + no_gain; }
    MoveStats& operator+=(const MoveStats& o)
    {
        combine(*this, o);
        return *this;
    }
    void count(MoveRefusal r);

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        visit("moved", &MoveStats::moved);
        visit("refused_outside_kernel", &MoveStats::outside_kernel);
        visit("refused_patch", &MoveStats::patch_failed);
        visit("refused_fold_over", &MoveStats::fold_over);
        visit("refused_fidelity", &MoveStats::inadmissible);
        visit("refused_min_angle", &MoveStats::no_gain);
        visit("backed_off", &MoveStats::backed_off);
    }
};

struct MoveOptions {
    FidelityThresholds fidelity;
    int max_halvings = Tuning{}.kernel_halvings;  // back-off: try p + tau (p_new - p), tau = 1/2, 1/4, ...
    double kernel_epsilon = 1e-6;  // orient(p_new, p_j, p_j+1) > eps * mean_radius^2
    bool keep_min_angle = false;   // refuse moves that lower the star's smallest 3-D angle
    double min_angle_floor_rad = HUGE_VAL;  // ... unless it stays at or above this (smooth vertices)
    int refused_step_halvings = Tuning{}.refused_step_halvings;  // a move refused for fidelity or angle is retried this often at half length
    /// A curve edge may pass at most this fraction of its length from its input curve.
    double curve_chord_gap = Tuning{}.curve_chord_gap;
    /// When > 0, a move refused for fidelity is tried again accepting, where the star already
    /// fails the fidelity test, faces no worse (in fidelity error) than its worst, and kept if
    /// the star's gap to M_O (star_gap) stays under max(its gap before, this x mean radius).
    /// 0: no second try.
    double relaxed_gap_fraction = 0.0;
    /// In that second try a face may end up to this fraction worse than the star's worst (than 1
    /// for a star whose faces are all admissible; 0: no worse, and admissible stars stay so).
    double no_worse_tolerance = 0.0;
};

/// Moves the star's centre towards `target` in the map (the x-axis for curve vertices, whose
/// y is ignored), lifts it onto M_O and accepts it if no star face folds over or becomes
/// inadmissible. On acceptance updates the vertex's surface point, curve position and 3-D
/// point. Counts the outcome in `stats`.
MoveRefusal move_vertex(WorkMesh& work, SurfaceMap& map, const StarMap& star, const Eigen::Vector2d& target,
                        const MoveOptions& options, MoveStats& stats);

/// The largest distance between the centroid of a face around v and its lift onto M_O.
double star_gap(const WorkMesh& work, SurfaceMap& map, TriMesh::VertexHandle v);

/// Area-based target of paper §3.3.2 (Eq. 3-4): the point whose star triangles' areas best match
/// mu[j] x (total area), mu summing to 1, one per star triangle; the least-squares problem is
/// linear in the point. Curve vertices get the 1-D minimiser on the x-axis. False when the
/// system is singular.
bool area_target(const StarMap& star, const std::vector<double>& mu, Eigen::Vector2d& target);

/// Tangential relaxation: the centroid of the star's triangles weighted by their areas in the
/// map, which is the area centroid of the star polygon (the x-axis component for curve
/// vertices). False for a star without area.
bool centroid_target(const StarMap& star, Eigen::Vector2d& target);

/// Over the star's triangles with the centre at c in the map: the smallest angle and the sum of
/// each triangle's smallest angle. False (nothing set) when a triangle folds.
bool star_angles(const StarMap& star, const Eigen::Vector2d& c, double& smallest, double& sum);

/// Calls visit(point) for points near the star's centre, in this order: the angle target, the
/// centroid target, then steps of r x mean radius for each r of `radii` in `directions`
/// directions (both ways along the x-axis for a curve vertex).
template <class Visit>
void for_each_nearby_point(const StarMap& star, std::initializer_list<double> radii, int directions, Visit&& visit);

/// The best of the nearby points (radii 0.05 and 0.15, six directions) by the sum of the star
/// triangles' smallest angles in the map. False when none beats the centre by 1e-3 rad.
bool best_angle_target(const StarMap& star, Eigen::Vector2d& target);

/// Weighted angle-based target (paper §3.1, its reference [25]: Surazhsky & Gotsman): each
/// neighbour proposes the point on the bisector of its star-polygon angle, weighted by
/// 1/angle^2.
bool angle_target(const StarMap& star, Eigen::Vector2d& target);

template <class Visit>
void for_each_nearby_point(const StarMap& star, std::initializer_list<double> radii, int directions, Visit&& visit)
{
    Eigen::Vector2d t;
    if (angle_target(star, t)) visit(t);
    if (centroid_target(star, t)) visit(t);
    const bool on_curve = star.curve_forward >= 0;
    if (on_curve) directions = 2;
    // the directions by one rotation each, not a sincos each (they were 3 % of the cow's run)
    const Eigen::Vector2d turn(std::cos(2.0 * M_PI / directions), std::sin(2.0 * M_PI / directions));
    for (double r : radii) {
        Eigen::Vector2d u(1.0, 0.0);
        for (int k = 0; k < directions; ++k) {
            visit(Eigen::Vector2d(r * star.mean_radius * u.x(), on_curve ? 0.0 : r * star.mean_radius * u.y()));
            u = Eigen::Vector2d(u.x() * turn.x() - u.y() * turn.y(), u.x() * turn.y() + u.y() * turn.x());
        }
    }
}

}  // namespace esr
