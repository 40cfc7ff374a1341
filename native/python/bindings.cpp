// esr_native: the Python face of esr_core, on numpy arrays.
//
// Arrays are copied into C++ containers while the GIL is held; the native work then runs with
// the GIL released. Bad input raises ValueError (esr::InvalidInputError is a
// std::invalid_argument), a failure of the method raises esr_native.RemeshError. No C++
// exception and no assert reaches Blender.
#include "esr/core/errors.h"
#include "esr/io/mesh_io.h"
#include "esr/core/options.h"
#include "esr/core/progress.h"
#include "esr/pipeline/memory_guard.h"
#include "esr/core/quality.h"
#include "esr/pipeline/remesh.h"
#include "esr/metrics/stats_report.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

namespace py = pybind11;

namespace {

// Checks an array's dtype and shape and copies it, naming the argument in the error.
// uint64 indices past int64's range would wrap to negative ones in the int64 copy, and the
// message would name -1 instead of what the caller passed.
void reject_huge_unsigned(const py::array& a, const std::string& name)
{
    if (a.dtype().kind() != 'u' || a.itemsize() < 8 || a.size() == 0) return;
    const auto u = py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!u) return;
    const std::uint64_t* data = u.data();
    for (py::ssize_t i = 0; i < u.size(); ++i)
        if (data[i] > static_cast<std::uint64_t>(INT64_MAX))
            throw esr::InvalidInputError(name + " holds the index " + std::to_string(data[i]) + " (flat position " +
                                         std::to_string(i) + "), beyond any vertex");
}

esr::TriangleSoup soup_from_arrays(const py::array& vertices, const py::array& faces,
                                   const char* vertices_name, const char* faces_name)
{
    const auto expect_n_by_3 = [](const py::array& a, const char* name) {
        if (a.ndim() != 2 || a.shape(1) != 3)
            throw esr::InvalidInputError(std::string(name) + " must have shape (n, 3), got " +
                                         std::string(py::str(a.attr("shape"))));
    };
    expect_n_by_3(vertices, vertices_name);
    expect_n_by_3(faces, faces_name);
    const char vkind = vertices.dtype().kind();
    if (vkind != 'f' && vkind != 'i' && vkind != 'u')
        throw esr::InvalidInputError(std::string(vertices_name) + " must hold numbers, got dtype " +
                                     std::string(py::str(vertices.dtype())));
    const char fkind = faces.dtype().kind();
    if (fkind != 'i' && fkind != 'u')
        throw esr::InvalidInputError(std::string(faces_name) + " must hold integers, got dtype " +
                                     std::string(py::str(faces.dtype())));
    reject_huge_unsigned(faces, faces_name);

    const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices);
    const auto f = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(faces);
    if (!v || !f) throw esr::InvalidInputError("could not read the arrays as float64 and int64");
    esr::TriangleSoup soup;
    const auto vr = v.unchecked<2>();
    const auto fr = f.unchecked<2>();
    soup.vertices.resize(static_cast<std::size_t>(vr.shape(0)));
    for (py::ssize_t i = 0; i < vr.shape(0); ++i) soup.vertices[i] = {vr(i, 0), vr(i, 1), vr(i, 2)};
    soup.triangles.resize(static_cast<std::size_t>(fr.shape(0)));
    for (py::ssize_t i = 0; i < fr.shape(0); ++i) soup.triangles[i] = {fr(i, 0), fr(i, 1), fr(i, 2)};
    return soup;
}

// Converts a Record into Python objects (dict, list, int, float, bool, str, None).
py::object to_python(const esr::Record& r)
{
    using Kind = esr::Record::Kind;
    switch (r.kind()) {
    case Kind::Null: return py::none();
    case Kind::Integer: return py::int_(r.integer());
    case Kind::Real: return py::float_(r.real());
    case Kind::Boolean: return py::bool_(r.boolean());
    case Kind::Text: return py::str(r.text());
    case Kind::List: {
        py::list out;
        for (const auto& item : r.items()) out.append(to_python(item));
        return std::move(out);
    }
    case Kind::Object: {
        py::dict out;
        for (const auto& [key, value] : r.fields()) out[py::str(key)] = to_python(value);
        return std::move(out);
    }
    }
    return py::none();
}

// Calls a Python callable(stage: str, fraction: float) -> bool from the native thread, taking the
// GIL; a true answer asks the run to stop. An exception raised by the callable unwinds through
// the core (which is exception-safe) and reaches the caller unchanged.
class PythonProgress : public esr::Progress {
public:
    explicit PythonProgress(py::object callback) : callback_(std::move(callback)) {}
    void stage_begin(esr::Stage s) override { call(s, 0.0); }
    void advance(esr::Stage s, double fraction) override { call(s, fraction); }
    bool cancel_requested() override
    {
        if (cancel_) return true;
        // poll() comes often from inner loops: ask Python at most every 50 ms
        const auto now = std::chrono::steady_clock::now();
        if (now - last_call_ < std::chrono::milliseconds(50)) return false;
        call(stage_, fraction_);
        return cancel_;
    }

private:
    void call(esr::Stage s, double fraction)
    {
        stage_ = s;
        fraction_ = fraction;
        last_call_ = std::chrono::steady_clock::now();
        if (callback_.is_none()) return;
        py::gil_scoped_acquire gil;
        py::object answer = callback_(esr::to_string(s), fraction);
        if (!answer.is_none() && answer.cast<bool>()) cancel_ = true;
    }

    py::object callback_;
    bool cancel_ = false;
    esr::Stage stage_ = esr::Stage::Preparation;
    double fraction_ = 0.0;
    std::chrono::steady_clock::time_point last_call_{};
};

const char* unit_name(esr::OptionUnit unit)
{
    switch (unit) {
    case esr::OptionUnit::Plain: return "plain";
    case esr::OptionUnit::Count: return "count";
    case esr::OptionUnit::Angle: return "angle";
    }
    return "plain";
}

// One option's definition as a dict (see RemeshOptions.field_info's docstring).
template <class T>
py::dict field_info(const esr::OptionSpec<T>& spec, const esr::RemeshOptions& defaults)
{
    py::dict d;
    d["name"] = spec.name;
    d["keyword"] = spec.keyword;
    d["label"] = spec.label;
    d["description"] = spec.description;
    d["type"] = std::is_same_v<T, bool> ? "bool" : std::is_integral_v<T> ? "int" : "float";
    d["unit"] = unit_name(spec.unit);
    d["level"] = spec.level == esr::OptionLevel::Basic ? "basic" : "advanced";
    d["default"] = defaults.*spec.member;
    const bool bounded = !std::is_same_v<T, bool>;
    for (const auto& [key, value] : {std::pair{"min", spec.min}, std::pair{"max", spec.max},
                                     std::pair{"soft_min", spec.soft_min}, std::pair{"soft_max", spec.soft_max}})
        d[key] = bounded ? py::cast(value) : py::none();
    return d;
}

py::array_t<double> points_array(const esr::TriMesh& mesh)
{
    py::array_t<double> out({static_cast<py::ssize_t>(mesh.n_vertices()), py::ssize_t(3)});
    auto w = out.mutable_unchecked<2>();
    for (auto v : mesh.vertices())
        for (int k = 0; k < 3; ++k) w(v.idx(), k) = mesh.point(v)[k];
    return out;
}

py::array_t<std::int64_t> faces_array(const esr::TriMesh& mesh)
{
    py::array_t<std::int64_t> out({static_cast<py::ssize_t>(mesh.n_faces()), py::ssize_t(3)});
    auto w = out.mutable_unchecked<2>();
    for (auto f : mesh.faces()) {
        int k = 0;
        for (auto v : mesh.fv_range(f)) w(f.idx(), k++) = v.idx();
    }
    return out;
}

// The result's map (esr/pipeline/result_map.h) as the arrays esr_native.remesh documents.
void add_map_arrays(const esr::ResultMap& map, py::dict& out)
{
    const auto n = static_cast<py::ssize_t>(map.vertex_face.size());
    const auto m = static_cast<py::ssize_t>(map.face_source.size());
    py::array_t<std::int32_t> vertex_face(n), face_source(m), corner_face({m, py::ssize_t(3)});
    py::array_t<double> vertex_bary({n, py::ssize_t(3)}), corner_bary({m, py::ssize_t(3), py::ssize_t(3)});
    auto vf = vertex_face.mutable_unchecked<1>();
    auto vb = vertex_bary.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
        vf(i) = map.vertex_face[i];
        for (int j = 0; j < 3; ++j) vb(i, j) = map.vertex_bary[i][j];
    }
    auto fs = face_source.mutable_unchecked<1>();
    auto cf = corner_face.mutable_unchecked<2>();
    auto cb = corner_bary.mutable_unchecked<3>();
    for (py::ssize_t f = 0; f < m; ++f) {
        fs(f) = map.face_source[f];
        for (int k = 0; k < 3; ++k) {
            cf(f, k) = map.corner_face[f][k];
            for (int j = 0; j < 3; ++j) cb(f, k, j) = map.corner_bary[f][k][j];
        }
    }
    out["vertex_face"] = vertex_face;
    out["vertex_barycentric"] = vertex_bary;
    out["corner_face"] = corner_face;
    out["corner_barycentric"] = corner_bary;
    out["face_source"] = face_source;
}

// esr_native.validate_mesh: what the door accepted with warnings, or ValueError.
py::object validate_mesh_arrays(const py::array& vertices, const py::array& faces)
{
    esr::TriangleSoup soup = soup_from_arrays(vertices, faces, "vertices", "faces");
    esr::Record report;
    {
        py::gil_scoped_release release;
        const esr::InputMesh mesh = esr::build_mesh(soup);
        report = esr::input_record(mesh.report);
    }
    return to_python(report);
}

// esr_native.mesh_stats: one mesh's quality, or another against it.
py::object mesh_stats_arrays(const py::array& vertices, const py::array& faces, std::optional<py::array> other_vertices,
                             std::optional<py::array> other_faces, std::size_t samples, std::uint64_t seed)
{
    if (other_vertices.has_value() != other_faces.has_value())
        throw esr::InvalidInputError("give both other_vertices and other_faces, or neither");
    esr::TriangleSoup original = soup_from_arrays(vertices, faces, "vertices", "faces");
    std::optional<esr::TriangleSoup> other;
    if (other_vertices)
        other = soup_from_arrays(*other_vertices, *other_faces, "other_vertices", "other_faces");
    esr::DistanceOptions distance;
    distance.min_area_samples = samples;
    distance.random_seed = seed;
    esr::Record report;
    {
        py::gil_scoped_release release;
        const esr::InputMesh a = esr::build_mesh(original);
        if (other) {
            const esr::InputMesh b = esr::build_mesh(*other);
            report = esr::stats_report(a, &b, distance);
        } else {
            report = esr::stats_report(a);
        }
    }
    return to_python(report);
}

// feature_edges or constraint_edges (`name`) as pairs of input vertex indices: an integer array
// of shape (k, 2), or none.
std::vector<std::pair<std::int64_t, std::int64_t>> vertex_pairs(const std::optional<py::array>& edges,
                                                                const std::string& name)
{
    std::vector<std::pair<std::int64_t, std::int64_t>> marked;
    if (!edges || edges->size() == 0) return marked;
    const py::array& fe = *edges;
    if (fe.ndim() != 2 || fe.shape(1) != 2 || (fe.dtype().kind() != 'i' && fe.dtype().kind() != 'u'))
        throw esr::InvalidInputError(name + " must be an integer array of shape (k, 2), got " +
                                     std::string(py::str(fe.attr("shape"))) + " " + std::string(py::str(fe.dtype())));
    reject_huge_unsigned(fe, name);
    const auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(fe);
    const auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i) marked.emplace_back(r(i, 0), r(i, 1));
    return marked;
}

// density_weights, one value per input vertex, or none.
std::vector<double> input_weights(const std::optional<py::array>& density_weights, std::size_t input_vertices)
{
    std::vector<double> weights;
    if (!density_weights) return weights;
    const auto w = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(*density_weights);
    if (!w || w.ndim() != 1 || static_cast<std::size_t>(w.shape(0)) != input_vertices)
        throw esr::InvalidInputError("density_weights must have one value per vertex (" + std::to_string(input_vertices) +
                                     "), got shape " + std::string(py::str(density_weights->attr("shape"))));
    weights.assign(w.data(), w.data() + w.shape(0));
    return weights;
}

// The name of the RemeshOptions field `member` (its definition in esr::for_each_option).
std::string option_name(int esr::RemeshOptions::*member)
{
    std::string name;
    esr::for_each_option([&](const auto& spec) {
        if constexpr (std::is_same_v<decltype(spec.member), int esr::RemeshOptions::*>)
            if (spec.member == member) name = spec.name;
    });
    return name;
}

// esr_native.remesh: the arrays checked and copied with the GIL held, the remesh without it.
py::dict remesh_arrays(const py::array& vertices, const py::array& faces, const std::optional<py::array>& feature_edges,
                       const std::optional<py::array>& density_weights,
                       const std::optional<esr::RemeshOptions>& options, const py::object& progress,
                       const std::optional<py::array>& constraint_edges, const std::string& quality)
{
    const esr::TriangleSoup soup = soup_from_arrays(vertices, faces, "vertices", "faces");
    const esr::RemeshOptions opts =
        esr::with_quality(esr::quality_preset(quality), options.value_or(esr::RemeshOptions{}));
    const auto marked = vertex_pairs(feature_edges, "feature_edges");
    const auto constraints = vertex_pairs(constraint_edges, "constraint_edges");
    const std::vector<double> weights = input_weights(density_weights, soup.vertices.size());
    PythonProgress reporter(progress);
    esr::RemeshResult result;
    {
        py::gil_scoped_release release;
        const esr::InputMesh input = esr::build_mesh(soup, {}, &reporter);
        const std::vector<double> mesh_weights =
            weights.empty() ? std::vector<double>() : esr::per_mesh_vertex(input, weights);
        result = esr::remesh(input.mesh, opts, esr::mesh_edges(input, marked, "feature edge"), mesh_weights, &reporter, {},
                             esr::mesh_edges(input, constraints, "constraint edge"));
    }
    py::dict out;
    out["vertices"] = points_array(result.mesh);
    out["faces"] = faces_array(result.mesh);
    out["stats"] = to_python(esr::remesh_stats_record(result.stats));
    // build_mesh makes face t of its mesh from row t of `faces`, corners in the row's order, so
    // the map's faces and barycentrics are already the caller's rows.
    add_map_arrays(result.map, out);
    return out;
}

}  // namespace

PYBIND11_MODULE(esr_native, m)
{
    m.doc() = "Explicit Surface Remeshing (Surazhsky & Gotsman 2003): native core";
    m.attr("__version__") = ESR_VERSION;

    py::register_exception<esr::RemeshError>(m, "RemeshError", PyExc_RuntimeError);
    // Cancelled derives from RemeshError in C++; registered after it so it is translated first.
    static py::exception<esr::Cancelled> cancelled(m, "Cancelled", m.attr("RemeshError").ptr());
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const esr::Cancelled& e) {
            cancelled(e.what());
        }
    });

    // RemeshOptions: every field and its description come from esr::for_each_option, so C++,
    // Python and the add-on cannot drift apart.
    py::class_<esr::RemeshOptions> options(m, "RemeshOptions",
                                           "Parameters of the remesher; field_info() describes "
                                           "each (range, label, description, unit, level). Defaults "
                                           "are the paper's where it gives them, else measured "
                                           "(docs/DESIGN.md).");
    options.def(py::init<>());
    py::list names;
    esr::for_each_option([&](const auto& spec) {
        options.def_readwrite(spec.name, spec.member, spec.description);
        names.append(spec.name);
    });
    options.def_static(
        "field_names", [names]() { return names; }, "Names of all fields, in declaration order.");
    options.def_static(
        "field_info",
        []() {
            py::list info;
            const esr::RemeshOptions defaults;
            esr::for_each_option([&](const auto& spec) { info.append(field_info(spec, defaults)); });
            return info;
        },
        "One dict per field, in declaration order: name (the field), keyword (the Blender "
        "property and api.remesh_object keyword), label, description, type ('bool', 'int', "
        "'float'), unit ('plain', 'count', 'angle': radians), level ('basic', 'advanced'), "
        "default, and min, max (the range validate() accepts) and soft_min, soft_max (the usual "
        "range, a slider's ends); None for a bool's bounds.");
    options.def(
        "with_quality",
        [](const esr::RemeshOptions& o, const std::string& quality) {
            return esr::with_quality(esr::quality_preset(quality), o);
        },
        py::arg("quality"),
        "A copy with the preset `quality` ('draft', 'balanced', 'best') applied first: its sweep "
        "counts, except those of this object that differ from their defaults. ValueError names "
        "an unknown preset.");
    m.def(
        "quality_presets",
        []() {
            py::list out;
            for (const esr::QualityPreset& p : esr::quality_presets()) {
                py::dict values;
                esr::for_each_preset_field(
                    [&](auto option, auto value) { values[py::str(option_name(option))] = p.*value; });
                py::dict d;
                d["name"] = p.name;
                d["label"] = p.label;
                d["description"] = p.description;
                d["default"] = std::string(p.name) == esr::kDefaultQuality;
                d["options"] = values;
                out.append(d);
            }
            return out;
        },
        "The quality presets, fastest first: dicts with name, label, description, default (True "
        "for the default preset, 'balanced') and options ({RemeshOptions field: value}).");
    options.def("validate", [](const esr::RemeshOptions& o) { esr::validate(o); },
                "Raise ValueError naming the first field out of range.");
    options.def("__repr__", [](const esr::RemeshOptions& o) {
        py::object self = py::cast(o);
        std::string s = "RemeshOptions(";
        bool first = true;
        esr::for_each_option([&](const auto& spec) {
            s += (first ? "" : ", ") + std::string(spec.name) + "=" + std::string(py::repr(self.attr(spec.name)));
            first = false;
        });
        return s + ")";
    });

    m.def(
        "memory_estimate",
        [](std::size_t input_faces, std::int64_t target_vertices) {
            return esr::memory_needed(input_faces, target_vertices);
        },
        py::arg("input_faces"), py::arg("target_vertices"),
        "Bytes of memory a remesh of `input_faces` triangles to `target_vertices` vertices needs "
        "at its peak: the estimate remesh() checks against the machine's memory before it "
        "starts (esr-batch runs files side by side while their estimates fit).");

    m.def(
        "validate_mesh", &validate_mesh_arrays,
        py::arg("vertices"), py::arg("faces"),
        "Check a triangle mesh given as vertices (n, 3) and faces (m, 3).\n\n"
        "Returns a dict of what was accepted with warnings (e.g. isolated vertices dropped); "
        "raises ValueError naming the problem and where (non-finite coordinates, indices out "
        "of range, degenerate or duplicate faces, non-manifold edges or vertices, inconsistent "
        "orientation, empty input).");

    m.def(
        "mesh_stats", &mesh_stats_arrays,
        py::arg("vertices"), py::arg("faces"), py::arg("other_vertices") = py::none(),
        py::arg("other_faces") = py::none(), py::arg("samples") = esr::DistanceOptions{}.min_area_samples,
        py::arg("seed") = esr::DistanceOptions{}.random_seed,
        "Quality of a mesh as the paper's Table 1 measures it, as a dict (the same fields as "
        "`esr-remesh --stats`). With other_vertices/other_faces: a dict with 'original', "
        "'other' and 'distance' (two-sided Hausdorff and RMS over the original's bbox "
        "diagonal, from at least `samples` area samples per direction).");

    m.def(
        "remesh", &remesh_arrays,
        py::arg("vertices"), py::arg("faces"), py::kw_only(), py::arg("feature_edges") = py::none(),
        py::arg("density_weights") = py::none(), py::arg("options") = py::none(), py::arg("progress") = py::none(),
        py::arg("constraint_edges") = py::none(), py::arg("quality") = esr::kDefaultQuality,
        "Remesh a triangle mesh (paper 3): returns {'vertices': (N,3) float64, 'faces': (M,3) int64, "
        "'stats': dict, its 'warnings' a list of what the run gave up to reach the count, e.g. a "
        "relaxed fidelity test, docs/DESIGN.md#stalled-decimation} and the result's map onto the input "
        "(docs/DESIGN.md#result-map):\n"
        "  'vertex_face' (N,) int32: the row of `faces` on which output vertex i's tracked point lies\n"
        "  'vertex_barycentric' (N,3) float64: that point's barycentrics w.r.t. faces[vertex_face[i]]\n"
        "     in the row's corner order (sum 1, each >= 0)\n"
        "  'corner_face' (M,3) int32: per output face f and corner k (vertex faces[f][k] of the\n"
        "     result) a row on f's side of every constraint curve holding the corner's point\n"
        "     (without constraint curves vertex_face of that vertex)\n"
        "  'corner_barycentric' (M,3,3) float64: the corner's barycentrics w.r.t. that row\n"
        "  'face_source' (M,) int32: the row output face f's interior lies on\n\n"
        "feature_edges: optional (k,2) integer vertex pairs kept as creases (e.g. Blender's sharp "
        "edges). constraint_edges: optional (k,2) integer vertex pairs, each an edge of the input "
        "(else ValueError naming the pair), kept as curves: the result has edges along them and "
        "no face across one (UV island borders, material borders); unlike feature_edges they "
        "change no normal and no fidelity test. density_weights: optional per-vertex weights in [0,1]; weight 1 asks for "
        "options.painted_density_ratio times the vertex density. progress: optional "
        "callable(stage: str, fraction: float) -> bool, called with the GIL held; returning True "
        "cancels (raises esr_native.Cancelled). quality: 'draft', 'balanced' (the default: "
        "`options` as given) or 'best', a preset of the sweep counts applied first; the fields of "
        "`options` that differ from their defaults override it (RemeshOptions.with_quality). "
        "Raises ValueError on bad input and RemeshError "
        "when the method fails; the GIL is released while it works.");
}
