// esr-remesh: command-line front end for scripts.
//
//   esr-remesh --stats ORIGINAL [OTHER]   quality of one mesh, or of OTHER against ORIGINAL,
//                                         as one JSON object on stdout
//
// Exit status: 0 success, 2 bad input or usage (message on stderr), 1 internal error.
#include "esr/errors.h"
#include "esr/mesh_io.h"
#include "esr/stats_report.h"

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

const char* kUsage =
    "usage: esr-remesh --stats ORIGINAL [OTHER] [--samples N] [--seed S] [--compact]\n"
    "\n"
    "  --stats ORIGINAL [OTHER]  print the quality of ORIGINAL, or of OTHER against ORIGINAL\n"
    "                            (with Hausdorff and RMS distances over ORIGINAL's bbox diagonal)\n"
    "                            as one JSON object on stdout\n"
    "  --samples N               at least N area samples per direction for distances (200000)\n"
    "  --seed S                  seed of the distance sampling (1)\n"
    "  --compact                 JSON on one line\n"
    "  --help, --version\n"
    "\n"
    "Files: OFF, OBJ, PLY, STL. Exit status: 0 ok, 2 bad input or usage, 1 internal error.\n";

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

int run(const std::vector<std::string>& args)
{
    std::vector<std::string> files;
    bool stats = false, compact = false;
    esr::DistanceOptions distance;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
            return args[++i];
        };
        if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            return kExitOk;
        } else if (a == "--version") {
            std::cout << "esr-remesh " << ESR_VERSION << "\n";
            return kExitOk;
        } else if (a == "--stats") {
            stats = true;
        } else if (a == "--samples") {
            distance.min_area_samples = parse_count(a, value());
        } else if (a == "--seed") {
            distance.random_seed = parse_count(a, value());
        } else if (a == "--compact") {
            compact = true;
        } else if (!a.empty() && a[0] == '-') {
            throw UsageError("unknown option '" + a + "'");
        } else {
            files.push_back(a);
        }
    }
    if (!stats) throw UsageError("nothing to do: give --stats");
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
        std::cerr << "esr-remesh: " << e.what() << "\n\n" << kUsage;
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
