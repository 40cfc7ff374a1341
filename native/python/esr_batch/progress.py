"""What a batch shows while it runs, on stderr: on a terminal one bar redrawn in place (count,
failures, files per minute, time left); in a log one line per file as it ends."""
import sys
import time

BAR_WIDTH = 24


def duration(seconds):
    seconds = int(round(seconds))
    hours, rest = divmod(seconds, 3600)
    return f"{hours}:{rest // 60:02d}:{rest % 60:02d}" if hours else f"{rest // 60}:{rest % 60:02d}"


def file_line(record):
    """One finished file: its status, name, counts and time, or why it failed."""
    name = record["input"]
    if record["status"] != "ok":
        return f"FAILED {name}: {record['message']}"
    return (f"ok {name}: {record['vertices_before']} -> {record['vertices_after']} vertices, "
            f"{record['seconds']:.1f} s")


class Progress:
    def __init__(self, total, stream=None):
        self.total, self.done, self.failed = total, 0, 0
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.start = time.monotonic()

    def status(self):
        elapsed = max(time.monotonic() - self.start, 1e-9)
        rate = self.done / elapsed * 60.0
        left = (self.total - self.done) * elapsed / self.done if self.done else None
        filled = BAR_WIDTH * self.done // max(self.total, 1)
        bar = "#" * filled + "-" * (BAR_WIDTH - filled)
        eta = duration(left) if left is not None else "?"
        failed = f", {self.failed} failed" if self.failed else ""
        return f"[{bar}] {self.done}/{self.total}{failed}, {rate:.1f} files/min, {eta} left"

    def file_done(self, record):
        self.done += 1
        self.failed += record["status"] != "ok"
        if self.tty:
            line = file_line(record) if record["status"] != "ok" else None
            if line:  # failures stay on screen above the progress bar
                self.stream.write("\r\x1b[K" + line + "\n")
            self.stream.write("\r\x1b[K" + self.status())
        else:
            self.stream.write(f"[{self.done}/{self.total}] {file_line(record)}\n")
        self.stream.flush()

    def note(self, text):
        """A line above the progress bar (a retry, a lost worker)."""
        self.stream.write(("\r\x1b[K" if self.tty else "") + text + "\n")
        if self.tty:
            self.stream.write(self.status())
        self.stream.flush()

    def close(self):
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
