#include "terminal_progress.h"

#include <algorithm>
#include <string>

namespace esr::cli {
namespace {

constexpr auto kRedrawPeriod = std::chrono::milliseconds(100);  // on a terminal
constexpr auto kLinePeriod = std::chrono::seconds(1);           // in a log

}  // namespace

TerminalProgress::TerminalProgress(std::FILE* out, bool rewrite) : out_(out), rewrite_(rewrite) {}

TerminalProgress::~TerminalProgress()
{
    if (rewrite_ && width_ > 0) std::fprintf(out_, "\r%*s\r", static_cast<int>(width_), "");
    std::fflush(out_);
}

void TerminalProgress::stage_begin(Stage stage)
{
    stage_ = stage;
    fraction_ = 0.0;
    show(true);
}

void TerminalProgress::advance(Stage stage, double fraction)
{
    stage_ = stage;
    fraction_ = std::clamp(fraction, 0.0, 1.0);
    show(false);
}

bool TerminalProgress::cancel_requested()
{
    show(false);
    return false;
}

void TerminalProgress::show(bool force)
{
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - shown_ < (rewrite_ ? kRedrawPeriod : kLinePeriod)) return;
    shown_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    char line[128];
    // a stage that reports no fraction (the vertex count's rounds) shows its time alone
    const int n = fraction_ > 0.0 ? std::snprintf(line, sizeof line, "esr-remesh: %s %3.0f %%, %.1f s", to_string(stage_),
                                                  100.0 * fraction_, seconds)
                                  : std::snprintf(line, sizeof line, "esr-remesh: %s, %.1f s", to_string(stage_), seconds);
    const std::size_t width = n > 0 ? std::min(static_cast<std::size_t>(n), sizeof line - 1) : 0;
    if (rewrite_) {
        std::fprintf(out_, "\r%s%*s", line, static_cast<int>(width_ > width ? width_ - width : 0), "");
        width_ = std::max(width_, width);
    } else {
        std::fprintf(out_, "%s\n", line);
    }
    std::fflush(out_);
}

}  // namespace esr::cli
