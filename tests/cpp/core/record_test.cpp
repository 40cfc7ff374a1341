#include "esr/core/record.h"

#include <gtest/gtest.h>

#include <cmath>

using esr::Record;

TEST(Record, WritesOrderedCompactJson)
{
    Record r = Record::object();
    r.set("b", 1);
    r.set("a", 2.5);
    Record list = Record::list();
    list.push("x\"y");
    list.push(true);
    list.push(Record());
    r.set("list", std::move(list));
    EXPECT_EQ(r.to_json(0), R"({"b":1,"a":2.5,"list":["x\"y",true,null]})");
    ASSERT_NE(r.find("a"), nullptr);
    EXPECT_EQ(r.find("a")->real(), 2.5);
    EXPECT_EQ(r.find("zz"), nullptr);
}

TEST(Record, NonFiniteRealsBecomeNull)
{
    Record r = Record::object();
    r.set("nan", std::nan(""));
    EXPECT_EQ(r.to_json(0), R"({"nan":null})");
}

TEST(Record, EscapesControlCharacters)
{
    EXPECT_EQ(Record(std::string("a\nb\x01")).to_json(0), "\"a\\nb\\u0001\"");
}
