"""The manifest: one JSON object a line per file run (job.py's record: input, output, status,
message, vertex counts, quality before and after, seconds, peak memory, attempt, options and
the input's size and modification time), appended as each file ends, so an interrupted batch
keeps what it finished. The last line about an output is the one that counts.

A rerun skips a file when its last record was made from the same input (path, size, mtime)
with the same options, and
  - it succeeded and its output is still there with the size recorded (outputs appear only
    complete, job.py), or
  - it failed (bad input, the time limit, a crash): running it again would fail again;
    --retry-failed runs those again, --force runs everything.
Files with no record (never run, or cut off by an interrupted batch) are always run.
"""
import json
import pathlib

NAME = "manifest.jsonl"


def read(path):
    """The last record of each output in the manifest at `path` ({} when there is none; a line
    that is not JSON, such as one cut short by a power cut, is ignored)."""
    path = pathlib.Path(path)
    if not path.exists():
        return {}
    last = {}
    for line in path.read_text(errors="replace").splitlines():
        try:
            record = json.loads(line)
            last[record["output"]] = record
        except (ValueError, KeyError, TypeError):
            continue
    return last


def _same_run(record, job):
    source = pathlib.Path(job.input)
    if record.get("input") != job.input or not source.exists():
        return False
    stat = source.stat()
    return (record.get("input_size") == stat.st_size
            and record.get("input_mtime_ns") == stat.st_mtime_ns
            and record.get("options") == list(job.options))


def previous_outcome(records, job):
    """'done' or 'failed' when a rerun may skip `job` (see the module docstring), else None."""
    record = records.get(job.output)
    if record is None or not _same_run(record, job):
        return None
    if record.get("status") == "ok":
        output = pathlib.Path(job.output)
        if output.exists() and output.stat().st_size == record.get("output_size"):
            return "done"
        return None
    return "failed"


class Writer:
    """Appends records, one line each, flushed at once."""

    def __init__(self, path):
        self.path = pathlib.Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "a", encoding="utf-8")

    def write(self, record):
        self._file.write(json.dumps(record, sort_keys=True) + "\n")
        self._file.flush()

    def close(self):
        self._file.close()
