#include "esr/metrics/stats_report.h"

namespace esr {

Record quality_record(const MeshQuality& q)
{
    Record r = Record::object();
    r.set("vertices", q.vertex_count);
    r.set("faces", q.face_count);
    r.set("edges", q.edge_count);
    r.set("boundary_vertices", q.boundary_vertex_count);
    r.set("irregular_vertices", q.irregular_vertex_count);
    r.set("irregular_percent", q.irregular_vertex_percent);
    r.set("min_angle_deg", q.min_angle_deg);
    r.set("mean_min_angle_deg", q.mean_min_angle_deg);
    r.set("percent_min_angle_below_30", q.percent_min_angle_below_30);
    r.set("max_angle_deg", q.max_angle_deg);
    Record histogram = Record::object();  // valence -> count, only valences that occur
    for (std::size_t d = 0; d < q.valence_histogram.size(); ++d)
        if (q.valence_histogram[d] > 0) histogram.set(std::to_string(d), q.valence_histogram[d]);
    r.set("valence_histogram", std::move(histogram));
    r.set("bbox_diagonal", q.bbox_diagonal);
    Record topology = Record::object();
    topology.set("components", q.topology.components);
    topology.set("boundary_loops", q.topology.boundary_loops);
    topology.set("euler_characteristic", q.topology.euler_characteristic);
    topology.set("genus", q.topology.genus);
    r.set("topology", std::move(topology));
    return r;
}

Record distance_record(const SurfaceDistance& d)
{
    Record r = Record::object();
    r.set("hausdorff_over_bbox_diag", d.hausdorff);
    r.set("rms_over_bbox_diag", d.rms);
    r.set("mean_over_bbox_diag", d.mean);
    r.set("forward_max", d.forward_max);
    r.set("backward_max", d.backward_max);
    auto point = [](const Vec3& x) {
        Record p = Record::list();
        for (int i = 0; i < 3; ++i) p.push(x[i]);
        return p;
    };
    r.set("forward_max_at", point(d.forward_max_at));
    r.set("backward_max_at", point(d.backward_max_at));
    r.set("forward_rms", d.forward_rms);
    r.set("backward_rms", d.backward_rms);
    r.set("forward_samples", d.forward_samples);
    r.set("backward_samples", d.backward_samples);
    r.set("reference_bbox_diagonal", d.reference_bbox_diagonal);
    return r;
}

Record input_record(const InputReport& report)
{
    Record r = Record::object();
    r.set("input_vertices", report.input_vertex_count);
    r.set("input_faces", report.input_face_count);
    r.set("polygons_triangulated", report.polygons_triangulated);
    r.set("isolated_vertices_dropped", report.isolated_vertices_dropped);
    r.set("zero_area_faces", report.zero_area_faces);
    Record warnings = Record::list();
    for (const auto& w : report.warnings) warnings.push(w);
    r.set("warnings", std::move(warnings));
    return r;
}

namespace {
Record mesh_record(const InputMesh& mesh)
{
    Record r = quality_record(measure_quality(mesh.mesh));
    r.set("input", input_record(mesh.report));
    return r;
}
}  // namespace

Record stats_report(const InputMesh& original, const InputMesh* other,
                    const DistanceOptions& distance_options)
{
    if (!other) return mesh_record(original);
    Record r = Record::object();
    r.set("original", mesh_record(original));
    r.set("other", mesh_record(*other));
    r.set("distance", distance_record(surface_distance(original.mesh, other->mesh, distance_options)));
    return r;
}

}  // namespace esr
