// esr/core/stats_fields.h: the counters of a stage, each named once. A stats struct lists its
// fields in a static for_each_field(visit), calling visit(name, member) or visit(name, member,
// Combine::...), the name as the report spells it. combine() (behind the structs' +=) and
// stats_record() (the report) walk that list, so a field added to it reaches both, and a test
// checks that the list covers the struct.
#pragma once

#include "esr/core/record.h"

#include <type_traits>

namespace esr {

/// How a field of two consecutive runs (two lanes, two rounds) combines. Counts add up (Sum)
/// and flags are set if either run set them; First keeps the earlier run's value, Last takes
/// the later one's (the valence energy at a stage's start and end).
enum class Combine { Sum, First, Last };

/// Adds `later` to `total` field by field; fields that are stats structs combine in turn.
template <class Stats>
void combine(Stats& total, const Stats& later)
{
    Stats::for_each_field([&](const char*, auto member, Combine how = Combine::Sum) {
        auto& field = total.*member;
        const auto& value = later.*member;
        using T = std::remove_reference_t<decltype(field)>;
        if constexpr (std::is_class_v<T>) {
            combine(field, value);
        } else if constexpr (std::is_same_v<T, bool>) {
            field = field || value;
        } else {
            if (how == Combine::Sum) field += value;
            if (how == Combine::Last) field = value;
        }
    });
}

template <class Stats>
Record stats_record(const Stats& stats);

/// Sets one field of `record` per field of `stats`, in the order for_each_field lists them.
template <class Stats>
void add_fields(Record& record, const Stats& stats)
{
    Stats::for_each_field([&](const char* name, auto member, Combine = Combine::Sum) {
        const auto& value = stats.*member;
        if constexpr (std::is_class_v<std::remove_reference_t<decltype(value)>>) {
            record.set(name, stats_record(value));
        } else {
            record.set(name, value);
        }
    });
}

/// `stats` as a Record object, one field per listed field.
template <class Stats>
Record stats_record(const Stats& stats)
{
    Record record = Record::object();
    add_fields(record, stats);
    return record;
}

}  // namespace esr
