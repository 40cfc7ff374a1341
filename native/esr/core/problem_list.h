// esr/core/problem_list.h: the shape of every refusal message. The places where one kind of
// problem occurs are counted and the first few named, so that a message says how much is wrong
// and where to look without listing a million faces:
// "3 faces are degenerate (a vertex index repeats): face 1 = (2, 2, 5); face 7 = ...; and 1 more".
#pragma once

#include "esr/core/errors.h"

#include <cstddef>
#include <string>
#include <vector>

namespace esr {

class ProblemList {
public:
    static constexpr std::size_t kNamed = 5;  // places a message names

    explicit ProblemList(std::string what) : what_(std::move(what)) {}

    void add(const std::string& where)
    {
        if (named_.size() < kNamed) named_.push_back(where);
        ++count_;
    }
    std::size_t count() const { return count_; }

    /// "<count> <what>: <place>; <place>; and <n> more", or "" when nothing was added.
    std::string message() const
    {
        if (count_ == 0) return "";
        std::string s = std::to_string(count_) + " " + what_ + ": ";
        for (std::size_t i = 0; i < named_.size(); ++i) s += (i ? "; " : "") + named_[i];
        if (count_ > named_.size()) s += "; and " + std::to_string(count_ - named_.size()) + " more";
        return s;
    }

    /// Throws InvalidInputError(message()) when anything was added.
    void throw_if_any() const
    {
        if (count_ > 0) throw InvalidInputError(message());
    }

private:
    std::string what_;
    std::vector<std::string> named_;
    std::size_t count_ = 0;
};

}  // namespace esr
