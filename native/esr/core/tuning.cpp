#include "esr/core/tuning.h"

#include "esr/core/errors.h"

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

namespace esr {

namespace {

bool ends_with(const std::string& s, const std::string& tail)
{
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

void validate(const Tuning& tuning)
{
    for_each_tuning([&](const char* name, auto member) {
        using T = std::remove_reference_t<decltype(tuning.*member)>;
        const std::string n = name;
        const double value = static_cast<double>(tuning.*member);
        double low = 0.0, high = HUGE_VAL;
        if (std::is_integral_v<T>) high = 1e6;
        if (ends_with(n, "_deg")) high = 180.0;
        if (ends_with(n, "_percentile")) high = 1.0;
        if (n == "density_max_ratio" || n == "patch_max_faces") low = 1.0;
        if (n == "relocation_slabs") {
            low = 1.0;
            high = 64.0;
        }
        if (std::isfinite(value) && value >= low && value <= high) return;
        std::ostringstream s;
        s << "tuning value " << n << " must be in [" << low << ", " << high << "], got " << value;
        throw InvalidInputError(s.str());
    });
}

}  // namespace esr
