#include "esr/io/mesh_formats.h"

#include "esr/io/text_tokens.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <string_view>

namespace esr {
namespace {

using text::is_space;
using text::parse_double;
using text::parse_int;
using text::Tokens;

constexpr std::int64_t kMaxElements = std::int64_t(1) << 31;  // vertices or faces in one file
constexpr std::int64_t kMaxCorners = 100000;                  // of one polygon

bool fail(std::string& error, std::string message)
{
    error = std::move(message);
    return false;
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool ply_type(std::string_view name, PlyType& type)
{
    static const std::pair<const char*, PlyType> names[] = {
        {"char", PlyType::Int8},     {"int8", PlyType::Int8},      {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},    {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},  {"int", PlyType::Int32},
        {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},    {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const auto& [n, t] : names)
        if (name == n) {
            type = t;
            return true;
        }
    return false;
}

std::size_t ply_size(PlyType t)
{
    switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
    }
    return 1;
}

struct PlyProperty {
    std::string name;
    bool list = false;
    PlyType count_type = PlyType::UInt8;  // lists only
    PlyType type = PlyType::Float32;      // the value, or each item of a list
};

struct PlyElement {
    std::string name;
    std::int64_t count = 0;
    std::vector<PlyProperty> properties;
};

// Reads the values of an element's items, ASCII or binary, from the body of the file.
class PlyBody {
public:
    enum class Format { Ascii, LittleEndian, BigEndian };
    PlyBody(std::string_view body, Format format) : body_(body), format_(format), tokens_(body, false) {}

    /// The next scalar of type t; false at the end of the file or on an unreadable value.
    bool read(PlyType t, double& value)
    {
        if (format_ == Format::Ascii) {
            std::string_view tok;
            return tokens_.next(tok) && parse_double(tok, value);
        }
        const std::size_t n = ply_size(t);
        if (pos_ + n > body_.size()) return false;
        unsigned char b[8];
        std::memcpy(b, body_.data() + pos_, n);
        pos_ += n;
        static const bool little_host = [] {
            const std::uint16_t one = 1;
            unsigned char first;
            std::memcpy(&first, &one, 1);
            return first == 1;
        }();
        if ((format_ == Format::LittleEndian) != little_host) std::reverse(b, b + n);
        switch (t) {
        case PlyType::Int8: value = static_cast<std::int8_t>(b[0]); break;
        case PlyType::UInt8: value = b[0]; break;
        case PlyType::Int16: value = load<std::int16_t>(b); break;
        case PlyType::UInt16: value = load<std::uint16_t>(b); break;
        case PlyType::Int32: value = load<std::int32_t>(b); break;
        case PlyType::UInt32: value = load<std::uint32_t>(b); break;
        case PlyType::Float32: value = load<float>(b); break;
        case PlyType::Float64: value = load<double>(b); break;
        }
        return true;
    }

private:
    template <class T>
    static double load(const unsigned char* b)
    {
        T x;
        std::memcpy(&x, b, sizeof x);
        return static_cast<double>(x);
    }

    std::string_view body_;
    Format format_;
    Tokens tokens_;
    std::size_t pos_ = 0;
};

}  // namespace

void add_polygon(FileMesh& out, const std::vector<std::int64_t>& polygon, std::int64_t face)
{
    if (polygon.size() > 3) ++out.polygons_triangulated;
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        out.soup.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
        out.source_face_of.push_back(face);
    }
}

bool read_off(const std::string& bytes, FileMesh& out, std::string& error)
{
    Tokens tokens(bytes, true);
    std::string_view tok;
    if (!tokens.next(tok)) return fail(error, "the file is empty");
    std::int64_t nv = 0, nf = 0, ne = 0;
    std::string_view counts[3];
    if (tok == "OFF") {
        if (!tokens.next(counts[0])) return fail(error, "no vertex count after OFF");
    } else if (tok.size() > 3 && tok.substr(0, 3) == "OFF" && std::isdigit(static_cast<unsigned char>(tok[3]))) {
        counts[0] = tok.substr(3);  // "OFF8 12 0" written without a space
    } else if (tok.find("OFF") != std::string_view::npos) {
        return fail(error, "OFF variant '" + std::string(tok) + "' is not supported (only plain ASCII OFF)");
    } else {
        counts[0] = tok;  // header line omitted, as some writers do
    }
    if (!tokens.next(counts[1]) || !tokens.next(counts[2]) || !parse_int(counts[0], nv) || !parse_int(counts[1], nf) ||
        !parse_int(counts[2], ne) || nv < 0 || nf < 0)
        return fail(error, "the OFF header must give vertex, face and edge counts");
    if (nv >= kMaxElements || nf >= kMaxElements)
        return fail(error, "the OFF header asks for more than 2^31 vertices or faces");
    // every vertex and face takes a few characters at least: a header that asks for far more
    // than the file can hold is refused before anything is allocated for it (a truncated file
    // is found below, where it ends)
    if (nv + nf > static_cast<std::int64_t>(bytes.size()))
        return fail(error, "the OFF header asks for " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                               " faces, more than the file holds");

    out.soup.vertices.resize(static_cast<std::size_t>(nv));
    for (std::int64_t i = 0; i < nv; ++i) {
        for (int k = 0; k < 3; ++k) {
            if (!tokens.next(tok)) return fail(error, "the file ends inside vertex " + std::to_string(i));
            if (!parse_double(tok, out.soup.vertices[i][k]))
                return fail(error,
                            "vertex " + std::to_string(i) + " has an unreadable coordinate '" + std::string(tok) + "'");
        }
        tokens.skip_line();
    }
    out.soup.triangles.reserve(static_cast<std::size_t>(nf));
    out.source_face_of.reserve(static_cast<std::size_t>(nf));
    std::vector<std::int64_t> polygon;
    for (std::int64_t f = 0; f < nf; ++f) {
        std::int64_t corners = 0;
        if (!tokens.next(tok)) return fail(error, "the file ends before face " + std::to_string(f));
        if (!parse_int(tok, corners) || corners < 3 || corners > kMaxCorners)
            return fail(error, "face " + std::to_string(f) + " has a bad corner count '" + std::string(tok) + "'");
        polygon.resize(static_cast<std::size_t>(corners));
        for (auto& idx : polygon) {
            if (!tokens.next(tok)) return fail(error, "the file ends inside face " + std::to_string(f));
            if (!parse_int(tok, idx))
                return fail(error, "face " + std::to_string(f) + " has an unreadable index '" + std::string(tok) + "'");
        }
        tokens.skip_line();  // optional face colour
        add_polygon(out, polygon, f);
    }
    return true;
}

bool read_obj(const std::string& bytes, FileMesh& out, std::string& error)
{
    const std::string_view text(bytes);
    std::vector<std::int64_t> polygon;
    std::int64_t faces = 0;
    std::string joined;  // a statement continued over lines ending in '\'
    std::size_t pos = 0, line_number = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        ++line_number;
        while (!line.empty() && is_space(line.back())) line.remove_suffix(1);  // "\r" too
        if (!line.empty() && line.back() == '\\') {
            joined.append(line.substr(0, line.size() - 1)).push_back(' ');
            continue;
        }
        if (!joined.empty()) {
            joined.append(line);
            line = joined;
        }
        const std::size_t hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
        Tokens tokens(line, false);
        std::string_view keyword, tok;
        const bool statement = tokens.next(keyword);
        auto where = [&] { return "line " + std::to_string(line_number); };
        if (statement && keyword == "v") {
            if (static_cast<std::int64_t>(out.soup.vertices.size()) >= kMaxElements)
                return fail(error, "more than 2^31 vertices");
            std::array<double, 3> p{};
            for (int k = 0; k < 3; ++k) {
                if (!tokens.next(tok))
                    return fail(error, where() + ": vertex " + std::to_string(out.soup.vertices.size()) +
                                           " has fewer than three coordinates");
                if (!parse_double(tok, p[k]))
                    return fail(error, where() + ": vertex " + std::to_string(out.soup.vertices.size()) +
                                           " has an unreadable coordinate '" + std::string(tok) + "'");
            }
            out.soup.vertices.push_back(p);  // a w or a colour after them is ignored
        } else if (statement && keyword == "f") {
            polygon.clear();
            while (tokens.next(tok)) {
                std::int64_t index = 0;
                const std::string_view first = tok.substr(0, tok.find('/'));  // v of v/vt/vn
                if (!parse_int(first, index) || index == 0)
                    return fail(error, where() + ": face " + std::to_string(faces) + " has an unreadable corner '" +
                                           std::string(tok) + "' (OBJ indices start at 1)");
                // negative indices count back from the last vertex read so far
                polygon.push_back(index > 0 ? index - 1 : static_cast<std::int64_t>(out.soup.vertices.size()) + index);
                if (static_cast<std::int64_t>(polygon.size()) > kMaxCorners)
                    return fail(error, where() + ": face " + std::to_string(faces) + " has too many corners");
            }
            if (polygon.size() < 3)
                return fail(error, where() + ": face " + std::to_string(faces) + " has only " +
                                       std::to_string(polygon.size()) + " corners");
            if (faces >= kMaxElements) return fail(error, "more than 2^31 faces");
            add_polygon(out, polygon, faces++);
        }
        // vt, vn, g, o, s, usemtl, mtllib, l, p and the rest say nothing about the surface
        joined.clear();
    }
    return true;
}

namespace {

/// A PLY header: the body's format, its elements in file order, and where the body starts.
struct PlyHeader {
    PlyBody::Format format = PlyBody::Format::Ascii;
    std::vector<PlyElement> elements;
    std::size_t body_start = 0;
};

/// The index of the first property of `e` named one of `names`, or -1.
int ply_property(const PlyElement& e, std::initializer_list<const char*> names)
{
    for (std::size_t i = 0; i < e.properties.size(); ++i)
        for (const char* n : names)
            if (e.properties[i].name == n) return static_cast<int>(i);
    return -1;
}

/// Reads the header (the lines up to "end_header") into `header`.
bool read_ply_header(const std::string& bytes, PlyHeader& header, std::string& error)
{
    std::size_t pos = 0;
    auto next_line = [&](std::string_view& line) {
        if (pos >= bytes.size()) return false;
        std::size_t end = bytes.find('\n', pos);
        if (end == std::string::npos) end = bytes.size();
        line = std::string_view(bytes).substr(pos, end - pos);
        pos = end + 1;
        while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
        return true;
    };
    std::string_view line;
    if (!next_line(line) || line != "ply") return fail(error, "not a PLY file (the first line is not 'ply')");
    bool have_format = false, ended = false;
    std::vector<PlyElement>& elements = header.elements;
    for (std::size_t n = 0; !ended && next_line(line) && n < 100000; ++n) {
        Tokens tokens(line, false);
        std::string_view word, a, b, c, d;
        if (!tokens.next(word) || word == "comment" || word == "obj_info") continue;
        if (word == "end_header") {
            ended = true;
        } else if (word == "format") {
            tokens.next(a);
            if (a == "ascii") header.format = PlyBody::Format::Ascii;
            else if (a == "binary_little_endian") header.format = PlyBody::Format::LittleEndian;
            else if (a == "binary_big_endian") header.format = PlyBody::Format::BigEndian;
            else return fail(error, "unsupported PLY format '" + std::string(a) + "'");
            have_format = true;
        } else if (word == "element") {
            PlyElement e;
            if (!tokens.next(a) || !tokens.next(b) || !parse_int(b, e.count) || e.count < 0)
                return fail(error, "bad PLY element line '" + std::string(line) + "'");
            if (e.count >= kMaxElements) return fail(error, "PLY element '" + std::string(a) + "' has 2^31 items or more");
            e.name = std::string(a);
            elements.push_back(std::move(e));
        } else if (word == "property") {
            if (elements.empty()) return fail(error, "a PLY property before any element");
            PlyProperty p;
            if (!tokens.next(a)) return fail(error, "bad PLY property line '" + std::string(line) + "'");
            if (a == "list") {
                p.list = true;
                if (!tokens.next(b) || !tokens.next(c) || !tokens.next(d) || !ply_type(b, p.count_type) ||
                    !ply_type(c, p.type))
                    return fail(error, "bad PLY list property '" + std::string(line) + "'");
                p.name = std::string(d);
            } else {
                if (!tokens.next(b) || !ply_type(a, p.type))
                    return fail(error, "bad PLY property '" + std::string(line) + "'");
                p.name = std::string(b);
            }
            elements.back().properties.push_back(std::move(p));
        } else {
            return fail(error, "unknown PLY header line '" + std::string(line) + "'");
        }
    }
    if (!ended) return fail(error, "the PLY header has no end_header");
    if (!have_format) return fail(error, "the PLY header gives no format");
    header.body_start = std::min(pos, bytes.size());
    return true;
}

/// Checks that the header describes a surface (a vertex element with x, y, z and a face element
/// with a vertex index list) and asks for no more than the file holds.
bool check_ply_header(const PlyHeader& header, std::size_t body_bytes, std::string& error)
{
    bool have_vertices = false, have_faces = false;
    for (const PlyElement& e : header.elements) {
        if (e.name == "vertex") {
            have_vertices = true;
            for (const char* axis : {"x", "y", "z"})
                if (ply_property(e, {axis}) < 0 || e.properties[ply_property(e, {axis})].list)
                    return fail(error, std::string("the PLY vertex element has no property ") + axis);
        } else if (e.name == "face") {
            have_faces = true;
            const int i = ply_property(e, {"vertex_indices", "vertex_index"});
            if (i < 0 || !e.properties[i].list)
                return fail(error, "the PLY face element has no vertex_indices list");
        }
    }
    if (!have_vertices) return fail(error, "the PLY file has no vertex element");
    if (!have_faces) return fail(error, "the PLY file has no face element");

    // Every item takes at least 2 characters per property in ASCII (a digit and a separator),
    // its properties' sizes in binary: a header that asks for more than the file holds is
    // refused before anything is allocated for it.
    double least = 0.0;
    for (const PlyElement& e : header.elements) {
        double item = 0.0;
        for (const PlyProperty& p : e.properties)
            item += header.format == PlyBody::Format::Ascii ? 2.0
                                                             : static_cast<double>(ply_size(p.list ? p.count_type : p.type));
        least += item * static_cast<double>(e.count);
    }
    if (least > static_cast<double>(body_bytes))
        return fail(error, "the PLY header asks for more elements than the file holds");
    return true;
}

/// Reads the body, element by element in header order: the vertices' x, y, z and the faces'
/// index lists; every other property is read past.
bool read_ply_body(std::string_view bytes, const PlyHeader& header, FileMesh& out, std::string& error)
{
    PlyBody body(bytes, header.format);
    std::vector<std::int64_t> polygon;
    for (const PlyElement& e : header.elements) {
        const int x = ply_property(e, {"x"}), y = ply_property(e, {"y"}), z = ply_property(e, {"z"});
        const int corners = e.name == "face" ? ply_property(e, {"vertex_indices", "vertex_index"}) : -1;
        const bool vertices = e.name == "vertex";
        if (vertices) out.soup.vertices.resize(static_cast<std::size_t>(e.count));
        for (std::int64_t item = 0; item < e.count; ++item) {
            const std::string what = e.name + " " + std::to_string(item);
            for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
                const PlyProperty& p = e.properties[k];
                double value = 0.0;
                if (!p.list) {
                    if (!body.read(p.type, value)) return fail(error, "the file ends inside or has a bad value in " + what);
                    if (vertices && (k == x || k == y || k == z))
                        out.soup.vertices[item][k == x ? 0 : (k == y ? 1 : 2)] = value;
                    continue;
                }
                double count = 0.0;
                if (!body.read(p.count_type, count)) return fail(error, "the file ends inside or has a bad value in " + what);
                if (!(count >= 0.0 && count <= static_cast<double>(kMaxCorners)) || count != std::floor(count))
                    return fail(error, what + " has a bad list length");
                if (k == corners) polygon.clear();
                for (std::int64_t j = 0; j < static_cast<std::int64_t>(count); ++j) {
                    if (!body.read(p.type, value)) return fail(error, "the file ends inside or has a bad value in " + what);
                    if (k != corners) continue;
                    if (value != std::floor(value) || !(std::abs(value) < 9e18))
                        return fail(error, what + " has a non-integer vertex index");
                    polygon.push_back(static_cast<std::int64_t>(value));
                }
                if (k == corners) {
                    if (polygon.size() < 3)
                        return fail(error, what + " has only " + std::to_string(polygon.size()) + " corners");
                    add_polygon(out, polygon, item);
                }
            }
        }
    }
    return true;
}

}  // namespace

bool read_ply(const std::string& bytes, FileMesh& out, std::string& error)
{
    PlyHeader header;
    if (!read_ply_header(bytes, header, error)) return false;
    if (!check_ply_header(header, bytes.size() - header.body_start, error)) return false;
    return read_ply_body(std::string_view(bytes).substr(header.body_start), header, out, error);
}

namespace {

// Appends the shortest text that reads back to `value` exactly.
template <class T>
void append_number(std::string& text, T value)
{
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, value);
    text.append(buf, r.ptr);
}

// The live vertices' positions in handle order and each vertex's position among them.
std::vector<int> live_index(const TriMesh& mesh, std::size_t& n_vertices, std::size_t& n_faces)
{
    std::vector<int> index(mesh.n_vertices(), -1);
    n_vertices = n_faces = 0;
    for (auto v : mesh.vertices()) index[v.idx()] = static_cast<int>(n_vertices++);
    for (auto f : mesh.faces()) {
        (void)f;
        ++n_faces;
    }
    return index;
}

// "x y z\n" per live vertex, after `prefix`; then per face `face_prefix` and its corners
// (+ `base`: 1 for OBJ).
void append_body(std::string& text, const TriMesh& mesh, const std::vector<int>& index, const char* prefix,
                 const char* face_prefix, int base)
{
    for (auto v : mesh.vertices()) {
        const Vec3& p = mesh.point(v);
        text += prefix;
        for (int k = 0; k < 3; ++k) {
            append_number(text, p[k]);
            text += k < 2 ? ' ' : '\n';
        }
    }
    for (auto f : mesh.faces()) {
        text += face_prefix;
        for (auto v : mesh.fv_range(f)) {
            text += ' ';
            append_number(text, index[v.idx()] + base);
        }
        text += '\n';
    }
}

// A header naming the vertex and face counts: before, nv, between, nf, after.
std::string counts_header(const char* before, std::size_t nv, const char* between, std::size_t nf, const char* after)
{
    std::string text = before;
    append_number(text, nv);
    text += between;
    append_number(text, nf);
    text += after;
    return text;
}

}  // namespace

std::string off_text(const TriMesh& mesh)
{
    std::size_t nv, nf;
    const std::vector<int> index = live_index(mesh, nv, nf);
    std::string text = counts_header("OFF\n", nv, " ", nf, " 0\n");
    append_body(text, mesh, index, "", "3", 0);
    return text;
}

std::string obj_text(const TriMesh& mesh)
{
    std::size_t nv, nf;
    const std::vector<int> index = live_index(mesh, nv, nf);
    std::string text = counts_header("# written by esr-remesh: ", nv, " vertices, ", nf, " triangles\n");
    append_body(text, mesh, index, "v ", "f", 1);
    return text;
}

std::string ply_text(const TriMesh& mesh)
{
    std::size_t nv, nf;
    const std::vector<int> index = live_index(mesh, nv, nf);
    std::string text = counts_header("ply\nformat ascii 1.0\ncomment written by esr-remesh\nelement vertex ", nv,
                                     "\nproperty double x\nproperty double y\nproperty double z\nelement face ", nf,
                                     "\nproperty list uchar int vertex_indices\nend_header\n");
    append_body(text, mesh, index, "", "3", 0);
    return text;
}

}  // namespace esr
