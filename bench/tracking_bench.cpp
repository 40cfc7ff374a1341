// esr-tracking-bench: measures the surface tracking of paper §3.2-4 on real models.
//
//   esr-tracking-bench MODEL.off [MODEL.off ...] [--passes 10] [--step 0.3]
//
// M = M_O; every movable vertex is moved `passes` times by a random step of up to `step` x its
// mean edge length, at the default fidelity thresholds. Prints, per model: look-ups that hit a
// patch already in the pool (and in the first list element, paper: "most"), faces visited per
// walk (paper: about 1.2), patches alive at the end and at peak, patch memory, peak RSS and the
// time per relocation. Not a test: it only reports.
#include "esr/surface/features.h"
#include "esr/io/mesh_io.h"
#include "esr/pipeline/relocation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace {

long peak_rss_kib()
{
    std::ifstream status("/proc/self/status");
    std::string key;
    long value = -1;
    while (status >> key) {
        if (key == "VmHWM:") {
            status >> value;
            return value;
        }
        std::getline(status, key);
    }
    return value;
}

}  // namespace

int main(int argc, char** argv)
{
    std::vector<std::string> models;
    int passes = 10;
    double step = 0.3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--passes" && i + 1 < argc) passes = std::stoi(argv[++i]);
        else if (a == "--step" && i + 1 < argc) step = std::stod(argv[++i]);
        else models.push_back(a);
    }
    if (models.empty()) {
        std::cerr << "usage: esr-tracking-bench MODEL.off [...] [--passes 10] [--step 0.3]\n";
        return 2;
    }
    std::printf("%-14s %8s %7s %9s %9s %8s %9s %8s %8s %9s %9s %9s %8s\n", "model", "faces", "moves", "moved%",
                "hit%", "first%", "faces/walk", "alive", "peak", "patchMiB", "rssMiB", "us/move", "tutte");
    try {
        for (const auto& path : models) {
            const esr::InputMesh input = esr::read_mesh(path);
            const esr::TriMesh& original = input.mesh;
            const esr::Features features = esr::detect_features(original, esr::FeatureOptions{});
            const esr::PnSurface pn(original, features);
            // T = tau x result face count (paper §4.4); here the result is M = M_O itself.
            const std::size_t lifetime = static_cast<std::size_t>(0.2 * static_cast<double>(original.n_faces()));
            esr::SurfaceMap map(original, features, pn, lifetime, 1);
            esr::WorkMesh work(original, features, pn);
            esr::MoveStats stats;
            const esr::MoveOptions options;
            std::mt19937 rng(1);
            std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), size(0.0, step);
            esr::StarMap star;
            std::size_t attempts = 0;
            const auto start = std::chrono::steady_clock::now();
            for (int pass = 0; pass < passes; ++pass)
                for (auto v : work.mesh.vertices()) {
                    if (!esr::build_star_map(work, v, star)) continue;
                    const double a = angle(rng), s = size(rng) * star.mean_radius;
                    esr::move_vertex(work, map, star, Eigen::Vector2d(s * std::cos(a), s * std::sin(a)), options, stats);
                    ++attempts;
                }
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const auto& pool = map.pool_stats();
            const auto& track = map.stats();
            const std::string name = path.substr(path.find_last_of('/') + 1);
            std::printf("%-14s %8zu %7zu %8.1f%% %8.1f%% %7.1f%% %10.2f %8zu %8zu %9.1f %9.1f %9.2f %8zu\n", name.c_str(),
                        original.n_faces(), attempts, 100.0 * stats.moved / std::max<std::size_t>(attempts, 1),
                        100.0 * pool.hits / std::max<std::size_t>(pool.lookups, 1),
                        100.0 * pool.first_element_hits / std::max<std::size_t>(pool.lookups, 1),
                        static_cast<double>(track.walk_faces_visited) / std::max<std::size_t>(track.patch_lifts, 1),
                        pool.alive, pool.peak_alive, pool.peak_bytes / 1048576.0, peak_rss_kib() / 1024.0,
                        1e6 * seconds / std::max<std::size_t>(attempts, 1), pool.tutte_fallbacks);
            std::printf("    lifts %zu (same face %zu, through a patch %zu), patches built %zu, failed %zu, "
                        "evicted %zu; refused: outside kernel %zu, fold-over %zu, inadmissible %zu, patch %zu\n",
                        track.lifts, track.same_face_lifts, track.patch_lifts, pool.built, pool.build_failures,
                        pool.evicted, stats.outside_kernel, stats.fold_over, stats.inadmissible, stats.patch_failed);
        }
    } catch (const std::exception& e) {
        std::cerr << "esr-tracking-bench: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
