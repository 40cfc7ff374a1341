#include "esr/core/stats_fields.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>

using namespace esr;

namespace {

struct Inner {
    std::size_t count = 0;

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        visit("count", &Inner::count);
    }
};

struct Outer {
    std::size_t moves = 0;
    std::int64_t start = 0, end = 0;
    double seconds = 0.0;
    bool stopped = false;
    Inner inner;

    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        visit("moves", &Outer::moves);
        visit("start", &Outer::start, Combine::First);
        visit("end", &Outer::end, Combine::Last);
        visit("seconds", &Outer::seconds);
        visit("stopped", &Outer::stopped);
        visit("inner", &Outer::inner);
    }
};

}  // namespace

TEST(StatsFields, CombineAddsCountsKeepsFirstTakesLastAndSetsFlags)
{
    Outer total, later;
    total.moves = 2, total.start = 10, total.end = 5, total.seconds = 0.5, total.inner.count = 1;
    later.moves = 3, later.start = 20, later.end = 7, later.seconds = 0.25, later.stopped = true, later.inner.count = 4;
    combine(total, later);
    EXPECT_EQ(total.moves, 5u);
    EXPECT_EQ(total.start, 10);
    EXPECT_EQ(total.end, 7);
    EXPECT_EQ(total.seconds, 0.75);
    EXPECT_TRUE(total.stopped);
    EXPECT_EQ(total.inner.count, 5u);
}

TEST(StatsFields, TheRecordHasEveryFieldInOrderAndNestsStructs)
{
    Outer s;
    s.moves = 3, s.start = -1, s.end = 2, s.seconds = 1.5, s.stopped = true, s.inner.count = 9;
    const Record r = stats_record(s);
    ASSERT_EQ(r.fields().size(), 6u);
    EXPECT_EQ(r.fields()[0].first, "moves");
    EXPECT_EQ(r.find("moves")->integer(), 3);
    EXPECT_EQ(r.find("start")->integer(), -1);
    EXPECT_EQ(r.find("end")->integer(), 2);
    EXPECT_EQ(r.find("seconds")->real(), 1.5);
    EXPECT_TRUE(r.find("stopped")->boolean());
    ASSERT_EQ(r.find("inner")->kind(), Record::Kind::Object);
    EXPECT_EQ(r.find("inner")->find("count")->integer(), 9);
}
