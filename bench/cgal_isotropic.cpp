// esr-cgal-remesh: the benchmark peer. CGAL's isotropic remeshing (Botsch & Kobbelt 2004, as in
// CGAL::Polygon_mesh_processing 5.5) with sharp edges and borders kept, run as one process on one
// OFF file so that bench/run_benchmark.py can time it the same way it times esr-remesh.
//
//   esr-cgal-remesh INPUT.off OUTPUT.off --edge-length L [--iterations 5] [--feature-angle 60]
//
// stdout: one JSON line {"vertices":..,"faces":..,"seconds_remesh":..,...}.
// Exit status: 0 ok, 2 bad usage or unreadable input, 1 CGAL failed.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh/IO/OFF.h>
#include <CGAL/version.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using EdgeIndex = SurfaceMesh::Edge_index;
namespace pmp = CGAL::Polygon_mesh_processing;

constexpr int exit_ok = 0;
constexpr int exit_internal = 1;
constexpr int exit_bad_input = 2;  // same convention as esr-remesh

struct CliOptions {
    std::string input_path;
    std::string output_path;
    double edge_length = 0.0;        // L, the target edge length (absolute, in model units)
    int iteration_count = 5;         // rounds of split/collapse/flip/relax
    double feature_angle_deg = 60.0;  // dihedral angle above which an edge is kept sharp
};

void print_usage(std::ostream& os)
{
    os << "usage: esr-cgal-remesh INPUT.off OUTPUT.off --edge-length L [--iterations 5]"
          " [--feature-angle 60]\n\n"
          "  Remeshes INPUT with CGAL::Polygon_mesh_processing::isotropic_remeshing, keeping\n"
          "  sharp edges (dihedral angle > feature angle, degrees) and borders, and writes OUTPUT.\n"
          "  Prints {\"vertices\":..,\"faces\":..,\"seconds_remesh\":..} on stdout.\n"
          "  Exit status: 0 ok, 2 bad usage or unreadable input, 1 internal error.\n"
          "  --help, --version\n";
}

// Parses a whole token as a number; std::stod alone accepts "1.5abc".
bool parse_double(const std::string& text, double& value)
{
    try {
        std::size_t used = 0;
        value = std::stod(text, &used);
        return used == text.size() && std::isfinite(value);
    } catch (const std::exception&) {
        return false;
    }
}

bool parse_int(const std::string& text, int& value)
{
    try {
        std::size_t used = 0;
        value = std::stoi(text, &used);
        return used == text.size();
    } catch (const std::exception&) {
        return false;
    }
}

// Returns an empty string on success, otherwise what was wrong with the command line.
std::string parse_cli(int argc, char** argv, CliOptions& options, bool& wants_help,
                      bool& wants_version)
{
    std::vector<std::string> positional;
    bool has_edge_length = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool has_value = i + 1 < argc;
        if (arg == "--help" || arg == "-h") {
            wants_help = true;
            return {};
        } else if (arg == "--version") {
            wants_version = true;
            return {};
        } else if (arg == "--edge-length") {
            if (!has_value || !parse_double(argv[++i], options.edge_length))
                return "--edge-length needs a number";
            has_edge_length = true;
        } else if (arg == "--iterations") {
            if (!has_value || !parse_int(argv[++i], options.iteration_count))
                return "--iterations needs an integer";
        } else if (arg == "--feature-angle") {
            if (!has_value || !parse_double(argv[++i], options.feature_angle_deg))
                return "--feature-angle needs a number (degrees)";
        } else if (arg.size() > 1 && arg[0] == '-') {
            return "unknown option '" + arg + "'";
        } else {
            positional.push_back(arg);
        }
    }
    if (positional.size() != 2)
        return "expected INPUT and OUTPUT, got " + std::to_string(positional.size()) + " paths";
    options.input_path = positional[0];
    options.output_path = positional[1];
    if (!has_edge_length)
        return "--edge-length is required";
    if (!(options.edge_length > 0.0))
        return "--edge-length must be > 0, got " + std::to_string(options.edge_length);
    if (options.iteration_count < 1)
        return "--iterations must be >= 1, got " + std::to_string(options.iteration_count);
    if (!(options.feature_angle_deg > 0.0 && options.feature_angle_deg <= 180.0))
        return "--feature-angle must be in (0, 180], got " +
               std::to_string(options.feature_angle_deg);
    return {};
}

struct RemeshCounts {
    std::size_t sharp_edge_count = 0;        // sharp or border edges before splitting
    std::size_t constrained_edge_count = 0;  // after splitting them to <= L
};

// Feature detection, constraint splitting and remeshing: everything but I/O, which is what
// "seconds_remesh" measures.
RemeshCounts remesh(SurfaceMesh& mesh, const CliOptions& options)
{
    RemeshCounts counts;

    // detect_sharp_edges also marks border edges, so this one map holds every edge that
    // isotropic_remeshing must keep (it treats borders as constrained anyway).
    auto ecm = mesh.add_property_map<EdgeIndex, bool>("e:esr_bench_is_constrained", false).first;
    pmp::detect_sharp_edges(mesh, options.feature_angle_deg, ecm);

    std::vector<EdgeIndex> constrained;
    for (EdgeIndex e : mesh.edges())
        if (get(ecm, e))
            constrained.push_back(e);
    counts.sharp_edge_count = constrained.size();

    // protect_constraints(true) requires constrained edges <= 4/3 L (a precondition, unchecked in
    // release builds, and the remesher may not terminate otherwise). As CGAL's
    // isotropic_remeshing_example.cpp does with the border, split them to <= L first; the split
    // propagates the constrained flag to both halves.
    pmp::split_long_edges(constrained, options.edge_length, mesh,
                          pmp::parameters::edge_is_constrained_map(ecm));

    for (EdgeIndex e : mesh.edges())
        if (get(ecm, e))
            ++counts.constrained_edge_count;

    pmp::isotropic_remeshing(faces(mesh), options.edge_length, mesh,
                             pmp::parameters::number_of_iterations(options.iteration_count)
                                 .protect_constraints(true)
                                 .edge_is_constrained_map(ecm));

    mesh.remove_property_map(ecm);
    // Collapses only mark elements removed; compact so the writer and the counts see live ones.
    mesh.collect_garbage();
    return counts;
}

int run(const CliOptions& options)
{
    SurfaceMesh mesh;
    {
        std::ifstream in(options.input_path);
        if (!in) {
            std::cerr << "esr-cgal-remesh: cannot open '" << options.input_path << "'\n";
            return exit_bad_input;
        }
        // read_OFF on a Surface_mesh keeps the file's connectivity as is; the PMP
        // read_polygon_mesh would merge coincident points (cow.off has a pair) first.
        if (!CGAL::IO::read_OFF(in, mesh) || mesh.is_empty()) {
            std::cerr << "esr-cgal-remesh: '" << options.input_path
                      << "' is not a readable manifold OFF surface\n";
            return exit_bad_input;
        }
    }
    if (!CGAL::is_triangle_mesh(mesh)) {
        std::cerr << "esr-cgal-remesh: triangulating polygons of '" << options.input_path << "'\n";
        pmp::triangulate_faces(mesh);
    }

    const auto start = std::chrono::steady_clock::now();
    const RemeshCounts counts = remesh(mesh, options);
    const double seconds_remesh =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    {
        std::ofstream out(options.output_path);
        // 17 significant digits round-trip a double, so the metric sees CGAL's exact output.
        if (!out || !CGAL::IO::write_OFF(out, mesh, CGAL::parameters::stream_precision(17))) {
            std::cerr << "esr-cgal-remesh: cannot write '" << options.output_path << "'\n";
            return exit_bad_input;
        }
    }

    std::cout << "{\"vertices\":" << mesh.number_of_vertices()
              << ",\"faces\":" << mesh.number_of_faces()
              << ",\"seconds_remesh\":" << seconds_remesh
              << ",\"edge_length\":" << std::setprecision(17) << options.edge_length
              << std::setprecision(6)
              << ",\"iterations\":" << options.iteration_count
              << ",\"feature_angle_deg\":" << options.feature_angle_deg
              << ",\"sharp_edges\":" << counts.sharp_edge_count
              << ",\"constrained_edges_after_split\":" << counts.constrained_edge_count << "}\n";
    return exit_ok;
}

}  // namespace

int main(int argc, char** argv)
{
    CliOptions options;
    bool wants_help = false;
    bool wants_version = false;
    const std::string error = parse_cli(argc, argv, options, wants_help, wants_version);
    if (wants_help) {
        print_usage(std::cout);
        return exit_ok;
    }
    if (wants_version) {
        std::cout << "esr-cgal-remesh (CGAL " << CGAL_VERSION_STR << ")\n";
        return exit_ok;
    }
    if (!error.empty()) {
        std::cerr << "esr-cgal-remesh: " << error << "\n\n";
        print_usage(std::cerr);
        return exit_bad_input;
    }
    try {
        return run(options);
    } catch (const std::exception& err) {
        // CGAL reports broken preconditions and failed constructions as exceptions.
        std::cerr << "esr-cgal-remesh: CGAL failed: " << err.what() << "\n";
        return exit_internal;
    }
}
