#include "esr/io/mesh_io.h"

#include "esr/core/errors.h"
#include "esr/core/problem_list.h"
#include "esr/io/files.h"
#include "esr/io/mesh_formats.h"
#include "esr/io/stl_format.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <fstream>
#include <functional>
#include <numeric>
#include <sstream>

namespace esr {
namespace {

std::string describe_face(std::int64_t face, const std::array<std::int64_t, 3>& t)
{
    std::ostringstream s;
    s << "face " << face << " = (" << t[0] << ", " << t[1] << ", " << t[2] << ")";
    return s.str();
}

// Union-find over face corners, used to count the fans around each vertex.
class DisjointSets {
public:
    explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
    std::size_t find(std::size_t x)
    {
        while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];  // path halving
        return x;
    }
    void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

private:
    std::vector<std::size_t> parent_;
};

// Items 0 .. count-1 grouped by key(item), a vertex index in [0, n_keys): the items of vertex k
// are ids[start[k] .. start[k + 1]), in increasing order (a counting sort). The validation below
// sorts such indices and reads the rest from the triangles, which touches a fraction of the
// memory that sorted records would (docs/DESIGN.md#input-validation).
struct VertexBuckets {
    std::vector<std::size_t> start;
    std::vector<std::size_t> ids;

    template <class Key>
    VertexBuckets(std::size_t count, std::size_t n_keys, Key key) : start(n_keys + 1, 0), ids(count)
    {
        for (std::size_t i = 0; i < count; ++i) ++start[key(i) + 1];
        for (std::size_t k = 0; k < n_keys; ++k) start[k + 1] += start[k];
        std::vector<std::size_t> next(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < count; ++i) ids[next[key(i)]++] = i;
    }

    /// Orders each vertex's items by `less` (they share the key, so the whole order is then
    /// by key, then by `less`).
    template <class Less>
    void sort_groups(Less less)
    {
        for (std::size_t k = 0; k + 1 < start.size(); ++k)
            if (start[k + 1] - start[k] > 1)
                std::sort(ids.begin() + static_cast<std::ptrdiff_t>(start[k]),
                          ids.begin() + static_cast<std::ptrdiff_t>(start[k + 1]), less);
    }
};

}  // namespace

namespace {

// The checks of build_mesh, one per kind of problem, each throwing InvalidInputError that names
// the places (at most kExamplesPerProblem of them). Run in the order declared: each may assume
// what the earlier ones checked.
class SoupChecks {
public:
    SoupChecks(const TriangleSoup& soup, const std::vector<std::int64_t>& source_face_of, Poller& poll)
        : V(soup.vertices), T(soup.triangles), source_face_of_(source_face_of), poll_(poll)
    {
    }

    void coordinates() const;
    void indices() const;
    void degenerate_faces() const;
    void duplicate_faces() const;
    /// At most two faces an edge, traversed in opposite directions.
    void edges();
    /// The faces around each vertex form one fan (after edges()).
    void vertex_fans();

private:
    // the caller's number for triangle t
    std::int64_t source(std::size_t t) const
    {
        return source_face_of_.empty() ? static_cast<std::int64_t>(t) : source_face_of_[t];
    }
    // Edge h = 3t + c runs from corner c of triangle t to corner c + 1.
    std::int64_t from(std::size_t h) const { return T[h / 3][h % 3]; }
    std::int64_t to(std::size_t h) const { return T[h / 3][(h % 3 + 1) % 3]; }
    std::int64_t lo(std::size_t h) const { return std::min(from(h), to(h)); }
    std::int64_t hi(std::size_t h) const { return std::max(from(h), to(h)); }
    bool same_edge(std::size_t x, std::size_t y) const { return lo(x) == lo(y) && hi(x) == hi(y); }

    const std::vector<std::array<double, 3>>& V;
    const std::vector<std::array<std::int64_t, 3>>& T;
    const std::vector<std::int64_t>& source_face_of_;
    Poller& poll_;
    std::vector<std::size_t> sorted_edges_;  // edges by (lo, hi, triangle), from edges()
};

void SoupChecks::coordinates() const
{
    ProblemList bad("vertices have a non-finite coordinate (NaN or infinity)");
    for (std::size_t i = 0; i < V.size(); ++i) {
        poll_();
        const auto& p = V[i];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
            std::ostringstream s;
            s << "vertex " << i << " = (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
            bad.add(s.str());
        }
    }
    bad.throw_if_any();
}

void SoupChecks::indices() const
{
    const std::int64_t n = static_cast<std::int64_t>(V.size());
    ProblemList bad("faces refer to a vertex index out of range [0, " + std::to_string(n) + ")");
    for (std::size_t t = 0; t < T.size(); ++t, poll_())
        for (std::int64_t i : T[t])
            if (i < 0 || i >= n) {
                bad.add(describe_face(source(t), T[t]) + " has index " + std::to_string(i));
                break;
            }
    bad.throw_if_any();
}

// a repeated index
void SoupChecks::degenerate_faces() const
{
    ProblemList bad("faces are degenerate (a vertex index repeats)");
    for (std::size_t t = 0; t < T.size(); ++t) {
        poll_();
        const auto& f = T[t];
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) bad.add(describe_face(source(t), f));
    }
    bad.throw_if_any();
}

// the same three vertices in any order
void SoupChecks::duplicate_faces() const
{
    auto sorted_corners = [&](std::size_t t) {
        auto k = T[t];
        std::sort(k.begin(), k.end());
        return k;
    };
    VertexBuckets faces(T.size(), V.size(), [&](std::size_t t) {
        return static_cast<std::size_t>(std::min({T[t][0], T[t][1], T[t][2]}));
    });
    poll_.now();
    faces.sort_groups([&](std::size_t x, std::size_t y) {
        return std::make_pair(sorted_corners(x), x) < std::make_pair(sorted_corners(y), y);
    });
    ProblemList bad("faces are duplicates of an earlier face (same three vertices)");
    poll_.now();
    for (std::size_t i = 1; i < faces.ids.size(); ++i) {
        poll_();
        const std::size_t first = faces.ids[i - 1], again = faces.ids[i];
        if (sorted_corners(again) == sorted_corners(first))
            bad.add(describe_face(source(again), T[again]) + " repeats " + describe_face(source(first), T[first]));
    }
    bad.throw_if_any();
}

void SoupChecks::edges()
{
    VertexBuckets edges(3 * T.size(), V.size(), [&](std::size_t h) { return static_cast<std::size_t>(lo(h)); });
    poll_.now();
    edges.sort_groups([&](std::size_t x, std::size_t y) { return std::make_pair(hi(x), x) < std::make_pair(hi(y), y); });
    sorted_edges_ = std::move(edges.ids);
    poll_.now();
    ProblemList non_manifold("edges are non-manifold (shared by more than two faces)");
    ProblemList flipped("edges have faces of inconsistent orientation (both traverse the edge "
                        "in the same direction; the face order must agree across every edge)");
    for (std::size_t i = 0; i < sorted_edges_.size(); poll_()) {
        std::size_t j = i;
        while (j < sorted_edges_.size() && same_edge(sorted_edges_[j], sorted_edges_[i])) ++j;
        const std::size_t uses = j - i;
        auto where = [&] {  // only for a problem: a stream for each of the feline's 150k edges took 0.08 s
            std::ostringstream s;
            s << "edge (" << lo(sorted_edges_[i]) << ", " << hi(sorted_edges_[i]) << ") in faces";
            for (std::size_t k = i; k < j && k < i + 4; ++k) s << " " << source(sorted_edges_[k] / 3);
            if (uses > 4) s << " ...";
            return s.str();
        };
        auto forward = [&](std::size_t h) { return from(h) < to(h); };
        if (uses > 2) non_manifold.add(where());
        else if (uses == 2 && forward(sorted_edges_[i]) == forward(sorted_edges_[i + 1])) flipped.add(where());
        i = j;
    }
    non_manifold.throw_if_any();
    flipped.throw_if_any();
}

// Corners of two faces across an interior edge belong to the same fan at both of its ends.
void SoupChecks::vertex_fans()
{
    DisjointSets fans(3 * T.size());
    for (std::size_t i = 0; i + 1 < sorted_edges_.size(); ++i) {
        poll_();
        const std::size_t x = sorted_edges_[i], y = sorted_edges_[i + 1];
        if (!same_edge(x, y)) continue;
        // x runs from corner x % 3 to the next corner of its triangle; y the other way round.
        const std::size_t tx = x - x % 3, ty = y - y % 3;
        fans.unite(x, ty + (y % 3 + 1) % 3);
        fans.unite(tx + (x % 3 + 1) % 3, y);
    }
    // corner h = 3t + c is corner c of triangle t; a vertex's corners in increasing order
    const VertexBuckets corners(3 * T.size(), V.size(), [&](std::size_t h) { return static_cast<std::size_t>(from(h)); });
    poll_.now();
    ProblemList bad("vertices are non-manifold (their faces form several fans that touch "
                    "only at the vertex)");
    std::vector<std::size_t> roots;
    for (std::size_t v = 0; v < V.size(); ++v) {
        poll_();
        roots.clear();
        for (std::size_t i = corners.start[v]; i < corners.start[v + 1]; ++i) roots.push_back(fans.find(corners.ids[i]));
        std::sort(roots.begin(), roots.end());
        const auto distinct = std::unique(roots.begin(), roots.end()) - roots.begin();
        if (distinct > 1) bad.add("vertex " + std::to_string(v) + " joins " + std::to_string(distinct) + " fans");
    }
    bad.throw_if_any();
}

// The mesh of a checked soup, isolated vertices dropped, zero-area faces counted.
InputMesh assemble(const TriangleSoup& soup, const std::vector<std::int64_t>& source_face_of, Poller& poll)
{
    const auto& V = soup.vertices;
    const auto& T = soup.triangles;
    InputMesh result;
    InputReport& report = result.report;
    report.input_vertex_count = V.size();
    report.input_face_count = source_face_of.empty()
                                  ? T.size()
                                  : static_cast<std::size_t>(source_face_of.back() + 1);
    std::vector<std::int64_t> new_index(V.size(), -1);
    for (const auto& t : T)
        for (std::int64_t i : t) new_index[i] = 0;
    TriMesh& mesh = result.mesh;
    mesh.reserve(V.size(), 3 * T.size() / 2, T.size());
    for (std::size_t i = 0; i < V.size(); ++i) {
        if (new_index[i] < 0) {
            ++report.isolated_vertices_dropped;
            continue;
        }
        new_index[i] = static_cast<std::int64_t>(result.input_vertex_of.size());
        result.input_vertex_of.push_back(static_cast<std::int64_t>(i));
        mesh.add_vertex(Vec3(V[i][0], V[i][1], V[i][2]));
    }
    if (report.isolated_vertices_dropped > 0)
        report.warnings.push_back(std::to_string(report.isolated_vertices_dropped) +
                                  " isolated vertices (used by no face) were dropped");

    double diag2 = 0.0;  // squared bounding-box diagonal, to make the zero-area test relative
    {
        Vec3 lo = mesh.point(TriMesh::VertexHandle(0)), hi = lo;
        for (auto v : mesh.vertices()) {
            lo.minimize(mesh.point(v));
            hi.maximize(mesh.point(v));
        }
        diag2 = (hi - lo).sqrnorm();
    }
    for (std::size_t t = 0; t < T.size(); ++t) {
        poll();
        const TriMesh::VertexHandle a(static_cast<int>(new_index[T[t][0]]));
        const TriMesh::VertexHandle b(static_cast<int>(new_index[T[t][1]]));
        const TriMesh::VertexHandle c(static_cast<int>(new_index[T[t][2]]));
        const auto f = mesh.add_face(a, b, c);
        // The checks leave nothing add_face could refuse.
        const auto source = source_face_of.empty() ? static_cast<std::int64_t>(t) : source_face_of[t];
        ESR_CHECK(f.is_valid(), "OpenMesh refused " << describe_face(source, T[t]));
        const double twice_area = ((mesh.point(b) - mesh.point(a)) % (mesh.point(c) - mesh.point(a))).norm();
        if (twice_area <= 1e-14 * diag2) ++report.zero_area_faces;
    }
    if (report.zero_area_faces > 0)
        report.warnings.push_back(std::to_string(report.zero_area_faces) +
                                  " faces have zero area (collinear or coincident corners)");
    return result;
}

}  // namespace

InputMesh build_mesh(const TriangleSoup& soup, const std::vector<std::int64_t>& source_face_of, Progress* progress)
{
    Poller poll(progress);
    if (!source_face_of.empty() && source_face_of.size() != soup.triangles.size())
        throw InvalidInputError("source_face_of has " + std::to_string(source_face_of.size()) + " entries for " +
                                std::to_string(soup.triangles.size()) + " triangles");
    if (soup.vertices.empty()) throw InvalidInputError("the mesh is empty: it has no vertices");
    if (soup.triangles.empty())
        throw InvalidInputError("the mesh has no faces (" + std::to_string(soup.vertices.size()) + " vertices)");
    SoupChecks check(soup, source_face_of, poll);
    check.coordinates();
    check.indices();
    check.degenerate_faces();
    check.duplicate_faces();
    check.edges();
    check.vertex_fans();
    return assemble(soup, source_face_of, poll);
}

std::vector<double> per_mesh_vertex(const InputMesh& input, const std::vector<double>& per_input_vertex)
{
    ESR_CHECK(per_input_vertex.size() == input.report.input_vertex_count,
              per_input_vertex.size() << " values for " << input.report.input_vertex_count << " input vertices");
    std::vector<double> out;
    out.reserve(input.input_vertex_of.size());
    for (auto i : input.input_vertex_of) out.push_back(per_input_vertex[static_cast<std::size_t>(i)]);
    return out;
}

std::vector<std::pair<int, int>> mesh_edges(const InputMesh& input,
                                            const std::vector<std::pair<std::int64_t, std::int64_t>>& pairs,
                                            const std::string& what)
{
    const auto n = static_cast<std::int64_t>(input.report.input_vertex_count);
    std::vector<int> mesh_index(static_cast<std::size_t>(n), -1);
    for (std::size_t i = 0; i < input.input_vertex_of.size(); ++i)
        mesh_index[static_cast<std::size_t>(input.input_vertex_of[i])] = static_cast<int>(i);
    std::vector<std::pair<int, int>> edges;
    for (const auto& [a, b] : pairs) {
        const std::string pair = what + " (" + std::to_string(a) + ", " + std::to_string(b) + ")";
        if (a < 0 || b < 0 || a >= n || b >= n || mesh_index[a] < 0 || mesh_index[b] < 0)
            throw InvalidInputError(pair + " refers to a vertex out of range or used by no face");
        if (!joined(input.mesh, TriMesh::VertexHandle(mesh_index[a]), TriMesh::VertexHandle(mesh_index[b])))
            throw InvalidInputError(pair + " is not an edge of the mesh");
        edges.emplace_back(mesh_index[a], mesh_index[b]);
    }
    return edges;
}

// ---------------------------------------------------------------------------------------------
// Files

namespace {

std::string lower_extension(const std::string& path)
{
    const auto dot = path.find_last_of('.');
    const auto slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && slash > dot)) return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

// The whole file, read at once when its size is known (a character iterator took 0.8 s for the
// 78 MB of a 1.6-million-face OFF, one read 0.4 s), else as a stream (a pipe).
std::string file_bytes(std::ifstream& in)
{
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0, std::ios::beg);
    if (size < 0 || !in) {  // not seekable: nothing was read yet
        in.clear();
        return std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }
    std::string bytes(static_cast<std::size_t>(size), '\0');
    in.read(bytes.data(), size);
    bytes.resize(static_cast<std::size_t>(in.gcount()));
    return bytes;
}

bool is_supported(const std::string& ext)
{
    return ext == "off" || ext == "obj" || ext == "ply" || ext == "stl";
}

}  // namespace

InputMesh read_mesh(const std::string& path)
{
    const std::string ext = lower_extension(path);
    if (!is_supported(ext))
        throw InvalidInputError("cannot read '" + path + "': unsupported file type '" + ext +
                                "' (use OFF, OBJ, PLY or STL)");
    try {
        check_readable_file(path, "");
    } catch (const InvalidInputError& e) {
        throw InvalidInputError(std::string("cannot read: ") + e.what());
    }
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InvalidInputError("cannot read '" + path + "': the file does not exist or is not readable");

    FileMesh file;
    const std::string bytes = file_bytes(probe);
    if (probe.bad()) throw InvalidInputError("cannot read '" + path + "': reading failed");
    std::string error;
    const bool ok = ext == "off"   ? read_off(bytes, file, error)
                    : ext == "obj" ? read_obj(bytes, file, error)
                    : ext == "ply" ? read_ply(bytes, file, error)
                                   : read_stl(bytes, file, error);
    if (!ok) throw InvalidInputError("cannot read '" + path + "': " + error);
    const TriangleSoup& soup = file.soup;
    const std::vector<std::int64_t>& source_face_of = file.source_face_of;
    const std::size_t polygons_triangulated = file.polygons_triangulated;
    try {
        InputMesh result = build_mesh(soup, source_face_of);
        result.report.polygons_triangulated = polygons_triangulated;
        if (polygons_triangulated > 0)
            result.report.warnings.push_back(std::to_string(polygons_triangulated) +
                                             " polygons with more than three corners were triangulated");
        return result;
    } catch (const InvalidInputError& e) {
        throw InvalidInputError("'" + path + "': " + e.what());
    }
}

void check_mesh_file_type(const std::string& path, const std::string& role)
{
    const std::string ext = lower_extension(path);
    if (!is_supported(ext))
        throw InvalidInputError(role + " '" + path + "': unsupported file type '" + ext + "' (use OFF, OBJ, PLY or STL)");
}

std::string mesh_file_bytes(const TriMesh& mesh, const std::string& path)
{
    const std::string ext = lower_extension(path);
    if (!is_supported(ext))
        throw InvalidInputError("cannot write '" + path + "': unsupported file type '" + ext +
                                "' (use OFF, OBJ, PLY or STL)");
    if (ext == "off") return off_text(mesh);
    if (ext == "obj") return obj_text(mesh);
    if (ext == "ply") return ply_text(mesh);
    try {
        return stl_bytes(mesh);
    } catch (const InvalidInputError& e) {
        throw InvalidInputError("cannot write '" + path + "': " + e.what());
    }
}

void write_mesh(const TriMesh& mesh, const std::string& path)
{
    write_files_atomically({{path, mesh_file_bytes(mesh, path)}});
}

}  // namespace esr
