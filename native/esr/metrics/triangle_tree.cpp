#include "esr/metrics/triangle_tree.h"

#include <algorithm>
#include <array>

namespace esr {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = q - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const Eigen::Vector3d bp = q - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
    const Eigen::Vector3d cp = q - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = va + vb + vc;
    if (!(std::abs(denom) > 0.0)) return a;  // zero-area triangle: its corner a is on it
    return a + ab * (vb / denom) + ac * (vc / denom);
}

namespace {
constexpr std::size_t kLeafSize = 4;

double squared_distance_to_box(const Eigen::Vector3d& q, const Eigen::Vector3d& lo,
                               const Eigen::Vector3d& hi)
{
    const Eigen::Vector3d d = (lo - q).cwiseMax(q - hi).cwiseMax(0.0);
    return d.squaredNorm();
}
}  // namespace

TriangleTree::TriangleTree(const TriMesh& mesh)
{
    for (auto f : mesh.faces())
        for (auto v : mesh.fv_range(f)) {
            const auto& p = mesh.point(v);
            corners_.emplace_back(p[0], p[1], p[2]);
        }
    const std::size_t n = triangle_count();
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = i;
    if (n == 0) return;

    std::vector<Eigen::Vector3d> centroid(n);
    for (std::size_t i = 0; i < n; ++i)
        centroid[i] = (corners_[3 * i] + corners_[3 * i + 1] + corners_[3 * i + 2]) / 3.0;

    // Top-down median split on the longest axis of the centroid box, with an explicit stack.
    nodes_.reserve(2 * n / kLeafSize + 1);
    nodes_.push_back(Node{});
    struct Task { std::size_t node, first, count; };
    std::vector<Task> stack{{0, 0, n}};
    while (!stack.empty()) {
        const Task task = stack.back();
        stack.pop_back();
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
        Eigen::Vector3d hi = -lo, clo = lo, chi = hi;
        for (std::size_t k = task.first; k < task.first + task.count; ++k) {
            const std::size_t t = order_[k];
            for (int c = 0; c < 3; ++c) {
                lo = lo.cwiseMin(corners_[3 * t + c]);
                hi = hi.cwiseMax(corners_[3 * t + c]);
            }
            clo = clo.cwiseMin(centroid[t]);
            chi = chi.cwiseMax(centroid[t]);
        }
        nodes_[task.node].lo = lo;
        nodes_[task.node].hi = hi;
        if (task.count <= kLeafSize) {
            nodes_[task.node].first = task.first;
            nodes_[task.node].count = task.count;
            continue;
        }
        int axis = 0;
        (chi - clo).maxCoeff(&axis);
        const std::size_t half = task.count / 2;
        auto begin = order_.begin() + static_cast<std::ptrdiff_t>(task.first);
        std::nth_element(begin, begin + static_cast<std::ptrdiff_t>(half),
                         begin + static_cast<std::ptrdiff_t>(task.count),
                         [&](std::size_t x, std::size_t y) { return centroid[x][axis] < centroid[y][axis]; });
        const std::size_t left = nodes_.size();
        nodes_.push_back(Node{});
        nodes_.push_back(Node{});
        nodes_[task.node].left = left;
        nodes_[task.node].right = left + 1;
        stack.push_back({left, task.first, half});
        stack.push_back({left + 1, task.first + half, task.count - half});
    }
}

TriangleTree::Nearest TriangleTree::nearest(const Eigen::Vector3d& q, double bound_squared) const
{
    Nearest best;
    best.squared_distance = bound_squared;
    bool found = false;
    std::vector<std::pair<double, std::size_t>> stack;  // (squared distance to box, node)
    if (!nodes_.empty()) stack.emplace_back(squared_distance_to_box(q, nodes_[0].lo, nodes_[0].hi), 0);
    while (!stack.empty()) {
        const auto [box_d2, index] = stack.back();
        stack.pop_back();
        if (box_d2 > best.squared_distance) continue;
        const Node& node = nodes_[index];
        if (node.count > 0) {
            for (std::size_t k = node.first; k < node.first + node.count; ++k) {
                const std::size_t t = order_[k];
                const Eigen::Vector3d p =
                    closest_point_on_triangle(q, corners_[3 * t], corners_[3 * t + 1], corners_[3 * t + 2]);
                const double d2 = (p - q).squaredNorm();
                if (d2 <= best.squared_distance) {
                    best.squared_distance = d2;
                    best.point = p;
                    best.triangle = t;
                    found = true;
                }
            }
            continue;
        }
        const double dl = squared_distance_to_box(q, nodes_[node.left].lo, nodes_[node.left].hi);
        const double dr = squared_distance_to_box(q, nodes_[node.right].lo, nodes_[node.right].hi);
        // Push the farther child first so the nearer one is searched first.
        if (dl < dr) {
            stack.emplace_back(dr, node.right);
            stack.emplace_back(dl, node.left);
        } else {
            stack.emplace_back(dl, node.left);
            stack.emplace_back(dr, node.right);
        }
    }
    // A bound below the true distance (rounding in the caller's estimate) finds nothing:
    // search again without it.
    if (!found && !nodes_.empty() && bound_squared < std::numeric_limits<double>::infinity())
        return nearest(q);
    return best;
}

}  // namespace esr
