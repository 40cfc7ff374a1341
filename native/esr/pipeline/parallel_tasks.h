// esr/pipeline/parallel_tasks.h: a fixed list of independent tasks run on however many threads
// there are. Which task does what is the caller's to fix; the threads only decide when, so a
// caller whose tasks touch disjoint data gets the same result on any number of threads.
#pragma once

#include "esr/core/progress.h"

#include <atomic>
#include <cstddef>
#include <functional>

namespace esr {

/// The threads relocation may use: ESR_THREADS when it is set (a whole number from 1 to 1024,
/// to leave cores free or to test), else the machine's hardware threads (at least 1). Throws
/// InvalidInputError naming ESR_THREADS and its value when that is not such a number.
std::size_t available_threads();

/// Runs task(i, on_caller, stop) once for every i in [0, n_tasks) on at most `threads` threads,
/// the caller's among them. Only a task with on_caller true may poll `progress` (the callback
/// belongs to the caller's thread); while the others finish, the caller polls it every 50 ms. A
/// task should end early once `stop` is set: a task's exception or a cancel request sets it, and
/// after every thread has ended the exception of the lowest failed task (else the cancel
/// request) is rethrown. With threads <= 1 the tasks run in index order on the caller.
void run_tasks(std::size_t n_tasks, std::size_t threads, Progress& progress, Stage stage,
               const std::function<void(std::size_t task, bool on_caller, const std::atomic<bool>& stop)>& task);

}  // namespace esr
