#include "esr/core/errors.h"
#include "esr/core/options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <utility>

using namespace esr;

namespace {

std::string validation_message(const RemeshOptions& o)
{
    try {
        validate(o);
    } catch (const InvalidInputError& e) {
        return e.what();
    }
    return "";
}

// The value just outside [min, max] below min (above max when `above`), or false when the
// type cannot hold one.
template <class T>
bool just_outside(T bound, bool above, T& out)
{
    if constexpr (std::is_floating_point_v<T>) {
        out = std::nextafter(bound, above ? std::numeric_limits<T>::infinity() : -std::numeric_limits<T>::infinity());
        return true;
    } else {
        if (above ? bound == std::numeric_limits<T>::max() : bound == std::numeric_limits<T>::lowest()) return false;
        out = above ? bound + 1 : bound - 1;
        return true;
    }
}

// The number of fields of an aggregate: the most values it can be brace-initialized from (each
// AnyField converts to whatever type the field has).
struct AnyField {
    template <class T>
    operator T() const;
};

template <class T, class Indices, class = void>
struct BracesWith : std::false_type {};

template <class T, std::size_t... I>
struct BracesWith<T, std::index_sequence<I...>, std::void_t<decltype(T{(static_cast<void>(I), AnyField{})...})>>
    : std::true_type {};

template <class T, std::size_t N = 0>
constexpr std::size_t field_count()
{
    if constexpr (BracesWith<T, std::make_index_sequence<N + 1>>::value) return field_count<T, N + 1>();
    else return N;
}

}  // namespace

TEST(Options, DefaultsAreValid) { EXPECT_NO_THROW(validate(RemeshOptions{})); }

TEST(Options, EveryFieldIsDefinedOnceWithNamesAndText)
{
    std::set<std::string> names, keywords, labels;
    int count = 0;
    for_each_option([&](const auto& spec) {
        names.insert(spec.name);
        keywords.insert(spec.keyword);
        labels.insert(spec.label);
        EXPECT_GT(std::string(spec.description).size(), 20u) << spec.name;
        EXPECT_FALSE(std::string(spec.label).empty()) << spec.name;
        ++count;
    });
    EXPECT_EQ(static_cast<std::size_t>(count), names.size());
    EXPECT_EQ(names.size(), keywords.size());
    EXPECT_EQ(names.size(), labels.size());
    // A field without a definition in for_each_option would be neither validated nor
    // reachable from Python, Blender or the CLI.
    EXPECT_EQ(static_cast<std::size_t>(count), field_count<RemeshOptions>());
}

TEST(Options, EveryDefaultLiesInItsRangeAndTheSliderInsideIt)
{
    const RemeshOptions defaults;
    for_each_option([&](const auto& spec) {
        EXPECT_TRUE(spec.accepts(defaults.*spec.member)) << spec.name;
        EXPECT_LE(spec.min, spec.soft_min) << spec.name;
        EXPECT_LT(spec.soft_min, spec.soft_max) << spec.name;
        EXPECT_LE(spec.soft_max, spec.max) << spec.name;
    });
}

TEST(Options, ValidateAcceptsEachEndOfTheRangeAndRejectsBeyondNamingTheField)
{
    int checked_ends = 0;
    for_each_option([&](const auto& spec) {
        using T = std::remove_reference_t<decltype(RemeshOptions{}.*spec.member)>;
        if constexpr (!std::is_same_v<T, bool>) {
            for (const bool above : {false, true}) {
                RemeshOptions o;
                o.*spec.member = above ? spec.max : spec.min;
                EXPECT_NO_THROW(validate(o)) << spec.name << (above ? " at max" : " at min");
                T beyond{};
                if (!just_outside(above ? spec.max : spec.min, above, beyond)) continue;
                o.*spec.member = beyond;
                const std::string message = validation_message(o);
                EXPECT_EQ(message.rfind(std::string(spec.name) + " must be ", 0), 0u) << message;
                ++checked_ends;
            }
        }
    });
    EXPECT_GT(checked_ends, 20);  // the loop did check (every numeric field but the seed)
}

TEST(Options, ValidateNamesTheBadFieldAndItsRange)
{
    RemeshOptions o;
    o.area_steps = 0;
    EXPECT_EQ(validation_message(o), "area_steps must be in [1, 1000], got 0");
    o = RemeshOptions{};
    o.target_vertex_count = -5;
    EXPECT_EQ(validation_message(o), "target_vertex_count must be >= 0, got -5");
    o = RemeshOptions{};
    o.smoothness_angle_rad = std::nan("");
    EXPECT_NE(validation_message(o).find("smoothness_angle_rad"), std::string::npos);
    o = RemeshOptions{};
    o.curvature_alpha = 1.5;
    EXPECT_NE(validation_message(o).find("curvature_alpha"), std::string::npos);
}

TEST(Options, AnglesAreRadiansAndTheirMessagesSayDegreesToo)
{
    for_each_option([&](const auto& spec) {
        const std::string name = spec.name;
        const bool named_radians = name.size() > 4 && name.compare(name.size() - 4, 4, "_rad") == 0;
        EXPECT_EQ(spec.unit == OptionUnit::Angle, named_radians) << name;
    });
    RemeshOptions o;
    o.feature_angle_rad = 60.0;  // degrees passed where radians belong
    EXPECT_EQ(validation_message(o),
              "feature_angle_rad must be in [0.0174533, 3.14159] radians (1 to 180 degrees), got 60 (3437.75 "
              "degrees)");
}
