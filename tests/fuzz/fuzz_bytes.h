// fuzz_bytes.h: the fuzz targets' view of their input: numbers taken from the front of the
// bytes, with a fixed answer once they run out, so that every input means something.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace esr::fuzz {

class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

    std::uint8_t byte()
    {
        return pos_ < size_ ? data_[pos_++] : 0;
    }
    /// In [0, n) (0 for n = 0).
    std::size_t below(std::size_t n)
    {
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v = (v << 8) | byte();
        return n ? v % n : 0;
    }
    /// In [0, 1].
    double unit() { return static_cast<double>(below(1u << 16)) / static_cast<double>((1u << 16) - 1); }
    /// In [lo, hi].
    double between(double lo, double hi) { return lo + (hi - lo) * unit(); }
    bool flag() { return byte() & 1; }
    /// The bytes not taken yet.
    const std::uint8_t* rest() const { return data_ + std::min(pos_, size_); }
    std::size_t rest_size() const { return size_ - std::min(pos_, size_); }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

}  // namespace esr::fuzz
