"""Progress of a long run on rank 0: one live line on a terminal, plain lines in batch logs.

The line shows the hold level, the simulated time against its limit, the step size, the
Newton iterations of the last step, the crack tip (or the ligaments broken so far) and an
estimate of the wall time left: the level's progress is the larger of the time fraction
and the crack's fraction of its way to the end; the levels still to run are assumed to
take as long as the finished ones did on average.
"""

from __future__ import annotations

import sys
import time

from softfoam_app import log


def _clock(seconds: float) -> str:
    seconds = max(int(seconds), 0)
    hours, rest = divmod(seconds, 3600)
    return f"{hours}h{rest // 60:02d}m" if hours else f"{rest // 60}m{rest % 60:02d}s"


class Progress:
    def __init__(self, levels: int, every: float = 30.0, live: bool | None = None):
        self.levels = levels
        self.every = every
        self.live = sys.stderr.isatty() if live is None else live
        self.finished_walls: list[float] = []
        self._last = -float("inf")
        self._newton = 0

    def start_level(
        self, index: int, stretch: float, start: float, end: float, max_time: float, newton: int = 0
    ) -> None:
        self.index, self.stretch = index, stretch
        self.start_x, self.end_x, self.max_time = start, end, max_time
        self._started = time.perf_counter()
        self._newton = newton

    def step(
        self, t: float, dt: float, newton_total: int, tip: float, ruptures: int | None = None
    ) -> None:
        its, self._newton = newton_total - self._newton, newton_total
        now = time.perf_counter()
        if now - self._last < (0.25 if self.live else self.every):
            return
        self._last = now
        where = (
            f"tip x = {tip:.4g}" if ruptures is None else f"{ruptures} ruptures, tip x = {tip:.4g}"
        )
        text = (
            f"level {self.index + 1}/{self.levels} (stretch {self.stretch:g}): "
            f"t = {t:.4g}/{self.max_time:g}, dt = {dt:.2g}, {its} Newton, {where}, "
            f"left about {self.eta(t, tip)}"
        )
        (log.live if self.live else log.progress)(text)

    def eta(self, t: float, tip: float) -> str:
        span = max(self.end_x - self.start_x, 1e-12)
        done = max(t / self.max_time, (tip - self.start_x) / span, 1e-3)
        elapsed = time.perf_counter() - self._started
        level_left = elapsed * (1 - min(done, 1.0)) / done
        per_level = (
            sum(self.finished_walls) / len(self.finished_walls)
            if self.finished_walls
            else elapsed / done
        )
        return _clock(level_left + per_level * (self.levels - self.index - 1))

    def end_level(self, wall: float) -> None:
        self.finished_walls.append(wall)
        self._last = -float("inf")
