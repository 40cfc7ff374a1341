// esr/surface/density.h: the density function Psi of paper §3.3.3 (docs/DESIGN.md#density): a target relative
// triangle area per original vertex, from discrete curvature (Dyn et al. 2001), truncated,
// smoothed, raised to the contrast gamma and scaled by the user's painted weights.
#pragma once

#include "esr/surface/features.h"
#include "esr/core/mesh.h"
#include "esr/core/tuning.h"
#include "esr/surface/pn_triangles.h"

#include <vector>

namespace esr {

struct DensityOptions {
    double curvature_alpha = 0.5;       // alpha; beta = 1 - alpha
    double contrast = 0.0;              // gamma; 0 = uniform
    int smoothing_iterations = 5;       // k_smooth
    double smoothing_step = Tuning{}.density_smoothing_step;  // lambda of the Jacobi update
    double low_percentile = Tuning{}.density_low_percentile, high_percentile = Tuning{}.density_high_percentile;
    // rho_max: largest / smallest target area before the contrast (docs/DESIGN.md#density-truncation)
    double max_ratio = Tuning{}.density_max_ratio;
    double painted_density_ratio = 4.0; // vertex density at weight 1 over weight 0
};

/// Gaussian curvature by angle deficit and |mean curvature| by the dihedral-angle formula, per
/// vertex, over one third of the incident area (Dyn et al.). Boundary vertices get 0.
struct Curvature {
    std::vector<double> gaussian;
    std::vector<double> mean_abs;
};
Curvature discrete_curvature(const TriMesh& original);

class Density {
public:
    /// Psi per original vertex. `painted_weights` (empty, or one per vertex in [0, 1]) multiplies
    /// the target area by painted_density_ratio^-w, i.e. weight 1 asks for that many times the
    /// vertex density. Feature and boundary vertices take the mean of their smooth neighbours.
    Density(const TriMesh& original, const Features& features, const DensityOptions& options,
            const std::vector<double>& painted_weights = {});

    /// Psi at a point of M_O: barycentric interpolation of the corner values (paper §3.3.3).
    double at(const TriMesh& original, TriMesh::FaceHandle f, const Bary& b) const;
    double vertex_value(TriMesh::VertexHandle v) const { return psi_[v.idx()]; }
    bool uniform() const { return uniform_; }

private:
    std::vector<double> psi_;
    bool uniform_ = true;
};

}  // namespace esr
