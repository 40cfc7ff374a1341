#include "esr/core/options.h"

#include "esr/core/errors.h"

#include <cstdint>
#include <sstream>
#include <type_traits>

namespace esr {
namespace {

// Numbers as the stream writes them, and bools as words; never as characters.
template <class T>
void put(std::ostringstream& s, T value)
{
    if constexpr (std::is_same_v<T, bool>) s << (value ? "true" : "false");
    else s << value;
}

}  // namespace

template <class T>
std::string range_text(const OptionSpec<T>& spec)
{
    std::ostringstream s;
    if constexpr (std::is_same_v<T, bool>) {
        s << "true or false";
    } else {
        if (spec.max == std::numeric_limits<T>::max()) {
            s << ">= ";
            put(s, spec.min);
        } else {
            s << "in [";
            put(s, spec.min);
            s << ", ";
            put(s, spec.max);
            s << "]";
        }
        if (spec.unit == OptionUnit::Angle)
            s << " radians (" << spec.min / kRadiansPerDegree << " to " << spec.max / kRadiansPerDegree
              << " degrees)";
    }
    return s.str();
}

template <class T>
std::string value_text(const OptionSpec<T>& spec, T value)
{
    std::ostringstream s;
    put(s, value);
    if constexpr (std::is_floating_point_v<T>)
        if (spec.unit == OptionUnit::Angle) s << " (" << value / kRadiansPerDegree << " degrees)";
    return s.str();
}

template std::string range_text(const OptionSpec<bool>&);
template std::string range_text(const OptionSpec<int>&);
template std::string range_text(const OptionSpec<std::int64_t>&);
template std::string range_text(const OptionSpec<std::uint64_t>&);
template std::string range_text(const OptionSpec<double>&);
template std::string value_text(const OptionSpec<bool>&, bool);
template std::string value_text(const OptionSpec<int>&, int);
template std::string value_text(const OptionSpec<std::int64_t>&, std::int64_t);
template std::string value_text(const OptionSpec<std::uint64_t>&, std::uint64_t);
template std::string value_text(const OptionSpec<double>&, double);

void validate(const RemeshOptions& options)
{
    for_each_option([&](const auto& spec) {
        const auto value = options.*spec.member;
        if (!spec.accepts(value))
            throw InvalidInputError(std::string(spec.name) + " must be " + range_text(spec) + ", got " +
                                    value_text(spec, value));
    });
}

}  // namespace esr
