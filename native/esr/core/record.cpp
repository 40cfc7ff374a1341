#include "esr/core/record.h"

#include "esr/core/errors.h"

#include <cmath>
#include <cstdio>

namespace esr {

Record& Record::push(Record value)
{
    ESR_CHECK(kind_ == Kind::List, "Record::push on a non-list");
    items_.push_back(std::move(value));
    return items_.back();
}

Record& Record::set(std::string key, Record value)
{
    ESR_CHECK(kind_ == Kind::Object, "Record::set on a non-object");
    fields_.emplace_back(std::move(key), std::move(value));
    return fields_.back().second;
}

const Record* Record::find(const std::string& key) const
{
    for (const auto& [k, v] : fields_)
        if (k == key) return &v;
    return nullptr;
}

namespace {
void write_string(std::string& out, const std::string& s)
{
    out += '"';
    for (unsigned char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
            if (c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += static_cast<char>(c);
            }
        }
    }
    out += '"';
}
}  // namespace

void Record::write_json(std::string& out, int indent, int depth) const
{
    auto newline = [&](int d) {
        if (indent <= 0) return;
        out += '\n';
        out.append(static_cast<std::size_t>(indent * d), ' ');
    };
    switch (kind_) {
    case Kind::Null: out += "null"; break;
    case Kind::Integer: out += std::to_string(integer_); break;
    case Kind::Real: {
        if (!std::isfinite(real_)) {
            out += "null";
            break;
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.10g", real_);
        out += buf;
        break;
    }
    case Kind::Boolean: out += boolean_ ? "true" : "false"; break;
    case Kind::Text: write_string(out, text_); break;
    case Kind::List:
        out += '[';
        for (std::size_t i = 0; i < items_.size(); ++i) {
            if (i) out += indent > 0 ? ", " : ",";
            items_[i].write_json(out, indent, depth + 1);
        }
        out += ']';
        break;
    case Kind::Object:
        out += '{';
        for (std::size_t i = 0; i < fields_.size(); ++i) {
            if (i) out += ',';
            newline(depth + 1);
            write_string(out, fields_[i].first);
            out += indent > 0 ? ": " : ":";
            fields_[i].second.write_json(out, indent, depth + 1);
        }
        if (!fields_.empty()) newline(depth);
        out += '}';
        break;
    }
}

std::string Record::to_json(int indent) const
{
    std::string out;
    write_json(out, indent, 0);
    return out;
}

}  // namespace esr
