// esr/core/progress.h: progress reports and cancellation (OpenMesh Observer / CGAL visitor style).
#pragma once

#include "esr/core/errors.h"

namespace esr {

enum class Stage { Preparation, VertexCount, AreaRemeshing, Regularization, AngleSmoothing, Output };

inline const char* to_string(Stage s)
{
    switch (s) {
    case Stage::Preparation: return "preparation";
    case Stage::VertexCount: return "vertex count";
    case Stage::AreaRemeshing: return "area remeshing";
    case Stage::Regularization: return "regularization";
    case Stage::AngleSmoothing: return "angle smoothing";
    case Stage::Output: return "output";
    }
    return "?";
}

/// All no-ops by default. The driver calls stage_begin once per stage, advance with the
/// fraction of that stage done, and cancel_requested between passes; a true answer ends the
/// run with Cancelled. The callbacks may throw; the core is exception-safe.
class Progress {
public:
    virtual ~Progress() = default;
    virtual void stage_begin(Stage) {}
    virtual void advance(Stage, double /*fraction*/) {}
    virtual bool cancel_requested() { return false; }

    /// Throws Cancelled when asked to stop, without reporting progress (for inner loops).
    void poll(Stage s)
    {
        if (cancel_requested()) throw Cancelled("cancelled during " + std::string(to_string(s)));
    }

    /// Reports and throws Cancelled when asked to stop.
    void checkpoint(Stage s, double fraction)
    {
        advance(s, fraction);
        if (cancel_requested()) throw Cancelled("cancelled during " + std::string(to_string(s)));
    }
};

/// Polls for cancellation from long loops outside the passes (reading and preparing a large
/// input: 1.6 million faces took up to 6 s between two polls before): call it once per item, it
/// asks every `period` calls (an item may take a millisecond there); `now()` asks at once. A
/// null progress makes it a no-op.
class Poller {
public:
    explicit Poller(Progress* progress, Stage stage = Stage::Preparation, unsigned period = 256)
        : progress_(progress), stage_(stage), period_(period)
    {
    }
    void operator()()
    {
        if (progress_ && ++count_ >= period_) now();
    }
    void now()
    {
        count_ = 0;
        if (progress_) progress_->poll(stage_);
    }

private:
    Progress* progress_;
    Stage stage_;
    unsigned period_;
    unsigned count_ = 0;
};

}  // namespace esr
