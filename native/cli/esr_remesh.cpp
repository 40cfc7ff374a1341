// esr-remesh: command-line front end for scripts.
//
//   esr-remesh INPUT OUTPUT --target-vertices N [...]   remesh INPUT, write OUTPUT
//   esr-remesh --stats ORIGINAL [OTHER]   quality of one mesh, or of OTHER against ORIGINAL,
//                                         as one JSON object on stdout
//
// Exit status: 0 success, 2 bad input or usage (message on stderr), 1 internal error.
#include "esr/core/errors.h"
#include "esr/io/mesh_io.h"
#include "esr/pipeline/remesh.h"
#include "esr/metrics/stats_report.h"

#include <cmath>
#include <type_traits>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// The usage text. The flags' defaults and the list of --set options come from RemeshOptions'
// own definitions (esr::for_each_option), so they cannot drift from the core.
std::string number_text(double value)
{
    std::ostringstream s;
    s << value;
    return s.str();
}

// `text` as lines of at most `width` characters, each starting with `indent`.
std::string wrapped(const std::string& text, const std::string& indent, std::size_t width)
{
    std::istringstream words(text);
    std::string out, line, word;
    while (words >> word) {
        if (!line.empty() && indent.size() + line.size() + 1 + word.size() > width) {
            out += indent + line + "\n";
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
    }
    if (!line.empty()) out += indent + line + "\n";
    return out;
}

std::string option_list()
{
    const esr::RemeshOptions defaults;
    std::string out;
    esr::for_each_option([&](const auto& spec) {
        out += "  " + std::string(spec.name) + "=" + esr::value_text(spec, defaults.*spec.member) + ", " +
               esr::range_text(spec) + "\n";
        out += wrapped(spec.description, "      ", 78);
    });
    return out;
}

std::string usage()
{
    const esr::RemeshOptions d;
    return "usage: esr-remesh INPUT OUTPUT --target-vertices N [--feature-angle DEG] [--contrast G]\n"
           "                  [--density-weights FILE] [--stats-json FILE] [--seed S] [--no-regularize]\n"
           "                  [--features-out FILE.obj] [--set NAME=VALUE ...]\n"
           "       esr-remesh --stats ORIGINAL [OTHER] [--samples N] [--seed S] [--compact]\n"
           "\n"
           "  INPUT OUTPUT              remesh INPUT into OUTPUT (format from the extension)\n"
           "  --target-vertices N       number of output vertices (> 0)\n"
           "  --feature-angle DEG       crease angle between face normals, degrees (" +
           number_text(d.feature_angle_rad / esr::kRadiansPerDegree) +
           ")\n"
           "  --contrast G              curvature adaptivity gamma, 0 = uniform (" +
           number_text(d.density_contrast) +
           ")\n"
           "  --density-weights FILE    one weight in [0, 1] per input vertex, one per line:\n"
           "                            weight 1 is painted_density_ratio (" +
           number_text(d.painted_density_ratio) +
           ") times denser\n"
           "  --stats-json FILE         write the remeshing statistics as JSON\n"
           "  --seed S                  random seed; equal seeds give equal results (" +
           std::to_string(d.random_seed) +
           ")\n"
           "  --no-regularize           skip the connectivity regularization\n"
           "  --features-out FILE.obj   write the creases and corners found in INPUT (OBJ lines and\n"
           "                            points over its vertices; Blender imports it) to check them\n"
           "  --set NAME=VALUE          any option below (angles in radians), e.g. --set angle_iterations=10\n"
           "\n"
           "  --stats ORIGINAL [OTHER]  print the quality of ORIGINAL, or of OTHER against ORIGINAL\n"
           "                            (with Hausdorff and RMS distances over ORIGINAL's bbox diagonal)\n"
           "                            as one JSON object on stdout\n"
           "  --samples N               at least N area samples per direction for distances (" +
           std::to_string(esr::DistanceOptions{}.min_area_samples) +
           ")\n"
           "  --seed S                  seed of the distance sampling (" +
           std::to_string(esr::DistanceOptions{}.random_seed) +
           ")\n"
           "  --compact                 JSON on one line\n"
           "  --help, --version\n"
           "\n"
           "Options (NAME=default, range):\n" +
           option_list() +
           "\n"
           "Files: OFF, OBJ, PLY, STL. Exit status: 0 ok, 2 bad input or usage, 1 internal error.\n";
}

struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

std::uint64_t parse_count(const std::string& flag, const std::string& text)
{
    try {
        std::size_t used = 0;
        const long long value = std::stoll(text, &used);
        if (used == text.size() && value >= 0) return static_cast<std::uint64_t>(value);
    } catch (const std::exception&) {
    }
    throw UsageError(flag + " needs a non-negative integer, got '" + text + "'");
}

double parse_real(const std::string& flag, const std::string& text)
{
    try {
        std::size_t used = 0;
        const double value = std::stod(text, &used);
        if (used == text.size() && std::isfinite(value)) return value;
    } catch (const std::exception&) {
    }
    throw UsageError(flag + " needs a number, got '" + text + "'");
}

std::vector<double> read_weights(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw esr::InvalidInputError("cannot read density weights '" + path + "'");
    std::vector<double> w;
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        try {
            std::size_t used = 0;
            w.push_back(std::stod(line, &used));
        } catch (const std::exception&) {
            throw esr::InvalidInputError("'" + path + "' line " + std::to_string(n) + ": not a number: " + line);
        }
    }
    return w;
}

// --set NAME=VALUE for any RemeshOptions field (the names of RemeshOptions.field_names()).
void set_option(esr::RemeshOptions& options, const std::string& assignment)
{
    const auto eq = assignment.find('=');
    if (eq == std::string::npos) throw UsageError("--set needs NAME=VALUE, got '" + assignment + "'");
    const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
    bool found = false;
    esr::for_each_option([&](const auto& spec) {
        if (name != spec.name) return;
        found = true;
        const auto member = spec.member;
        using T = std::remove_reference_t<decltype(options.*member)>;
        if constexpr (std::is_same_v<T, bool>) {
            if (text != "true" && text != "false" && text != "1" && text != "0")
                throw UsageError("--set " + name + " needs true or false, got '" + text + "'");
            options.*member = text == "true" || text == "1";
        } else if constexpr (std::is_floating_point_v<T>) {
            options.*member = parse_real("--set " + name, text);
        } else {
            try {
                std::size_t used = 0;
                const long long v = std::stoll(text, &used);
                if (used != text.size()) throw std::invalid_argument(text);
                options.*member = static_cast<T>(v);
            } catch (const std::exception&) {
                throw UsageError("--set " + name + " needs an integer, got '" + text + "'");
            }
        }
    });
    if (!found) throw UsageError("--set: no option named '" + name + "'");
}

// The features remesh() will keep, for the eye: every vertex of the input as read, each feature
// edge as an OBJ line, each corner as an OBJ point.
void write_features(const esr::TriMesh& mesh, const esr::RemeshOptions& options, const std::string& path)
{
    const esr::Features features = esr::detect_features(mesh, esr::feature_options(options, mesh));
    std::ofstream out(path);
    if (!out) throw esr::RemeshError("cannot write '" + path + "'");
    out << "# esr-remesh features: " << features.feature_edge_count << " feature edges, " << features.corner_count
        << " corners, " << features.curves.size() << " curves\n";
    out.precision(17);
    for (auto v : mesh.vertices()) {
        const auto& x = mesh.point(v);
        out << "v " << x[0] << " " << x[1] << " " << x[2] << "\n";
    }
    for (auto e : mesh.edges()) {
        if (!features.is_feature(e)) continue;
        const auto h = mesh.halfedge_handle(e, 0);
        out << "l " << mesh.from_vertex_handle(h).idx() + 1 << " " << mesh.to_vertex_handle(h).idx() + 1 << "\n";
    }
    for (auto v : mesh.vertices())
        if (features.type(v) == esr::VertexType::Corner) out << "p " << v.idx() + 1 << "\n";
    if (!out) throw esr::RemeshError("cannot write '" + path + "'");
}

int run_remesh(const std::vector<std::string>& files, esr::RemeshOptions options, bool target_given,
               const std::string& weights_path, const std::string& stats_path, const std::string& features_path)
{
    if (files.size() != 2) throw UsageError("remeshing takes INPUT and OUTPUT");
    if (!target_given) throw UsageError("give --target-vertices N");
    if (options.target_vertex_count <= 0)
        throw esr::InvalidInputError("--target-vertices must be > 0, got " + std::to_string(options.target_vertex_count));
    const esr::InputMesh input = esr::read_mesh(files[0]);
    if (!features_path.empty()) write_features(input.mesh, options, features_path);
    std::vector<double> weights;
    if (!weights_path.empty()) {
        const std::vector<double> given = read_weights(weights_path);
        if (given.size() != input.report.input_vertex_count)
            throw esr::InvalidInputError("'" + weights_path + "' has " + std::to_string(given.size()) +
                                         " weights for " + std::to_string(input.report.input_vertex_count) +
                                         " input vertices");
        for (auto i : input.input_vertex_of) weights.push_back(given[static_cast<std::size_t>(i)]);
    }
    const esr::RemeshResult result = esr::remesh(input.mesh, options, {}, weights);
    esr::write_mesh(result.mesh, files[1]);
    const esr::Record record = esr::remesh_stats_record(result.stats);
    if (!stats_path.empty()) {
        std::ofstream out(stats_path);
        if (!out) throw esr::RemeshError("cannot write '" + stats_path + "'");
        out << record.to_json(2) << "\n";
    }
    const auto& q = result.stats.quality_after;
    std::cout << "esr-remesh: " << files[1] << ": " << q.vertex_count << " vertices, " << q.irregular_vertex_percent
              << " % irregular, min angle " << q.min_angle_deg << ", mean min angle " << q.mean_min_angle_deg
              << ", " << result.stats.seconds << " s\n";
    return kExitOk;
}

int run(const std::vector<std::string>& args)
{
    std::vector<std::string> files;
    bool stats = false, compact = false, target_given = false;
    esr::DistanceOptions distance;
    esr::RemeshOptions options;
    std::string weights_path, stats_path, features_path;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
            return args[++i];
        };
        if (a == "--help" || a == "-h") {
            std::cout << usage();
            return kExitOk;
        } else if (a == "--version") {
            std::cout << "esr-remesh " << ESR_VERSION << "\n";
            return kExitOk;
        } else if (a == "--stats") {
            stats = true;
        } else if (a == "--samples") {
            distance.min_area_samples = parse_count(a, value());
        } else if (a == "--seed") {
            distance.random_seed = options.random_seed = parse_count(a, value());
        } else if (a == "--target-vertices") {
            const std::string& v = value();
            try {
                std::size_t used = 0;
                options.target_vertex_count = std::stoll(v, &used);
                if (used != v.size()) throw std::invalid_argument(v);
            } catch (const std::exception&) {
                throw UsageError("--target-vertices needs an integer, got '" + v + "'");
            }
            target_given = true;
        } else if (a == "--feature-angle") {
            options.feature_angle_rad = parse_real(a, value()) * M_PI / 180.0;
        } else if (a == "--contrast") {
            options.density_contrast = parse_real(a, value());
        } else if (a == "--density-weights") {
            weights_path = value();
        } else if (a == "--stats-json") {
            stats_path = value();
        } else if (a == "--features-out") {
            features_path = value();
        } else if (a == "--no-regularize") {
            options.regularize = false;
        } else if (a == "--set") {
            set_option(options, value());
        } else if (a == "--compact") {
            compact = true;
        } else if (!a.empty() && a[0] == '-') {
            throw UsageError("unknown option '" + a + "'");
        } else {
            files.push_back(a);
        }
    }
    if (!stats) return run_remesh(files, options, target_given, weights_path, stats_path, features_path);
    if (files.empty() || files.size() > 2) throw UsageError("--stats takes one or two mesh files");

    const esr::InputMesh original = esr::read_mesh(files[0]);
    esr::Record report;
    if (files.size() == 2) {
        const esr::InputMesh other = esr::read_mesh(files[1]);
        report = esr::stats_report(original, &other, distance);
    } else {
        report = esr::stats_report(original);
    }
    std::cout << report.to_json(compact ? 0 : 2) << "\n";
    return kExitOk;
}

}  // namespace

int main(int argc, char** argv)
{
    try {
        return run(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const UsageError& e) {
        std::cerr << "esr-remesh: " << e.what() << "\n\n" << usage();
        return kExitBadInput;
    } catch (const esr::InvalidInputError& e) {
        std::cerr << "esr-remesh: bad input: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "esr-remesh: internal error: " << e.what() << "\n";
        return kExitInternal;
    } catch (...) {
        std::cerr << "esr-remesh: internal error of unknown type\n";
        return kExitInternal;
    }
}
