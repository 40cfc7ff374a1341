// esr/core/record.h: a small ordered tree of named values. A report is built once as a Record; the
// CLI prints it as JSON and the Python module turns it into a dict, so both say the same thing.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace esr {

class Record {
public:
    enum class Kind { Null, Integer, Real, Boolean, Text, List, Object };

    Record() = default;
    Record(std::int64_t v) : kind_(Kind::Integer), integer_(v) {}
    Record(std::size_t v) : kind_(Kind::Integer), integer_(static_cast<std::int64_t>(v)) {}
    Record(int v) : kind_(Kind::Integer), integer_(v) {}
    Record(double v) : kind_(Kind::Real), real_(v) {}
    Record(bool v) : kind_(Kind::Boolean), boolean_(v) {}
    Record(std::string v) : kind_(Kind::Text), text_(std::move(v)) {}
    Record(const char* v) : kind_(Kind::Text), text_(v) {}

    static Record list() { Record r; r.kind_ = Kind::List; return r; }
    static Record object() { Record r; r.kind_ = Kind::Object; return r; }

    /// Appends to a list.
    Record& push(Record value);
    /// Adds a field to an object, keeping insertion order.
    Record& set(std::string key, Record value);

    Kind kind() const { return kind_; }
    std::int64_t integer() const { return integer_; }
    double real() const { return real_; }
    bool boolean() const { return boolean_; }
    const std::string& text() const { return text_; }
    const std::vector<Record>& items() const { return items_; }
    const std::vector<std::pair<std::string, Record>>& fields() const { return fields_; }
    /// The field named `key` of an object, or nullptr.
    const Record* find(const std::string& key) const;

    /// JSON text; non-finite reals are written as null (JSON has no NaN).
    std::string to_json(int indent = 2) const;

private:
    void write_json(std::string& out, int indent, int depth) const;

    Kind kind_ = Kind::Null;
    std::int64_t integer_ = 0;
    double real_ = 0.0;
    bool boolean_ = false;
    std::string text_;
    std::vector<Record> items_;
    std::vector<std::pair<std::string, Record>> fields_;
};

}  // namespace esr
