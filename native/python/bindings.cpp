// esr_native: the Python face of esr_core, on numpy arrays.
//
// Arrays are copied into C++ containers while the GIL is held; the native work then runs with
// the GIL released. Bad input raises ValueError (esr::InvalidInputError is a
// std::invalid_argument), a failure of the method raises esr_native.RemeshError. No C++
// exception and no assert reaches Blender.
#include "esr/errors.h"
#include "esr/mesh_io.h"
#include "esr/options.h"
#include "esr/stats_report.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace {

// Checks an array's dtype and shape and copies it, naming the argument in the error.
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

    // RemeshOptions: every field comes from esr::for_each_option, so C++, Python and the add-on
    // cannot drift apart.
    py::class_<esr::RemeshOptions> options(m, "RemeshOptions",
                                           "Parameters of the remesher; defaults from the paper "
                                           "and ALGORITHM.md section 17.");
    options.def(py::init<>());
    py::list names;
    esr::for_each_option([&](const char* name, auto member, const char* doc) {
        options.def_readwrite(name, member, doc);
        names.append(name);
    });
    options.def_static(
        "field_names", [names]() { return names; }, "Names of all fields, in declaration order.");
    options.def("validate", [](const esr::RemeshOptions& o) { esr::validate(o); },
                "Raise ValueError naming the first field out of range.");
    options.def("__repr__", [](const esr::RemeshOptions& o) {
        py::object self = py::cast(o);
        std::string s = "RemeshOptions(";
        bool first = true;
        esr::for_each_option([&](const char* name, auto, const char*) {
            s += (first ? "" : ", ") + std::string(name) + "=" + std::string(py::repr(self.attr(name)));
            first = false;
        });
        return s + ")";
    });

    m.def(
        "validate_mesh",
        [](const py::array& vertices, const py::array& faces) {
            esr::TriangleSoup soup = soup_from_arrays(vertices, faces, "vertices", "faces");
            esr::Record report;
            {
                py::gil_scoped_release release;
                const esr::InputMesh mesh = esr::build_mesh(soup);
                report = esr::input_record(mesh.report);
            }
            return to_python(report);
        },
        py::arg("vertices"), py::arg("faces"),
        "Check a triangle mesh given as vertices (n, 3) and faces (m, 3).\n\n"
        "Returns a dict of what was accepted with warnings (e.g. isolated vertices dropped); "
        "raises ValueError naming the problem and where (non-finite coordinates, indices out "
        "of range, degenerate or duplicate faces, non-manifold edges or vertices, inconsistent "
        "orientation, empty input).");

    m.def(
        "mesh_stats",
        [](const py::array& vertices, const py::array& faces, std::optional<py::array> other_vertices,
           std::optional<py::array> other_faces, std::size_t samples, std::uint64_t seed) {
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
        },
        py::arg("vertices"), py::arg("faces"), py::arg("other_vertices") = py::none(),
        py::arg("other_faces") = py::none(), py::arg("samples") = esr::DistanceOptions{}.min_area_samples,
        py::arg("seed") = esr::DistanceOptions{}.random_seed,
        "Quality of a mesh as the paper's Table 1 measures it, as a dict (the same fields as "
        "`esr-remesh --stats`). With other_vertices/other_faces: a dict with 'original', "
        "'other' and 'distance' (two-sided Hausdorff and RMS over the original's bbox "
        "diagonal, from at least `samples` area samples per direction).");
}
