#include "esr/core/errors.h"
#include "esr/core/quality.h"

#include <gtest/gtest.h>

#include <string>

using namespace esr;

namespace {

// Each preset field of `options` equals the preset's value.
void expect_preset_values(const QualityPreset& preset, const RemeshOptions& options)
{
    for_each_preset_field([&](auto option, auto value) { EXPECT_EQ(options.*option, preset.*value) << preset.name; });
}

}  // namespace

TEST(Quality, BalancedIsExactlyTheDefaults)
{
    const RemeshOptions defaults;
    expect_preset_values(quality_preset("balanced"), defaults);
    EXPECT_STREQ(kDefaultQuality, "balanced");
}

TEST(Quality, DraftSweepsLessAndBestMoreThanBalanced)
{
    const QualityPreset& draft = quality_preset("draft");
    const QualityPreset& balanced = quality_preset("balanced");
    const QualityPreset& best = quality_preset("best");
    int draft_fewer = 0, best_more = 0;
    for_each_preset_field([&](auto, auto value) {
        EXPECT_LE(draft.*value, balanced.*value);
        EXPECT_GE(best.*value, balanced.*value);
        draft_fewer += draft.*value < balanced.*value;
        best_more += best.*value > balanced.*value;
    });
    EXPECT_GT(draft_fewer, 0);
    EXPECT_GT(best_more, 0);
}

TEST(Quality, EveryPresetIsValid)
{
    for (const QualityPreset& preset : quality_presets()) {
        RemeshOptions options;
        apply_quality(preset, options);
        EXPECT_NO_THROW(validate(options)) << preset.name;
        EXPECT_EQ(&quality_preset(preset.name), &preset);
    }
}

TEST(Quality, ApplySetsThePresetsValuesAndNothingElse)
{
    RemeshOptions options;
    options.random_seed = 7;
    options.angle_iterations = 9;
    apply_quality(quality_preset("draft"), options);
    expect_preset_values(quality_preset("draft"), options);
    EXPECT_EQ(options.random_seed, 7u);
    EXPECT_EQ(options.target_vertex_count, RemeshOptions{}.target_vertex_count);
}

TEST(Quality, AnOptionChangedFromItsDefaultOverridesThePreset)
{
    const QualityPreset& draft = quality_preset("draft");
    RemeshOptions given;
    given.angle_iterations = 9;   // explicit: kept
    given.random_seed = 5;        // not a preset field: kept
    const RemeshOptions out = with_quality(draft, given);
    EXPECT_EQ(out.angle_iterations, 9);
    EXPECT_EQ(out.random_seed, 5u);
    EXPECT_EQ(out.area_steps, draft.area_steps);
    EXPECT_EQ(out.area_iterations_per_step, draft.area_iterations_per_step);
    EXPECT_EQ(out.regularization_rounds, draft.regularization_rounds);
}

TEST(Quality, AnUnknownNameIsRefusedWithTheChoices)
{
    try {
        quality_preset("fast");
        FAIL() << "no error";
    } catch (const InvalidInputError& e) {
        EXPECT_EQ(std::string(e.what()), "quality must be one of draft, balanced, best, got 'fast'");
    }
    EXPECT_THROW(quality_preset("Draft"), InvalidInputError);
}
