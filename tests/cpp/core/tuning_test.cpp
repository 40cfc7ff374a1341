#include "esr/core/errors.h"
#include "esr/core/tuning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

using namespace esr;

TEST(Tuning, DefaultsAreValidAndEveryValueHasItsOwnName)
{
    EXPECT_NO_THROW(validate(Tuning{}));
    std::set<std::string> names;
    int count = 0;
    for_each_tuning([&](const char* name, auto) {
        names.insert(name);
        ++count;
    });
    EXPECT_EQ(static_cast<std::size_t>(count), names.size());
    EXPECT_EQ(count, 52);  // a new Tuning field must be added to for_each_tuning too
}

TEST(Tuning, ValidateNamesTheValueOutOfRange)
{
    auto message = [](Tuning t) -> std::string {
        try {
            validate(t);
        } catch (const InvalidInputError& e) {
            return e.what();
        }
        return "";
    };
    Tuning t;
    t.wedge_angle_deg = 200.0;
    EXPECT_NE(message(t).find("wedge_angle_deg must be in [0, 180], got 200"), std::string::npos) << message(t);
    t = Tuning{};
    t.best_angle_passes = -1;
    EXPECT_NE(message(t).find("best_angle_passes"), std::string::npos);
    t = Tuning{};
    t.density_high_percentile = 1.5;
    EXPECT_NE(message(t).find("density_high_percentile"), std::string::npos);
    t = Tuning{};
    t.patch_max_faces = 0;
    EXPECT_NE(message(t).find("patch_max_faces"), std::string::npos);
    t = Tuning{};
    t.relocation_slabs = 0;
    EXPECT_NE(message(t).find("relocation_slabs must be in [1, 64], got 0"), std::string::npos) << message(t);
    t.relocation_slabs = 65;
    EXPECT_NE(message(t).find("relocation_slabs"), std::string::npos);
    t = Tuning{};
    t.curve_chord_gap = std::nan("");
    EXPECT_NE(message(t).find("curve_chord_gap"), std::string::npos);
}
