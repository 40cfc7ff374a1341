// esr-remesh: command-line front end for scripts.
//
//   esr-remesh INPUT OUTPUT --target-vertices N [...]   remesh INPUT, write OUTPUT
//   esr-remesh --stats ORIGINAL [OTHER]   quality of one mesh, or of OTHER against ORIGINAL,
//                                         as one JSON object on stdout
//   esr-remesh --check [...]              check the remeshing options, remesh nothing
//
// Exit status: 0 success, 2 bad input or usage (message on stderr), 1 remeshing failed. Every
// path is checked before the work starts, and the outputs are written all or nothing.
#include "esr/core/angles.h"
#include "esr/core/errors.h"
#include "esr/core/quality.h"
#include "esr/io/files.h"
#include "esr/io/mesh_io.h"
#include "esr/pipeline/remesh.h"
#include "esr/metrics/stats_report.h"
#include "terminal_progress.h"

#include <unistd.h>

#include <cmath>
#include <type_traits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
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

// The presets' lines of the usage text, from their table (esr/core/quality.h).
std::string quality_list()
{
    std::string out;
    for (const esr::QualityPreset& p : esr::quality_presets())
        out += wrapped(std::string(p.name) + (p.name == std::string(esr::kDefaultQuality) ? " (default): " : ": ") +
                           p.description,
                       "                              ", 96);
    return out;
}

std::string usage()
{
    const esr::RemeshOptions d;
    return "usage: esr-remesh INPUT OUTPUT --target-vertices N [--feature-angle DEG] [--contrast G]\n"
           "                  [--density-weights FILE] [--stats-json FILE] [--seed S] [--no-regularize]\n"
           "                  [--features-out FILE.obj] [--constraint-edges FILE] [--map-out FILE]\n"
           "                  [--progress] [--quality draft|balanced|best] [--set NAME=VALUE ...]\n"
           "       esr-remesh --stats ORIGINAL [OTHER] [--samples N] [--seed S] [--compact]\n"
           "       esr-remesh --check --target-vertices N [...]\n"
           "\n"
           "  INPUT OUTPUT              remesh INPUT into OUTPUT (format from the extension)\n"
           "  --target-vertices N       number of output vertices (> 0)\n"
           "  --feature-angle DEG       crease angle between face normals, degrees (" +
           number_text(esr::degrees(d.feature_angle_rad)) +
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
           "  --constraint-edges FILE   edges kept as curves, one 'a b' pair of INPUT's vertex indices\n"
           "                            a line (UV seams, material borders): the result has edges\n"
           "                            along them and no face across one\n"
           "  --map-out FILE            write where each output vertex, face corner and face lies on\n"
           "                            INPUT (input triangles and barycentrics; format in\n"
           "                            docs/DESIGN.md#result-map)\n"
           "  --quality NAME            a preset of the sweep counts, applied before the other options\n"
           "                            (which override it):\n" +
           quality_list() +
           "  --set NAME=VALUE          any option below (angles in radians), e.g. --set angle_iterations=10,\n"
           "                            or a tuning value of esr/core/tuning.h (angles in degrees)\n"
           "  --progress                show the stage and time on stderr (on by itself on a terminal)\n"
           "\n"
           "  --stats ORIGINAL [OTHER]  print the quality of ORIGINAL, or of OTHER against ORIGINAL\n"
           "                            (with Hausdorff and RMS distances over ORIGINAL's bbox diagonal)\n"
           "                            as one JSON object on stdout\n"
           "  --samples N               at least N area samples per direction for distances, at most\n"
           "                            " + std::to_string(esr::kMaxAreaSamples) + " (" +
           std::to_string(esr::DistanceOptions{}.min_area_samples) +
           ")\n"
           "  --seed S                  seed of the distance sampling (" +
           std::to_string(esr::DistanceOptions{}.random_seed) +
           ")\n"
           "  --compact                 JSON on one line\n"
           "\n"
           "  --check                   check the remeshing options as a run would, read and write\n"
           "                            nothing: exit 0 when they are valid, 2 naming the first\n"
           "                            bad one (esr-batch checks its options so before it starts)\n"
           "  --help, --version\n"
           "\n"
           "Options (NAME=default, range):\n" +
           option_list() +
           "\n"
           "Files: OFF, OBJ, PLY, STL (binary, float32). Exit status: 0 ok, 2 bad input or usage,\n"
           "1 remeshing failed; the output files are written all together or not at all.\n";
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

// One pair of vertex indices a line ('a b'), blank lines skipped, for --constraint-edges.
std::vector<std::pair<std::int64_t, std::int64_t>> read_vertex_pairs(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw esr::InvalidInputError("cannot read constraint edges '" + path + "'");
    std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream fields(line);
        std::int64_t a = 0, b = 0;
        std::string rest;
        if (!(fields >> a >> b) || (fields >> rest))
            throw esr::InvalidInputError("'" + path + "' line " + std::to_string(n) + ": not two vertex indices: " + line);
        pairs.emplace_back(a, b);
    }
    return pairs;
}

// `text` read into `field` (a bool, a number or an integer), for --set NAME=VALUE.
template <class T>
void assign(T& field, const std::string& name, const std::string& text)
{
    if constexpr (std::is_same_v<T, bool>) {
        if (text != "true" && text != "false" && text != "1" && text != "0")
            throw UsageError("--set " + name + " needs true or false, got '" + text + "'");
        field = text == "true" || text == "1";
    } else if constexpr (std::is_floating_point_v<T>) {
        field = parse_real("--set " + name, text);
    } else {
        try {
            std::size_t used = 0;
            const long long v = std::stoll(text, &used);
            if (used != text.size()) throw std::invalid_argument(text);
            field = static_cast<T>(v);
        } catch (const std::exception&) {
            throw UsageError("--set " + name + " needs an integer, got '" + text + "'");
        }
    }
}

// --set NAME=VALUE for any RemeshOptions field (the names of RemeshOptions.field_names()) or
// any tuning value (esr/core/tuning.h: not user options, but a benchmark may measure others).
void set_option(esr::RemeshOptions& options, esr::Tuning& tuning, const std::string& assignment)
{
    const auto eq = assignment.find('=');
    if (eq == std::string::npos) throw UsageError("--set needs NAME=VALUE, got '" + assignment + "'");
    const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
    bool found = false;
    esr::for_each_option([&](const auto& spec) {
        if (name != spec.name) return;
        found = true;
        assign(options.*spec.member, name, text);
    });
    esr::for_each_tuning([&](const char* field, auto member) {
        if (name != field) return;
        found = true;
        assign(tuning.*member, name, text);
    });
    if (!found) throw UsageError("--set: no option or tuning value named '" + name + "'");
}

// The features remesh() will keep, for the eye: every vertex of the input as read, each feature
// edge as an OBJ line, each corner as an OBJ point.
std::string features_text(const esr::TriMesh& mesh, const esr::RemeshOptions& options, const esr::Tuning& tuning)
{
    const esr::Features features = esr::detect_features(mesh, esr::feature_options(options, mesh, tuning));
    std::ostringstream out;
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
    return out.str();
}

// Every file the run reads or writes, checked before any work: a bad path is found in a
// second, not after minutes of remeshing, and no output is written beside another's failure.
// `outputs`: (role, path) of each file to write.
void check_paths(const std::vector<std::pair<std::string, std::string>>& inputs,
                 const std::vector<std::pair<std::string, std::string>>& outputs)
{
    for (const auto& [role, path] : inputs) esr::check_readable_file(path, role);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const auto& [role, path] = outputs[i];
        esr::check_writable_file(path, role);
        std::error_code ec;
        const auto here = std::filesystem::weakly_canonical(path, ec);
        for (std::size_t j = 0; j < i; ++j)
            if (!ec && here == std::filesystem::weakly_canonical(outputs[j].second, ec))
                throw esr::InvalidInputError(outputs[j].first + " and " + role + " name the same file '" + path + "'");
    }
}

// The result's map as text (docs/DESIGN.md#result-map): a header, INPUT's triangles (corners as
// INPUT's vertex indices, polygons fanned in order), then one line per output vertex and one per
// output face. Full double precision, so a reader recovers the barycentrics exactly.
std::string map_text(const esr::InputMesh& input, const esr::RemeshResult& result)
{
    const esr::TriMesh& o = input.mesh;
    const esr::ResultMap& map = result.map;
    std::ostringstream out;
    out.precision(17);
    out << "esr-remesh map 1\n"
        << "input_triangles " << o.n_faces() << "\n"
        << "output_vertices " << map.vertex_face.size() << "\n"
        << "output_faces " << map.face_source.size() << "\n";
    for (auto f : o.faces()) {
        out << "t";
        for (auto h : esr::face_corners(o, f)) out << " " << input.input_vertex_of[o.to_vertex_handle(h).idx()];
        out << "\n";
    }
    auto bary = [&](const esr::Bary& b) { out << " " << b[0] << " " << b[1] << " " << b[2]; };
    for (std::size_t v = 0; v < map.vertex_face.size(); ++v) {
        out << "v " << map.vertex_face[v];
        bary(map.vertex_bary[v]);
        out << "\n";
    }
    for (std::size_t f = 0; f < map.face_source.size(); ++f) {
        out << "f " << map.face_source[f];
        for (int k = 0; k < 3; ++k) {
            out << " " << map.corner_face[f][k];
            bary(map.corner_bary[f][k]);
        }
        out << "\n";
    }
    return out.str();
}

// The checks of the options a run makes before it reads anything (--check makes only these).
void check_remesh_options(const esr::RemeshOptions& options, const esr::Tuning& tuning, bool target_given)
{
    if (!target_given) throw UsageError("give --target-vertices N");
    if (options.target_vertex_count <= 0)
        throw esr::InvalidInputError("--target-vertices must be > 0, got " + std::to_string(options.target_vertex_count));
    esr::validate(options);
    esr::validate(tuning);
}

int run_remesh(const std::vector<std::string>& files, esr::RemeshOptions options, const esr::Tuning& tuning,
               bool target_given, const std::string& weights_path, const std::string& stats_path,
               const std::string& features_path, const std::string& constraints_path, const std::string& map_path,
               esr::Progress* progress)
{
    if (files.size() != 2) throw UsageError("remeshing takes INPUT and OUTPUT");
    check_remesh_options(options, tuning, target_given);
    std::vector<std::pair<std::string, std::string>> inputs{{"INPUT", files[0]}}, outputs{{"OUTPUT", files[1]}};
    if (!weights_path.empty()) inputs.emplace_back("--density-weights", weights_path);
    if (!stats_path.empty()) outputs.emplace_back("--stats-json", stats_path);
    if (!features_path.empty()) outputs.emplace_back("--features-out", features_path);
    if (!constraints_path.empty()) inputs.emplace_back("--constraint-edges", constraints_path);
    if (!map_path.empty()) outputs.emplace_back("--map-out", map_path);
    check_paths(inputs, outputs);
    esr::check_mesh_file_type(files[1], "OUTPUT");

    const esr::InputMesh input = esr::read_mesh(files[0]);
    std::vector<double> weights;
    if (!weights_path.empty()) {
        const std::vector<double> given = read_weights(weights_path);
        if (given.size() != input.report.input_vertex_count)
            throw esr::InvalidInputError("'" + weights_path + "' has " + std::to_string(given.size()) +
                                         " weights for " + std::to_string(input.report.input_vertex_count) +
                                         " input vertices");
        weights = esr::per_mesh_vertex(input, given);
    }
    std::vector<std::pair<std::string, std::string>> contents;  // every output, complete, before any is written
    if (!features_path.empty()) contents.emplace_back(features_path, features_text(input.mesh, options, tuning));
    const std::vector<std::pair<int, int>> constraints =
        constraints_path.empty() ? std::vector<std::pair<int, int>>()
                                 : esr::mesh_edges(input, read_vertex_pairs(constraints_path), "constraint edge");
    const esr::RemeshResult result = esr::remesh(input.mesh, options, {}, weights, progress, tuning, constraints);
    contents.emplace_back(files[1], esr::mesh_file_bytes(result.mesh, files[1]));
    if (!map_path.empty()) contents.emplace_back(map_path, map_text(input, result));
    if (!stats_path.empty()) contents.emplace_back(stats_path, esr::remesh_stats_record(result.stats).to_json(2) + "\n");
    esr::write_files_atomically(contents);
    const auto& q = result.stats.quality_after;
    std::cout << "esr-remesh: " << files[1] << ": " << q.vertex_count << " vertices, " << q.irregular_vertex_percent
              << " % irregular, min angle " << q.min_angle_deg << ", mean min angle " << q.mean_min_angle_deg
              << ", " << result.stats.seconds << " s\n";
    for (const std::string& warning : result.stats.warnings) std::cerr << "esr-remesh: warning: " << warning << "\n";
    return kExitOk;
}

// The options of --quality NAME's preset, wherever the flag stands, so that --set and the other
// flags override it.
esr::RemeshOptions preset_options(const std::vector<std::string>& args)
{
    esr::RemeshOptions options;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (args[i] != "--quality") continue;
        if (i + 1 >= args.size()) throw UsageError("--quality needs a value");
        try {
            esr::apply_quality(esr::quality_preset(args[i + 1]), options);
        } catch (const esr::InvalidInputError& e) {
            throw UsageError(std::string("--") + e.what());
        }
    }
    return options;
}

int run(const std::vector<std::string>& args)
{
    std::vector<std::string> files;
    bool stats = false, compact = false, target_given = false, check = false, show_progress = false;
    esr::DistanceOptions distance;
    esr::RemeshOptions options = preset_options(args);
    esr::Tuning tuning;
    std::string weights_path, stats_path, features_path, constraints_path, map_path;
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
        } else if (a == "--check") {
            check = true;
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
            options.feature_angle_rad = esr::radians(parse_real(a, value()));
        } else if (a == "--contrast") {
            options.density_contrast = parse_real(a, value());
        } else if (a == "--density-weights") {
            weights_path = value();
        } else if (a == "--stats-json") {
            stats_path = value();
        } else if (a == "--features-out") {
            features_path = value();
        } else if (a == "--constraint-edges") {
            constraints_path = value();
        } else if (a == "--map-out") {
            map_path = value();
        } else if (a == "--no-regularize") {
            options.regularize = false;
        } else if (a == "--quality") {
            value();  // applied first, by preset_options
        } else if (a == "--set") {
            set_option(options, tuning, value());
        } else if (a == "--compact") {
            compact = true;
        } else if (a == "--progress") {
            show_progress = true;
        } else if (!a.empty() && a[0] == '-') {
            throw UsageError("unknown option '" + a + "'");
        } else {
            files.push_back(a);
        }
    }
    if (check) {
        if (!files.empty()) throw UsageError("--check takes no files");
        check_remesh_options(options, tuning, target_given);
        return kExitOk;
    }
    if (!stats) {
        // progress on a terminal, or when asked for (a log)
        std::optional<esr::cli::TerminalProgress> progress;
        if (show_progress || ::isatty(STDERR_FILENO)) progress.emplace(stderr, ::isatty(STDERR_FILENO) != 0);
        return run_remesh(files, options, tuning, target_given, weights_path, stats_path, features_path,
                          constraints_path, map_path, progress ? &*progress : nullptr);
    }
    if (files.empty() || files.size() > 2) throw UsageError("--stats takes one or two mesh files");
    esr::validate(distance);
    for (std::size_t i = 0; i < files.size(); ++i) esr::check_readable_file(files[i], i == 0 ? "ORIGINAL" : "OTHER");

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
    } catch (const esr::RemeshError& e) {  // the method failed or its result broke a promise
        std::cerr << "esr-remesh: remeshing failed: " << e.what() << "\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        std::cerr << "esr-remesh: internal error: " << e.what() << "\n";
        return kExitInternal;
    } catch (...) {
        std::cerr << "esr-remesh: internal error of unknown type\n";
        return kExitInternal;
    }
}
