// The stats structs list every field once (for_each_field), and that list feeds += and the
// report: a field missing from the list fails CoverTheirStructs, one missing from the report
// fails ReachTheReport.
#include "esr/pipeline/remesh.h"
#include "esr/pipeline/remesh_stats.h"
#include "fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using namespace esr;
using namespace esr::test;

namespace {

// The listed fields tile S: between two of them and after the last there is no more room than
// alignment padding, which is shorter than the field after it. A field left out of the list
// leaves a gap at least its own size (unless it hides in the padding between small fields).
template <class S>
void expect_fields_cover(const char* what)
{
    SCOPED_TRACE(what);
    const S s{};
    const char* base = reinterpret_cast<const char*>(&s);
    std::vector<std::pair<std::size_t, std::size_t>> spans;  // offset, size
    std::set<std::string> names;
    S::for_each_field([&](const char* name, auto member, Combine = Combine::Sum) {
        const auto& field = s.*member;
        spans.emplace_back(static_cast<std::size_t>(reinterpret_cast<const char*>(&field) - base), sizeof(field));
        EXPECT_TRUE(names.insert(name).second) << name << " is listed twice";
    });
    std::sort(spans.begin(), spans.end());
    std::size_t end = 0;
    for (const auto& [offset, size] : spans) {
        EXPECT_GE(offset, end) << "fields overlap";
        EXPECT_LT(offset - end, size) << "a field before offset " << offset << " is not listed";
        end = offset + size;
    }
    EXPECT_LT(sizeof(S) - end, alignof(S)) << "a field after offset " << end << " is not listed";
}

// Every listed field of `stats` is in `record` with its value.
template <class S>
void expect_record_holds(const Record& record, const S& stats)
{
    S::for_each_field([&](const char* name, auto member, Combine = Combine::Sum) {
        const Record* field = record.find(name);
        ASSERT_NE(field, nullptr) << name;
        const auto& value = stats.*member;
        using T = std::remove_cv_t<std::remove_reference_t<decltype(value)>>;
        if constexpr (std::is_class_v<T>) expect_record_holds(*field, value);
        else if constexpr (std::is_same_v<T, bool>) EXPECT_EQ(field->boolean(), value) << name;
        else if constexpr (std::is_floating_point_v<T>) EXPECT_EQ(field->real(), value) << name;
        else EXPECT_EQ(field->integer(), static_cast<std::int64_t>(value)) << name;
    });
}

}  // namespace

TEST(RemeshStats, FieldListsCoverTheirStructs)
{
    expect_fields_cover<OpCounts>("OpCounts");
    expect_fields_cover<LocalOpStats>("LocalOpStats");
    expect_fields_cover<MoveStats>("MoveStats");
    expect_fields_cover<VertexCountStats>("VertexCountStats");
    expect_fields_cover<RegularizationStats>("RegularizationStats");
    expect_fields_cover<TrackingStats>("TrackingStats");
    expect_fields_cover<PatchPoolStats>("PatchPoolStats");
    expect_fields_cover<FeatureCounts>("FeatureCounts");
    expect_fields_cover<StageSeconds>("StageSeconds");
}

TEST(RemeshStats, RegularizationRoundsCombineInOrder)
{
    RegularizationStats total, later;
    total.easy_flips = 4, total.energy_before = 300, total.energy_at_queue_end = 120, total.energy_after = 100;
    later.easy_flips = 1, later.energy_before = 110, later.energy_at_queue_end = 95, later.energy_after = 90;
    later.stopped_by_budget = true;
    combine(total, later);
    EXPECT_EQ(total.easy_flips, 5u);
    EXPECT_EQ(total.energy_before, 300);  // the first round's start
    EXPECT_EQ(total.energy_at_queue_end, 95);
    EXPECT_EQ(total.energy_after, 90);  // the last round's end
    EXPECT_TRUE(total.stopped_by_budget);
}

TEST(RemeshStats, EveryCounterReachesTheReport)
{
    RemeshOptions options;
    options.target_vertex_count = 700;
    const RemeshResult result = remesh(mesh_of(icosphere(3)), options);
    const RemeshStats& s = result.stats;
    const Record r = remesh_stats_record(s);
    expect_record_holds(*r.find("stage_seconds"), s.stage_seconds);
    expect_record_holds(*r.find("features"), s.features);
    expect_record_holds(*r.find("vertex_count"), s.vertex_count);
    expect_record_holds(*r.find("regularization"), s.regularization);
    expect_record_holds(*r.find("operations"), s.operations);
    expect_record_holds(*r.find("moves"), s.moves);
    expect_record_holds(*r.find("tracking"), s.tracking);
    expect_record_holds(*r.find("tracking"), s.patches);
    // the two that the hand-written report had left out
    EXPECT_NE(r.find("regularization")->find("energy_at_queue_end"), nullptr);
    EXPECT_NE(r.find("moves")->find("backed_off"), nullptr);
    EXPECT_GT(s.regularization.energy_at_queue_end, 0);
    EXPECT_LE(s.regularization.energy_after, s.regularization.energy_at_queue_end);
}
