// esr/tracking/work_mesh.h: the working mesh M and what each of its vertices knows about M_O (its
// place there, paper §3.2, its class and its curve; docs/DESIGN.md#tracking). OpenMesh's status
// flags and our properties are requested once here and never released mid-pipeline (deletion and
// the collapse test need the status); property names start with "esr:", since OpenMesh treats
// names starting "v:", "e:" or "f:" as its own.
#pragma once

#include "esr/surface/features.h"
#include "esr/core/mesh.h"
#include "esr/core/progress.h"
#include "esr/surface/pn_triangles.h"

namespace esr {

/// A position on M_O: an original face and barycentric coordinates in its canonical corners.
struct SurfacePoint {
    TriMesh::FaceHandle face;
    Bary bary{1.0, 0.0, 0.0};
};

inline constexpr const char* kSurfaceProperty = "esr:v:surface";
inline constexpr const char* kTypeProperty = "esr:v:type";
inline constexpr const char* kCurveProperty = "esr:v:curve";
inline constexpr const char* kArcProperty = "esr:v:arc";
inline constexpr const char* kOriginProperty = "esr:v:origin";
inline constexpr const char* kFeatureProperty = "esr:e:is_feature";
inline constexpr const char* kEdgeCurveProperty = "esr:e:curve";
inline constexpr const char* kNormalProperty = "esr:v:surface_normal";

class WorkMesh {
public:
    /// M := a copy of M_O; every vertex sits at its own corner of an incident original face,
    /// curve vertices also know their curve and arc length, corners their original vertex.
    /// `progress`, when given, is polled for cancellation as it goes.
    WorkMesh(const TriMesh& original, const Features& features, const PnSurface& pn, Progress* progress = nullptr);
    WorkMesh(const WorkMesh&) = delete;
    WorkMesh& operator=(const WorkMesh&) = delete;

    TriMesh mesh;

    const SurfacePoint& surface(TriMesh::VertexHandle v) const { return mesh.property(surface_, v); }
    /// Sets v's place on M_O together with the surface normal there (PN normal; cached because
    /// every fidelity test of every face around v asks for it).
    void set_surface(TriMesh::VertexHandle v, const SurfacePoint& p, const Vec3& normal)
    {
        mesh.property(surface_, v) = p;
        mesh.property(normal_, v) = normal;
    }
    /// The PN normal at surface(v) (for corner and curve vertices one of their side normals).
    const Vec3& surface_normal(TriMesh::VertexHandle v) const { return mesh.property(normal_, v); }
    VertexType type(TriMesh::VertexHandle v) const { return mesh.property(type_, v); }
    void set_type(TriMesh::VertexHandle v, VertexType t) { mesh.property(type_, v) = t; }
    int curve(TriMesh::VertexHandle v) const { return mesh.property(curve_, v); }
    double arc(TriMesh::VertexHandle v) const { return mesh.property(arc_, v); }
    void set_curve_position(TriMesh::VertexHandle v, int curve, double arc)
    {
        mesh.property(curve_, v) = curve;
        mesh.property(arc_, v) = arc;
    }
    /// The original vertex a corner of M stands on (-1 for other vertices).
    int origin(TriMesh::VertexHandle v) const { return mesh.property(origin_, v); }
    void set_origin(TriMesh::VertexHandle v, int original_vertex) { mesh.property(origin_, v) = original_vertex; }
    bool is_feature(TriMesh::EdgeHandle e) const { return mesh.property(feature_, e); }
    void set_feature(TriMesh::EdgeHandle e, bool f) { mesh.property(feature_, e) = f; }
    /// The original feature curve a feature edge of M follows (-1 for other edges).
    int edge_curve(TriMesh::EdgeHandle e) const { return mesh.property(edge_curve_, e); }
    void set_edge_curve(TriMesh::EdgeHandle e, int c) { mesh.property(edge_curve_, e) = c; }
    /// Number of vertices not deleted (n_vertices() counts deleted ones until garbage collection).
    std::size_t live_vertex_count() const;
    /// Removes the deleted elements and frees the arrays' unused capacity: garbage_collection()
    /// alone keeps M sized for M_O's element counts. Handles are renumbered as by
    /// garbage_collection(); properties and status flags are kept.
    void compact();

private:
    OpenMesh::VPropHandleT<SurfacePoint> surface_;
    OpenMesh::VPropHandleT<Vec3> normal_;
    OpenMesh::VPropHandleT<VertexType> type_;
    OpenMesh::VPropHandleT<int> curve_;
    OpenMesh::VPropHandleT<double> arc_;
    OpenMesh::VPropHandleT<int> origin_;
    OpenMesh::EPropHandleT<bool> feature_;
    OpenMesh::EPropHandleT<int> edge_curve_;
};

}  // namespace esr
