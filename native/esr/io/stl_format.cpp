#include "esr/io/stl_format.h"

#include "esr/core/errors.h"
#include "esr/core/problem_list.h"
#include "esr/io/text_tokens.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <string_view>
#include <vector>

namespace esr {
namespace {

constexpr std::size_t kHeaderBytes = 80;     // binary STL: free text, then the facet count
constexpr std::size_t kFacetBytes = 50;      // normal, three corners (12 float32), 2 spare bytes

using Position = std::array<double, 3>;

bool little_endian_host()
{
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

template <class T>
T load_little_endian(const char* bytes)
{
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes, sizeof(T));
    if (!little_endian_host()) std::reverse(b, b + sizeof(T));
    T value;
    std::memcpy(&value, b, sizeof(T));
    return value;
}

template <class T>
void store_little_endian(std::string& out, T value)
{
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (!little_endian_host()) std::reverse(b, b + sizeof(T));
    out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

std::string describe(const Position& p)
{
    std::ostringstream s;
    s.precision(9);
    s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
    return s.str();
}

bool fail(std::string& error, std::string message)
{
    error = std::move(message);
    return false;
}

// The corners of every facet, three per facet, as the file gives them.
bool binary_corners(const std::string& bytes, std::size_t facets, std::vector<Position>& corners)
{
    corners.resize(3 * facets);
    for (std::size_t f = 0; f < facets; ++f) {
        const char* facet = bytes.data() + kHeaderBytes + 4 + kFacetBytes * f;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k)
                corners[3 * f + c][k] = load_little_endian<float>(facet + 12 * (c + 1) + 4 * k);
    }
    return true;
}

bool ascii_corners(const std::string& bytes, std::vector<Position>& corners, std::string& error)
{
    text::Tokens tokens(bytes, false);
    std::string_view tok;
    std::size_t facet = 0;
    auto expect = [&](const char* word) { return tokens.next(tok) && tok == word; };
    auto where = [&] { return "facet " + std::to_string(facet); };
    while (tokens.next(tok)) {
        if (tok == "solid" || tok == "endsolid") {  // the solid's name runs to the end of the line
            tokens.skip_line();
            continue;
        }
        if (tok != "facet")
            return fail(error, "expected 'facet' or 'endsolid' before " + where() + ", found '" + std::string(tok) + "'");
        std::string_view n[3];
        if (!expect("normal") || !tokens.next(n[0]) || !tokens.next(n[1]) || !tokens.next(n[2]))
            return fail(error, where() + " has no 'normal nx ny nz'");
        if (!expect("outer") || !tokens.next(tok) || tok != "loop")
            return fail(error, where() + " has no 'outer loop'");
        int count = 0;
        while (tokens.next(tok) && tok == "vertex") {
            Position p{};
            for (int k = 0; k < 3; ++k) {
                if (!tokens.next(tok) || !text::parse_double(tok, p[k]))
                    return fail(error, where() + " has an unreadable vertex coordinate '" + std::string(tok) + "'");
            }
            if (++count <= 3) corners.push_back(p);
        }
        if (count != 3)
            return fail(error, where() + " has " + std::to_string(count) + " vertices (STL facets are triangles)");
        if (tok != "endloop" || !expect("endfacet")) return fail(error, where() + " does not end with 'endloop endfacet'");
        ++facet;
    }
    return true;
}

}  // namespace

bool read_stl(const std::string& bytes, FileMesh& out, std::string& error)
{
    // binary when the size agrees with the header's facet count (a binary header may itself
    // start with "solid"), else ASCII
    std::vector<Position> corners;
    const std::size_t first = bytes.find_first_not_of(" \t\r\n");
    const bool ascii_start = first != std::string::npos && bytes.compare(first, 5, "solid") == 0;
    if (bytes.size() >= kHeaderBytes + 4 &&
        bytes.size() == kHeaderBytes + 4 + kFacetBytes * load_little_endian<std::uint32_t>(bytes.data() + kHeaderBytes)) {
        binary_corners(bytes, load_little_endian<std::uint32_t>(bytes.data() + kHeaderBytes), corners);
    } else if (ascii_start) {
        if (!ascii_corners(bytes, corners, error)) return false;
    } else if (bytes.size() >= kHeaderBytes + 4) {
        const std::uint32_t facets = load_little_endian<std::uint32_t>(bytes.data() + kHeaderBytes);
        return fail(error, "not an STL file: it does not start with 'solid' (ASCII), and its binary header says " +
                               std::to_string(facets) + " facets, which take " +
                               std::to_string(kHeaderBytes + 4 + kFacetBytes * std::uint64_t(facets)) +
                               " bytes, but the file has " + std::to_string(bytes.size()));
    } else {
        return fail(error, "not an STL file: shorter than a binary STL header and not starting with 'solid'");
    }

    // coordinates: every corner finite, so that positions can be ordered
    const std::size_t n = corners.size();
    for (std::size_t c = 0; c < n; ++c)
        for (double x : corners[c])
            if (!std::isfinite(x))
                return fail(error, "facet " + std::to_string(c / 3) + " has a non-finite coordinate " + describe(corners[c]));

    // merge corners at equal positions; vertices are numbered in the order they first appear
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return corners[a] < corners[b] || (corners[a] == corners[b] && a < b);
    });
    std::vector<std::size_t> first_at(n);  // the first corner at the same position
    for (std::size_t i = 0; i < n; ++i)
        first_at[order[i]] = i > 0 && corners[order[i]] == corners[order[i - 1]] ? first_at[order[i - 1]] : order[i];
    std::vector<std::int64_t> vertex_of(n, -1);
    for (std::size_t c = 0; c < n; ++c) {
        const std::size_t f = first_at[c];
        if (vertex_of[f] < 0) {
            vertex_of[f] = static_cast<std::int64_t>(out.soup.vertices.size());
            out.soup.vertices.push_back(corners[f]);
        }
        vertex_of[c] = vertex_of[f];
    }

    // degenerate facets: refused, as a repeated index is in the other formats
    ProblemList degenerate("facets are degenerate (two corners at one position; OFF, OBJ and PLY refuse such faces "
                           "too, and dropping them could open a hole)");
    for (std::size_t f = 0; 3 * f < n; ++f) {
        const std::int64_t* v = &vertex_of[3 * f];
        for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3;
            if (v[a] != v[b]) continue;
            degenerate.add("facet " + std::to_string(f) + " has corners " + std::to_string(std::min(a, b)) + " and " +
                           std::to_string(std::max(a, b)) + " at " + describe(corners[3 * f + a]));
            break;
        }
    }
    if (degenerate.count() > 0)
        return fail(error, degenerate.message() + ". Remove them first, e.g. with Blender's Merge by Distance");
    out.soup.triangles.reserve(n / 3);
    out.source_face_of.reserve(n / 3);
    for (std::size_t f = 0; 3 * f < n; ++f) {
        out.soup.triangles.push_back({vertex_of[3 * f], vertex_of[3 * f + 1], vertex_of[3 * f + 2]});
        out.source_face_of.push_back(static_cast<std::int64_t>(f));
    }
    return true;
}

std::string stl_bytes(const TriMesh& mesh)
{
    // float32 positions, refused where float32 cannot hold them
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    std::vector<std::array<float, 3>> stored(mesh.n_vertices());
    std::vector<int> live;
    ProblemList beyond("vertices have a coordinate beyond float32's range (3.4e38), which STL stores");
    for (auto v : mesh.vertices()) {
        const Vec3& p = mesh.point(v);
        if (!(std::abs(p[0]) <= kFloatMax && std::abs(p[1]) <= kFloatMax && std::abs(p[2]) <= kFloatMax)) {
            beyond.add("vertex " + std::to_string(v.idx()) + " at " + describe({p[0], p[1], p[2]}));
            continue;
        }
        stored[v.idx()] = {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
        live.push_back(v.idx());
    }
    if (beyond.count() > 0) throw InvalidInputError(beyond.message() + "; write OFF, OBJ or PLY, which keep doubles");

    // distinct vertices at one float32 position would be one vertex to any reader
    std::sort(live.begin(), live.end(),
              [&](int a, int b) { return stored[a] < stored[b] || (stored[a] == stored[b] && a < b); });
    ProblemList shared("pairs of distinct vertices share one float32 position");
    for (std::size_t i = 1; i < live.size(); ++i)
        if (stored[live[i]] == stored[live[i - 1]]) {
            const auto& p = stored[live[i]];
            shared.add("vertices " + std::to_string(live[i - 1]) + " and " + std::to_string(live[i]) + " at " +
                       describe({p[0], p[1], p[2]}));
        }
    if (shared.count() > 0)
        throw InvalidInputError(shared.message() +
                                ". STL stores positions, not vertices: any reader would merge them, and the surface "
                                "would no longer be manifold; write OFF, OBJ or PLY, which keep them apart");

    std::size_t face_count = 0;
    for (auto f : mesh.faces()) {
        (void)f;
        ++face_count;
    }
    std::string out = "binary STL written by esr-remesh";
    out.resize(kHeaderBytes, ' ');
    out.reserve(kHeaderBytes + 4 + kFacetBytes * face_count);
    store_little_endian(out, static_cast<std::uint32_t>(face_count));
    for (auto f : mesh.faces()) {
        std::array<Vec3, 3> x;
        std::array<int, 3> ids{};
        int k = 0;
        for (auto v : mesh.fv_range(f)) {
            ids[k] = v.idx();
            const auto& s = stored[v.idx()];
            x[k++] = Vec3(s[0], s[1], s[2]);
        }
        Vec3 normal = (x[1] - x[0]) % (x[2] - x[0]);
        const double length = normal.norm();
        normal = length > 0.0 ? normal / length : Vec3(0.0, 0.0, 0.0);
        for (int c = 0; c < 3; ++c) store_little_endian(out, static_cast<float>(normal[c]));
        for (int id : ids)
            for (int c = 0; c < 3; ++c) store_little_endian(out, stored[id][c]);
        store_little_endian(out, std::uint16_t(0));  // the attribute byte count, unused
    }
    return out;
}

}  // namespace esr
