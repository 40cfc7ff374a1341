// terminal_progress.h: the CLI's progress line on stderr, as the add-on's status bar shows it:
// the stage, the fraction of it done when the stage reports one, and the time since the start.
// A large up-sampling (a tetrahedron to 100,000 vertices) runs for minutes, and a terminal
// that shows nothing for that long looks hung.
#pragma once

#include "esr/core/progress.h"

#include <chrono>
#include <cstdio>

namespace esr::cli {

class TerminalProgress : public Progress {
public:
    /// `rewrite`: one line redrawn in place (a terminal), else a new line per stage and at most
    /// one a second (a log file or a pipe, with --progress).
    TerminalProgress(std::FILE* out, bool rewrite);
    /// Clears the line, so that what is printed next starts on a clean one.
    ~TerminalProgress() override;

    void stage_begin(Stage stage) override;
    void advance(Stage stage, double fraction) override;
    /// Never asks to stop; called often from inner loops, it keeps the time shown current.
    bool cancel_requested() override;

private:
    void show(bool force);

    std::FILE* out_;
    bool rewrite_;
    Stage stage_ = Stage::Preparation;
    double fraction_ = 0.0;
    std::size_t width_ = 0;  // of the line on screen, to blank it out
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), shown_{};
};

}  // namespace esr::cli
