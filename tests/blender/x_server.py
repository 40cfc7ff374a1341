"""A virtual X server (Xvfb) for the window test, on a display number it picks itself.

    with XServer() as display:       # ":7"
        subprocess.run([...], env={"DISPLAY": display})

Xvfb's -displayfd makes the server choose a free display and write its number to a pipe once
it accepts clients, so there is neither a race for the number nor a sleep before the first
client. Rendering is Mesa's software OpenGL (llvmpipe): no GPU is needed.
"""
import os
import select
import shutil
import subprocess

SCREEN = "1280x800x24"  # Blender's window fills it; 24 bits, which xwd reads as 32-bit pixels
START_TIMEOUT_S = 60
STOP_TIMEOUT_S = 10
MAX_NUMBER_BYTES = 12


class XServer:
    def __init__(self, screen=SCREEN):
        self.screen = screen
        self.process = None
        self.display = None

    def __enter__(self):
        if shutil.which("Xvfb") is None:
            raise RuntimeError("Xvfb is not installed (Debian's xvfb; scripts/setup_deps.sh)")
        read_end, write_end = os.pipe()
        try:
            self.process = subprocess.Popen(
                ["Xvfb", "-displayfd", str(write_end), "-screen", "0", self.screen,
                 "-nolisten", "tcp"],
                pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            os.close(write_end)
            write_end = None
            number = self._read_number(read_end)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        finally:
            os.close(read_end)
            if write_end is not None:
                os.close(write_end)
        self.display = f":{number}"
        return self.display

    def _read_number(self, fd):
        """The display number Xvfb writes, a line of a few digits, read a byte at a time."""
        text = b""
        for _ in range(MAX_NUMBER_BYTES):
            ready, _, _ = select.select([fd], [], [], START_TIMEOUT_S)
            byte = os.read(fd, 1) if ready else b""
            if not byte:
                error = (self.process.stderr.read1(4096).decode(errors="replace")
                         if self.process.poll() is not None else "no answer")
                raise RuntimeError(f"Xvfb did not start within {START_TIMEOUT_S} s: {error}")
            if byte == b"\n":
                return int(text)
            text += byte
        raise RuntimeError(f"Xvfb wrote {text!r} where a display number belongs")

    def __exit__(self, *exc):
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=STOP_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return False
