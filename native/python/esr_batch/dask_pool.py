"""Jobs on a Dask cluster, one task per file: `tcp://HOST:8786` connects to a running scheduler
(its workers need this package, esr-remesh and dask's distributed, and must see IN and OUT at
the same paths), `local:N` starts a LocalCluster of N one-thread worker processes here.

Each task is job.run_job on a worker, so the file still runs in a process of its own under the
time limit, and its output appears only complete. A worker that dies in the middle (killed,
out of memory, its machine lost) is Dask's to handle: the scheduler runs its tasks again on
another worker, up to its distributed.scheduler.allowed-failures (3 by default), and then
reports the file as failed. The client writes the manifest as results arrive."""
import logging

from esr_batch import job as job_runner

LOCAL = "local:"


class SchedulerError(ValueError):
    """The --scheduler value is not an address or local:N (exit status 2)."""


def parse(scheduler):
    """('local', N) or ('address', text)."""
    if scheduler.startswith(LOCAL):
        count = scheduler[len(LOCAL):]
        if not count.isdigit() or int(count) < 1:
            raise SchedulerError(f"--scheduler {scheduler}: local:N needs a number of workers >= 1")
        return "local", int(count)
    if "://" not in scheduler:
        raise SchedulerError(f"--scheduler {scheduler}: give tcp://HOST:PORT or local:N")
    return "address", scheduler


def _client(scheduler):
    import distributed  # only a Dask batch needs it
    kind, value = parse(scheduler)
    if kind == "local":
        cluster = distributed.LocalCluster(n_workers=value, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        return distributed.Client(cluster), cluster
    return distributed.Client(value, timeout="30s"), None


def _failed(job, message):
    record = job_runner.new_record(job)
    record["message"] = message
    return record


def run(jobs, scheduler, retries, on_record, on_note):
    """Runs `jobs` on the cluster; on_record and on_note as in local_pool.run."""
    import distributed
    client, cluster = _client(scheduler)
    try:
        futures = {client.submit(job_runner.run_job, job, pure=False): job for job in jobs}
        pending = distributed.as_completed(list(futures))
        for future in pending:
            job = futures.pop(future)
            try:
                outcome = future.result()
            except distributed.KilledWorker as exc:
                on_record(_failed(job, f"every worker that ran it died ({exc})"))
                continue
            except Exception as exc:  # the task could not run on the worker at all
                on_record(_failed(job, f"{type(exc).__name__} on the worker: {exc}"))
                continue
            if outcome.may_retry and job.attempt <= retries:
                on_note(f"again: {job.input} ({outcome.record['message']})")
                retry = job_runner.again(job)
                again = client.submit(job_runner.run_job, retry, pure=False)
                futures[again] = retry
                pending.add(again)
            else:
                on_record(outcome.record)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
