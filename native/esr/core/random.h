// esr/core/random.h: reproducible random numbers independent of the standard library (splitmix64),
// so that a seed gives the same run on every machine.
#pragma once

#include <cstdint>

namespace esr {

/// splitmix64's finalizer: a well-mixed 64-bit hash of z.
inline std::uint64_t mix64(std::uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/// The next number of the splitmix64 sequence in `state`.
inline std::uint64_t splitmix64(std::uint64_t& state) { return mix64(state += 0x9E3779B97F4A7C15ull); }

/// The top 53 bits of z as a number in [0, 1).
inline double unit_interval(std::uint64_t z) { return static_cast<double>(z >> 11) * 0x1.0p-53; }

/// A number in [0, 1) from (seed, salt), the same everywhere: one choice of a run, such as
/// where a pass starts; each kind of choice adds its own constant to its salt.
inline double unit_hash(std::uint64_t seed, std::uint64_t salt)
{
    return unit_interval(mix64(seed * 0x9E3779B97F4A7C15ull + salt));
}

}  // namespace esr
