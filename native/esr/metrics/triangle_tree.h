// esr/metrics/triangle_tree.h: a bounding-volume hierarchy over a mesh's triangles for exact closest-point
// queries. Used to measure distances between surfaces (metrics.h, Metro-style sampling).
#pragma once

#include "esr/core/mesh.h"

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <vector>

namespace esr {

/// Closest point on triangle (a, b, c) to q (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

class TriangleTree {
public:
    /// Copies the live faces of `mesh`; the tree does not refer to the mesh afterwards.
    explicit TriangleTree(const TriMesh& mesh);

    struct Nearest {
        double squared_distance = std::numeric_limits<double>::infinity();
        Eigen::Vector3d point = Eigen::Vector3d::Zero();
        std::size_t triangle = 0;  // index into the mesh's live faces, in iteration order
    };

    /// The closest point of the surface to q. `bound_squared` is an upper bound on the answer
    /// (the previous sample's distance plus the step between them, squared): farther boxes are
    /// skipped. A bound that proves too small costs a second, unbounded search, never a wrong answer.
    Nearest nearest(const Eigen::Vector3d& q,
                    double bound_squared = std::numeric_limits<double>::infinity()) const;

    std::size_t triangle_count() const { return corners_.size() / 3; }

private:
    struct Node {
        Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
        std::size_t first = 0, count = 0;  // leaf: triangles order_[first, first + count)
        std::size_t left = 0, right = 0;   // inner node when count == 0
    };
    std::vector<Eigen::Vector3d> corners_;  // 3 per triangle
    std::vector<std::size_t> order_;        // triangle indices, grouped by leaf
    std::vector<Node> nodes_;
};

}  // namespace esr
