"""Jobs on this machine: up to `workers` files at once, each in its own process (job.py), and
no more at once than memory holds: a file starts only while the core's estimates of the
running files and its own (esr_native.memory_estimate) fit in the memory available when the
batch began. A file too large to share the machine runs alone (and the core refuses it if it
cannot fit at all). Files start in their order; a run killed by a signal nobody here sent is
started again, at most `retries` more times."""
import collections
import concurrent.futures
import os
import re

from esr_batch import job as job_runner

MEMINFO = "/proc/meminfo"


def cores():
    return len(os.sched_getaffinity(0))


def available_memory():
    """Bytes the kernel says can be used without swapping (MemAvailable), else all of it."""
    try:
        text = open(MEMINFO).read()
        return int(re.search(r"^MemAvailable:\s+(\d+) kB", text, re.M).group(1)) * 1024
    except (OSError, AttributeError):
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def run(jobs, estimates, workers, retries, on_record, on_note):
    """Runs `jobs` (with `estimates`, bytes each, 0 when unknown); calls on_record(record) as
    each file ends for good and on_note(text) for a retry."""
    budget = available_memory()
    queue = collections.deque(zip(jobs, estimates))
    running = {}  # future -> (job, estimate)
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as threads:
        while queue or running:
            while queue and len(running) < workers:
                job, estimate = queue[0]
                in_use = sum(e for _, e in running.values())
                if running and in_use + estimate > budget:
                    break  # wait for memory: a running file must end first
                queue.popleft()
                running[threads.submit(job_runner.run_job, job)] = (job, estimate)
            finished, _ = concurrent.futures.wait(running, return_when="FIRST_COMPLETED")
            for future in finished:
                job, estimate = running.pop(future)
                outcome = future.result()
                if outcome.may_retry and job.attempt <= retries:
                    on_note(f"again: {job.input} ({outcome.record['message']})")
                    retry = job_runner.again(job)
                    queue.appendleft((retry, estimate))
                else:
                    on_record(outcome.record)
