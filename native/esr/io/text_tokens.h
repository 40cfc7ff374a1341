// esr/io/text_tokens.h: the pieces the text readers share (OFF, OBJ, PLY's ASCII body, ASCII
// STL): whitespace-separated tokens of a buffer read at once, and numbers parsed without the
// locale.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>

namespace esr::text {

// What std::isspace says in the C locale, without its call per character (a tenth of parsing) and
// whatever locale the host (Blender) has set.
inline bool is_space(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

inline bool parse_double(std::string_view s, double& out)
{
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (ec == std::errc::result_out_of_range) {
        // overflow becomes +-inf (reported as non-finite later), underflow 0: what strtod says
        out = std::strtod(std::string(s).c_str(), nullptr);
        return true;
    }
    return ec == std::errc() && end == s.data() + s.size();
}

inline bool parse_int(std::string_view s, std::int64_t& out)
{
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size();
}

// Whitespace-separated tokens of a text; `comments` makes '#' start a comment to the end of the
// line (OFF). The whole file is one buffer and tokens are views into it: stream extraction and
// std::stod took about 0.3 s for the feline's 100k faces, a tenth of its remesh.
class Tokens {
public:
    Tokens(std::string_view text, bool comments) : text_(text), comments_(comments) {}

    bool next(std::string_view& tok)
    {
        const std::size_t n = text_.size();
        while (pos_ < n) {
            const char c = text_[pos_];
            if (comments_ && c == '#') {
                while (pos_ < n && text_[pos_] != '\n') ++pos_;
            } else if (is_space(c)) {
                ++pos_;
            } else {
                break;
            }
        }
        if (pos_ >= n) return false;
        const std::size_t begin = pos_;
        while (pos_ < n && !is_space(text_[pos_])) ++pos_;
        tok = text_.substr(begin, pos_ - begin);
        return true;
    }
    /// Skips what is left of the current line (OFF colours and normals).
    void skip_line()
    {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    }

private:
    std::string_view text_;
    bool comments_;
    std::size_t pos_ = 0;
};

}  // namespace esr::text
