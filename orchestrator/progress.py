"""A progress line: simulated time, real-time factor, ETA (to stderr, about once a second)."""

from __future__ import annotations

import sys
import time


def _clock(seconds: float) -> str:
    seconds = max(0, int(seconds))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    def __init__(self, label: str, total: float, enabled: bool = True, stream=None) -> None:
        self.label = label
        self.total = total
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.start = time.monotonic()
        self._last = 0.0
        self._tty = hasattr(self.stream, "isatty") and self.stream.isatty()

    def rtf(self, t: float) -> float:
        wall = time.monotonic() - self.start
        return t / wall if wall > 0 else 0.0

    def update(self, t: float, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        interval = 1.0 if self._tty else 30.0
        if not force and now - self._last < interval:
            return
        self._last = now
        wall = now - self.start
        rtf = t / wall if wall > 0 else 0.0
        eta = (self.total - t) / rtf if rtf > 0 else 0.0
        pct = 100.0 * t / self.total if self.total else 100.0
        line = (f"{self.label}: t = {t:.0f}/{self.total:.0f} s ({pct:.0f} %), "
                f"real-time factor {rtf:.0f}, ETA {_clock(eta)}")
        end = "\r" if self._tty else "\n"
        print(line.ljust(78), end=end, file=self.stream, flush=True)

    def done(self, t: float, status: str) -> None:
        if not self.enabled:
            return
        wall = time.monotonic() - self.start
        end = "\n"
        rtf = t / wall if wall > 0 else 0.0
        print(f"{self.label}: {status} at t = {t:.2f} s after {_clock(wall)} wall "
              f"(real-time factor {rtf:.0f})".ljust(78), end=end, file=self.stream, flush=True)
