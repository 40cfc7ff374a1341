#include "esr/core/quality.h"

#include "esr/core/errors.h"

namespace esr {
namespace {

constexpr RemeshOptions kDefaults{};

// docs/DESIGN.md#quality-presets gives the measurements behind each row.
constexpr std::array<QualityPreset, 3> kPresets{{
    {"draft", "Draft",
     "A quarter of the area passes, half the smoothing passes and two rounds of "
     "regularization, for a quick look: "
     "0.6-0.8 of the CPU time, up to 0.4 points more irregular vertices, mean min angle "
     "0.5-1.3 degrees lower",
     3, 1, 3, 2},
    {"balanced", "Balanced",
     "The defaults: the paper's sweep counts and three rounds of regularization",
     kDefaults.area_steps, kDefaults.area_iterations_per_step, kDefaults.angle_iterations,
     kDefaults.regularization_rounds},
    {"best", "Best",
     "Five rounds of regularization and smoothing, for the best triangles (simulation): "
     "1.2-1.4 times the CPU time, mean min angle up to 0.4 degrees higher, 0.1-0.2 points "
     "fewer irregular vertices",
     kDefaults.area_steps, kDefaults.area_iterations_per_step, kDefaults.angle_iterations, 5},
}};

}  // namespace

const std::array<QualityPreset, 3>& quality_presets() { return kPresets; }

const QualityPreset& quality_preset(const std::string& name)
{
    std::string names;
    for (const QualityPreset& p : kPresets) {
        if (name == p.name) return p;
        names += (names.empty() ? "" : ", ") + std::string(p.name);
    }
    throw InvalidInputError("quality must be one of " + names + ", got '" + name + "'");
}

void apply_quality(const QualityPreset& preset, RemeshOptions& options)
{
    for_each_preset_field([&](auto option, auto value) { options.*option = preset.*value; });
}

RemeshOptions with_quality(const QualityPreset& preset, const RemeshOptions& given)
{
    RemeshOptions out = given;
    for_each_preset_field([&](auto option, auto value) {
        if (given.*option == kDefaults.*option) out.*option = preset.*value;
    });
    return out;
}

}  // namespace esr
