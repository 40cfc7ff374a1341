// Tasks on any number of threads: each runs once, only the caller polls, a failure comes back
// once every task has ended, and ESR_THREADS is read or refused by name.
#include "esr/core/errors.h"
#include "esr/pipeline/parallel_tasks.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace esr;

namespace {

// Counts its polls from any thread, and which thread asked.
struct CountingProgress : Progress {
    std::thread::id caller = std::this_thread::get_id();
    std::atomic<int> polls{0}, foreign_polls{0};
    bool cancel = false;
    bool cancel_requested() override
    {
        ++polls;
        if (std::this_thread::get_id() != caller) ++foreign_polls;
        return cancel;
    }
};

}  // namespace

TEST(ParallelTasks, EveryTaskRunsOnceAndOnlyTheCallerPolls)
{
    for (std::size_t threads : {1, 2, 3, 8, 16}) {
        CountingProgress progress;
        std::vector<std::atomic<int>> runs(11);
        run_tasks(runs.size(), threads, progress, Stage::AreaRemeshing,
                  [&](std::size_t i, bool caller, const std::atomic<bool>&) {
                      ++runs[i];
                      EXPECT_EQ(std::this_thread::get_id() == progress.caller, caller);
                      if (caller) progress.poll(Stage::AreaRemeshing);
                  });
        for (const auto& r : runs) EXPECT_EQ(r.load(), 1) << threads << " threads";
        EXPECT_EQ(progress.foreign_polls.load(), 0);
    }
}

TEST(ParallelTasks, TheLowestFailedTaskIsRethrownAfterAllEnded)
{
    for (std::size_t threads : {1, 4}) {
        Progress progress;
        std::atomic<int> running{0};
        std::string what;
        try {
            run_tasks(6, threads, progress, Stage::AreaRemeshing, [&](std::size_t i, bool, const std::atomic<bool>&) {
                ++running;
                if (i == 2) throw std::runtime_error("task " + std::to_string(i));
                --running;
            });
        } catch (const std::runtime_error& e) {
            what = e.what();
        }
        EXPECT_EQ(what, "task 2") << threads << " threads";
        EXPECT_EQ(running.load(), 1);  // every task but the failed one had ended
    }
}

TEST(ParallelTasks, ACancelWhileWorkersRunIsRethrown)
{
    // the caller's task waits until the worker has its own, which runs until it is told to
    // stop: the caller's poll while it waits for the worker must stop it
    CountingProgress progress;
    progress.cancel = true;
    std::atomic<bool> worker_started{false}, stopped{false};
    auto wait_for = [](auto&& done) {
        for (int ms = 0; ms < 10000 && !done(); ++ms) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    };
    EXPECT_THROW(run_tasks(2, 2, progress, Stage::AngleSmoothing,
                           [&](std::size_t, bool caller, const std::atomic<bool>& stop) {
                               if (caller) return wait_for([&] { return worker_started.load(); });
                               worker_started = true;
                               wait_for([&] { return stop.load(); });
                               stopped = stop.load();
                           }),
                 Cancelled);
    EXPECT_TRUE(stopped.load());
}

TEST(ParallelTasks, ThreadsFromTheEnvironment)
{
    const char* saved = std::getenv("ESR_THREADS");
    const std::string before = saved ? saved : "";
    setenv("ESR_THREADS", "3", 1);
    EXPECT_EQ(available_threads(), 3u);
    for (const char* bad : {"0", "-2", "two", "4x", "", "5000"}) {
        setenv("ESR_THREADS", bad, 1);
        try {
            available_threads();
            ADD_FAILURE() << "ESR_THREADS='" << bad << "' accepted";
        } catch (const InvalidInputError& e) {
            EXPECT_NE(std::string(e.what()).find("ESR_THREADS must be a whole number from 1 to 1024, got '" +
                                                 std::string(bad) + "'"),
                      std::string::npos)
                << e.what();
        }
    }
    unsetenv("ESR_THREADS");
    EXPECT_GE(available_threads(), 1u);
    if (saved) setenv("ESR_THREADS", before.c_str(), 1);
}
