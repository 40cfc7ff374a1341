// esr/core/quality.h: the quality presets, Draft, Balanced and Best: each a named set of values
// for the sweep counts of RemeshOptions (paper §3: n_step, n_area, m_step; §5: the rounds of
// regularization), in one table. A preset is applied first; options given explicitly override
// it. Balanced is exactly the defaults. The values and what they cost and give are measured in
// docs/DESIGN.md#quality-presets.
#pragma once

#include "esr/core/options.h"

#include <array>
#include <string>

namespace esr {

struct QualityPreset {
    const char* name;         // the CLI's --quality NAME and the module's quality="NAME"
    const char* label;        // the Blender enum item's name
    const char* description;  // the trade, for the Blender enum item and --help
    int area_steps;
    int area_iterations_per_step;
    int angle_iterations;
    int regularization_rounds;
};

/// Calls `visit(member)` for each RemeshOptions field a preset sets, with the preset's own
/// field, in the table's column order.
template <class Visitor>
void for_each_preset_field(Visitor&& visit)
{
    visit(&RemeshOptions::area_steps, &QualityPreset::area_steps);
    visit(&RemeshOptions::area_iterations_per_step, &QualityPreset::area_iterations_per_step);
    visit(&RemeshOptions::angle_iterations, &QualityPreset::angle_iterations);
    visit(&RemeshOptions::regularization_rounds, &QualityPreset::regularization_rounds);
}

/// The presets, fastest first; Balanced (kDefaultQuality) holds the defaults.
const std::array<QualityPreset, 3>& quality_presets();
inline constexpr const char* kDefaultQuality = "balanced";

/// The preset named `name`; InvalidInputError naming the value and the choices otherwise, e.g.
/// "quality must be one of draft, balanced, best, got 'fast'".
const QualityPreset& quality_preset(const std::string& name);

/// `options` with the preset's values.
void apply_quality(const QualityPreset& preset, RemeshOptions& options);

/// The preset's values, then every field of `given` that differs from its default (what a
/// caller that always passes a whole RemeshOptions, the Python module and the add-on, set).
RemeshOptions with_quality(const QualityPreset& preset, const RemeshOptions& given);

}  // namespace esr
