#include "esr/pipeline/parallel_tasks.h"

#include "esr/core/errors.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace esr {

std::size_t available_threads()
{
    constexpr unsigned long kMostThreads = 1024;
    if (const char* forced = std::getenv("ESR_THREADS")) {
        const std::string text = forced;
        char* end = nullptr;
        const unsigned long n = std::strtoul(text.c_str(), &end, 10);
        if (text.empty() || text[0] == '-' || *end != '\0' || n < 1 || n > kMostThreads)
            throw InvalidInputError("ESR_THREADS must be a whole number from 1 to " + std::to_string(kMostThreads) +
                                    ", got '" + text + "'");
        return n;
    }
    return std::max(1u, std::thread::hardware_concurrency());
}

void run_tasks(std::size_t n_tasks, std::size_t threads, Progress& progress, Stage stage,
               const std::function<void(std::size_t, bool, const std::atomic<bool>&)>& task)
{
    std::atomic<bool> stop{false};
    threads = std::min(threads, n_tasks);
    if (threads <= 1) {
        for (std::size_t i = 0; i < n_tasks; ++i) task(i, true, stop);
        return;
    }
    std::vector<std::exception_ptr> failures(n_tasks);
    std::atomic<std::size_t> next{0};
    // An exception must not leave a worker thread: std::terminate would end Blender.
    auto take_tasks = [&](bool on_caller) {
        for (std::size_t i = next++; i < n_tasks && !stop; i = next++) {
            try {
                task(i, on_caller, stop);
            } catch (...) {
                failures[i] = std::current_exception();
                stop = true;
            }
        }
    };
    std::mutex done_mutex;
    std::condition_variable done;
    std::size_t running = 0;
    std::vector<std::thread> workers;
    for (std::size_t t = 1; t < threads; ++t) {
        {
            const std::lock_guard<std::mutex> lock(done_mutex);
            ++running;
        }
        try {
            workers.emplace_back([&] {
                take_tasks(false);
                const std::lock_guard<std::mutex> lock(done_mutex);
                --running;
                done.notify_one();
            });
        } catch (const std::system_error&) {
            const std::lock_guard<std::mutex> lock(done_mutex);
            --running;
            break;  // no more threads to be had: the caller and those started take every task
        }
    }
    take_tasks(true);
    // The caller goes on polling while the workers finish their last tasks: a cancel request
    // stops them and is rethrown below.
    std::exception_ptr cancelled;
    {
        std::unique_lock<std::mutex> lock(done_mutex);
        while (!done.wait_for(lock, std::chrono::milliseconds(50), [&] { return running == 0; })) {
            lock.unlock();
            try {
                if (!cancelled) progress.poll(stage);
            } catch (...) {
                cancelled = std::current_exception();
                stop = true;
            }
            lock.lock();
        }
    }
    for (auto& w : workers) w.join();
    for (const auto& f : failures)
        if (f) std::rethrow_exception(f);
    if (cancelled) std::rethrow_exception(cancelled);
}

}  // namespace esr
