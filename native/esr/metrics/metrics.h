// esr/metrics/metrics.h: the quality measures of the paper's Table 1 (§6: irregular vertices, the
// smallest angles, the Hausdorff error over the bounding-box diagonal as Metro measures it) and
// the topology of a mesh. Used for the CLI report, the regression bounds and the add-on's summary.
#pragma once

#include "esr/core/angles.h"
#include "esr/core/mesh.h"
#include "esr/core/progress.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace esr {

/// Connected components, boundary loops and the Euler characteristic chi = V - E + F.
/// genus = sum over components of (2 - chi_c - boundary_loops_c) / 2.
struct Topology {
    std::size_t components = 0;
    std::size_t boundary_loops = 0;
    std::int64_t euler_characteristic = 0;
    std::int64_t genus = 0;
};
Topology measure_topology(const TriMesh& mesh);

struct MeshQuality {
    std::size_t vertex_count = 0;
    std::size_t face_count = 0;
    std::size_t edge_count = 0;
    std::size_t boundary_vertex_count = 0;
    /// A vertex is irregular when its valence differs from 6 (interior) or 4 (boundary).
    std::size_t irregular_vertex_count = 0;
    double irregular_vertex_percent = 0.0;
    /// valence_histogram[d] = number of vertices of valence d (interior and boundary together).
    std::vector<std::size_t> valence_histogram;
    double min_angle_deg = 0.0;        // smallest interior angle of any triangle
    double max_angle_deg = 0.0;        // largest interior angle of any triangle
    double mean_min_angle_deg = 0.0;   // mean over triangles of each triangle's smallest angle
    double percent_min_angle_below_30 = 0.0;  // % of triangles whose smallest angle is < 30 deg
    double bbox_diagonal = 0.0;
    Topology topology;
};

/// Measures the live elements of `mesh` (deleted ones are skipped). `progress`, when given, is
/// polled for cancellation as it goes.
MeshQuality measure_quality(const TriMesh& mesh, Progress* progress = nullptr);

/// Length of the diagonal of the axis-aligned bounding box of the live vertices (0 if none).
double bbox_diagonal(const TriMesh& mesh);

/// The three interior angles of triangle (a, b, c) in radians, via atan2 (accurate near 0 and pi).
void triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c, double angles_rad[3]);

struct DistanceOptions {
    /// Area-uniform random samples per face, and at least `min_area_samples` over the mesh, in
    /// addition to every vertex and every edge midpoint (Metro's vertex + edge + face sampling).
    std::size_t area_samples_per_face = 10;
    std::size_t min_area_samples = 200000;
    std::uint64_t random_seed = 1;
};

/// The largest min_area_samples: memory does not grow with the samples, time does, linearly
/// (2 million took 2.3 s of CPU on the cow against itself), so this keeps a run to minutes
/// (docs/DESIGN.md#bounds-and-progress).
constexpr std::size_t kMaxAreaSamples = 100000000;
/// The largest area_samples_per_face (a million faces at this many is kMaxAreaSamples).
constexpr std::size_t kMaxAreaSamplesPerFace = 100;

/// Throws InvalidInputError naming the field out of range, e.g. "samples must be in
/// [0, 100000000], got 1000000000000".
void validate(const DistanceOptions& options);

/// Two-sided distance between surfaces A (the reference) and B, all values divided by A's
/// bounding-box diagonal, as Metro reports them. forward = from samples of A to B, backward =
/// from samples of B to A; the two-sided values are the larger of the two directions.
struct SurfaceDistance {
    double hausdorff = 0.0;
    double rms = 0.0;
    double mean = 0.0;
    double forward_max = 0.0, backward_max = 0.0;
    Vec3 forward_max_at{0.0, 0.0, 0.0};   // where: the sample of A farthest from B
    Vec3 backward_max_at{0.0, 0.0, 0.0};  // the sample of B farthest from A (model units)
    double forward_rms = 0.0, backward_rms = 0.0;
    double forward_mean = 0.0, backward_mean = 0.0;
    std::size_t forward_samples = 0, backward_samples = 0;
    double reference_bbox_diagonal = 0.0;
};

/// Throws InvalidInputError when either mesh has no faces or `options` are out of range.
SurfaceDistance surface_distance(const TriMesh& reference, const TriMesh& other,
                                 const DistanceOptions& options = {});

}  // namespace esr
