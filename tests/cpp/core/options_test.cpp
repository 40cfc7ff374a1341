#include "esr/core/errors.h"
#include "esr/core/options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

using namespace esr;

TEST(Options, DefaultsAreValid) { EXPECT_NO_THROW(validate(RemeshOptions{})); }

TEST(Options, EveryFieldIsVisitedOnceWithADoc)
{
    std::set<std::string> names;
    int count = 0;
    for_each_option([&](const char* name, auto, const char* doc) {
        names.insert(name);
        EXPECT_GT(std::string(doc).size(), 10u) << name;
        ++count;
    });
    EXPECT_EQ(static_cast<std::size_t>(count), names.size());
    EXPECT_EQ(count, 16);  // a new RemeshOptions field must be added to for_each_option too
}

TEST(Options, ValidateNamesTheBadField)
{
    auto message = [](RemeshOptions o) -> std::string {
        try {
            validate(o);
        } catch (const InvalidInputError& e) {
            return e.what();
        }
        return "";
    };
    RemeshOptions o;
    o.area_steps = 0;
    EXPECT_EQ(message(o), "area_steps must be in [1, 1000], got 0");
    o = RemeshOptions{};
    o.target_vertex_count = -5;
    EXPECT_NE(message(o).find("target_vertex_count"), std::string::npos);
    o = RemeshOptions{};
    o.smoothness_angle_rad = std::nan("");
    EXPECT_NE(message(o).find("smoothness_angle_rad"), std::string::npos);
    o = RemeshOptions{};
    o.curvature_alpha = 1.5;
    EXPECT_NE(message(o).find("curvature_alpha"), std::string::npos);
}
