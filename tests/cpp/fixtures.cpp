#include "fixtures.h"

#include "esr/io/mesh_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

namespace esr::test {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TriangleSoup single_triangle()
{
    return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
}

TriangleSoup equilateral_triangle()
{
    return {{{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2.0, 0}}, {{0, 1, 2}}};
}

TriangleSoup tetrahedron()
{
    return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
}

TriangleSoup cube()
{
    TriangleSoup s;
    for (int i = 0; i < 8; ++i) s.vertices.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    // Each face as a CCW quad seen from outside, split along its first diagonal.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        s.triangles.push_back({q[0], q[1], q[2]});
        s.triangles.push_back({q[0], q[2], q[3]});
    }
    return s;
}

TriangleSoup icosphere(int level)
{
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    TriangleSoup s;
    auto add = [&](double x, double y, double z) {
        const double n = std::sqrt(x * x + y * y + z * z);
        s.vertices.push_back({x / n, y / n, z / n});
        return static_cast<std::int64_t>(s.vertices.size() - 1);
    };
    add(-1, t, 0); add(1, t, 0); add(-1, -t, 0); add(1, -t, 0);
    add(0, -1, t); add(0, 1, t); add(0, -1, -t); add(0, 1, -t);
    add(t, 0, -1); add(t, 0, 1); add(-t, 0, -1); add(-t, 0, 1);
    s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                   {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                   {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> midpoint;
        auto mid = [&](std::int64_t a, std::int64_t b) {
            const auto key = std::minmax(a, b);
            auto it = midpoint.find(key);
            if (it != midpoint.end()) return it->second;
            const auto& p = s.vertices[a];
            const auto& q = s.vertices[b];
            const std::int64_t m = add(p[0] + q[0], p[1] + q[1], p[2] + q[2]);
            midpoint[key] = m;
            return m;
        };
        std::vector<std::array<std::int64_t, 3>> finer;
        for (const auto& f : s.triangles) {
            const auto a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
            finer.push_back({f[0], a, c});
            finer.push_back({f[1], b, a});
            finer.push_back({f[2], c, b});
            finer.push_back({a, b, c});
        }
        s.triangles = std::move(finer);
    }
    return s;
}

TriangleSoup grid(int nx, int ny, double sx, double sy, double z)
{
    TriangleSoup s;
    auto id = [&](int i, int j) { return static_cast<std::int64_t>(j * (nx + 1) + i); };
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) s.vertices.push_back({sx * i / nx, sy * j / ny, z});
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return s;
}

TriangleSoup jittered_grid(int n, double amplitude)
{
    TriangleSoup s = grid(n, n);
    for (std::size_t i = 0; i < s.vertices.size(); ++i) {
        auto& x = s.vertices[i];
        if (x[0] > 0 && x[0] < 1 && x[1] > 0 && x[1] < 1) {
            x[0] += amplitude * std::sin(12.9898 * i);
            x[1] += amplitude * std::cos(78.233 * i);
        }
    }
    return s;
}

TriangleSoup torus(int n, int m, double major_radius, double minor_radius)
{
    TriangleSoup s;
    auto id = [&](int i, int j) { return static_cast<std::int64_t>(((j + m) % m) * n + (i + n) % n); };
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) {
            const double u = 2 * kPi * i / n, v = 2 * kPi * j / m;
            const double r = major_radius + minor_radius * std::cos(v);
            s.vertices.push_back({r * std::cos(u), r * std::sin(u), minor_radius * std::sin(v)});
        }
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) {
            s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return s;
}

TriangleSoup cube_grid(int n)
{
    TriangleSoup s;
    std::map<std::array<int, 3>, std::int64_t> index;  // integer lattice point -> vertex
    auto vertex = [&](std::array<int, 3> g) {
        auto it = index.find(g);
        if (it != index.end()) return it->second;
        const auto id = static_cast<std::int64_t>(s.vertices.size());
        s.vertices.push_back({double(g[0]) / n, double(g[1]) / n, double(g[2]) / n});
        index[g] = id;
        return id;
    };
    // Each side: fixed axis `a` at 0 or n, and two in-plane axes ordered so the normal points out.
    for (int a = 0; a < 3; ++a)
        for (int side = 0; side < 2; ++side) {
            int u = (a + 1) % 3, w = (a + 2) % 3;
            if (side == 0) std::swap(u, w);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    auto at = [&](int di, int dj) {
                        std::array<int, 3> g{};
                        g[a] = side * n;
                        g[u] = i + di;
                        g[w] = j + dj;
                        return vertex(g);
                    };
                    s.triangles.push_back({at(0, 0), at(1, 0), at(1, 1)});
                    s.triangles.push_back({at(0, 0), at(1, 1), at(0, 1)});
                }
        }
    return s;
}

TriangleSoup fan(int valence)
{
    TriangleSoup s;
    s.vertices.push_back({0, 0, 0});
    for (int k = 0; k < valence; ++k)
        s.vertices.push_back({std::cos(2 * kPi * k / valence), std::sin(2 * kPi * k / valence), 0});
    for (int k = 0; k < valence; ++k)
        s.triangles.push_back({0, 1 + k, 1 + (k + 1) % valence});
    return s;
}

TriangleSoup ngon_cylinder(int segments)
{
    TriangleSoup s;
    const int n = segments;
    for (double z : {-1.0, 1.0})
        for (int k = 0; k < n; ++k) s.vertices.push_back({std::cos(2 * kPi * k / n), std::sin(2 * kPi * k / n), z});
    auto bottom = [&](int k) { return static_cast<std::int64_t>(k % n); };
    auto top = [&](int k) { return static_cast<std::int64_t>(n + k % n); };
    for (int k = 0; k < n; ++k) {
        s.triangles.push_back({bottom(k), bottom(k + 1), top(k + 1)});
        s.triangles.push_back({bottom(k), top(k + 1), top(k)});
    }
    // each cap a fan from its first vertex, as an n-gon's loop triangulation is
    for (int k = 1; k + 1 < n; ++k) {
        s.triangles.push_back({bottom(0), bottom(k + 1), bottom(k)});
        s.triangles.push_back({top(0), top(k), top(k + 1)});
    }
    return s;
}

TriMesh mesh_of(const TriangleSoup& soup) { return build_mesh(soup).mesh; }

std::string scratch_dir(const std::string& test_name)
{
    const auto dir = std::filesystem::temp_directory_path() / ("esr_test_" + test_name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

std::string write_text(const std::string& path, const std::string& text)
{
    std::ofstream(path) << text;
    return path;
}

}  // namespace esr::test
