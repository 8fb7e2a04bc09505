"""One clock for every module: a real-time clock and a virtual one, with the same ticks.

Modules see only `Tick` (index, t = index / rate): the same module code runs under both.
The real-time clock is one master task that awaits each deadline; how it wakes (a kernel
timer fd, or sleep then spin where there is none) is in `timer.py`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Literal, NamedTuple, Protocol

import numpy as np

from .timer import SleepSpinWaker, TimerFdWaker, TimerKind, Waker

MIN_RATE_HZ = 1.0
MAX_RATE_HZ = 10_000.0
_WINDOW = 4096


class Tick(NamedTuple):
    """Tick ``index`` at ``t = index / rate_hz`` seconds on the engine's clock.

    A named tuple: every module is handed a new one each tick, and a frozen dataclass
    costs several times as much to make. (Its ``index`` is the field, not the tuple's
    method.)"""

    index: int  # type: ignore[assignment]
    rate_hz: float

    @property
    def t(self) -> float:
        return self.index / self.rate_hz

    @property
    def dt(self) -> float:
        return 1.0 / self.rate_hz


@dataclass(frozen=True, slots=True)
class Lateness:
    """How late ticks started (seconds): percentiles over the last few thousand ticks."""

    count: int
    p50: float
    p99: float
    max: float
    skipped: int


class Clock(Protocol):
    """What the engine needs from a clock."""

    @property
    def kind(self) -> Literal["virtual", "real"]: ...

    @property
    def rate_hz(self) -> float: ...

    def start(self) -> None:
        """Make now the time of tick 0."""

    async def wait(self, index: int) -> int:
        """Return when tick ``index`` is due; the index to run (later if ticks were missed)."""

    def lateness(self, last: int = ...) -> Lateness:
        """How late the last ``last`` ticks started (at most the clock's window)."""
        ...

    def close(self) -> None:
        """Release what the clock holds (a timer fd); it cannot wait afterwards."""


def _check_rate(rate_hz: float) -> float:
    if not MIN_RATE_HZ <= rate_hz <= MAX_RATE_HZ:
        raise ValueError(f"clock rate {rate_hz} Hz is outside {MIN_RATE_HZ:g}-{MAX_RATE_HZ:g} Hz")
    return float(rate_hz)


class VirtualClock:
    """Steps as fast as the work allows; with the engine's barrier, runs are deterministic."""

    kind: Literal["virtual"] = "virtual"

    def __init__(self, rate_hz: float) -> None:
        self.rate_hz = _check_rate(rate_hz)

    def start(self) -> None:
        pass

    async def wait(self, index: int) -> int:
        return index

    def lateness(self, last: int = 0) -> Lateness:
        return Lateness(0, 0.0, 0.0, 0.0, 0)

    def close(self) -> None:
        pass


class RealTimeClock:
    """Wall-clock ticks, never early; missed ticks are skipped (``t`` stays wall time).

    ``timer`` says how it wakes: ``"timerfd"`` (Linux: a kernel timer fd read by the
    running loop, no spinning) or ``"sleep-spin"`` (elsewhere: a helper thread's sleep,
    then a spin to the deadline). ``"auto"`` takes the first that works here. Call
    ``close()`` when done (the fd is also closed when the clock is collected).
    """

    kind: Literal["real"] = "real"

    def __init__(
        self,
        rate_hz: float,
        *,
        spin_min: float = 2e-4,
        spin_max: float = 1.5e-3,
        timer: Literal["auto", "timerfd", "sleep-spin"] = "auto",
    ) -> None:
        self.rate_hz = _check_rate(rate_hz)
        self._spin = (spin_min, spin_max)
        self._waker = self._make_waker(timer)
        self._t0 = time.perf_counter()
        self._late = np.zeros(_WINDOW)
        self._n = 0
        self._skipped = 0
        self._waiting = False
        self._closed = False

    def _make_waker(self, timer: str) -> Waker:
        if timer not in ("auto", "timerfd", "sleep-spin"):
            raise ValueError(f"unknown clock timer {timer!r} (auto, timerfd or sleep-spin)")
        if timer != "sleep-spin":
            try:
                return TimerFdWaker()
            except OSError as exc:
                if timer == "timerfd":
                    raise ValueError(f"no timer fd on this system: {exc}") from exc
        return SleepSpinWaker(*self._spin)

    @property
    def timer(self) -> TimerKind:
        """How this clock wakes: ``"timerfd"`` or ``"sleep-spin"``."""
        return self._waker.kind

    @property
    def t0(self) -> float:
        """The ``time.perf_counter()`` time of tick 0 (CLOCK_MONOTONIC on Linux)."""
        return self._t0

    def start(self) -> None:
        self._t0 = time.perf_counter()

    async def wait(self, index: int) -> int:
        if self._closed:
            raise RuntimeError("the real-time clock is closed")
        if self._waiting:
            raise RuntimeError("the real-time clock is already being waited on by another task")
        self._waiting = True
        try:
            return await self._wait(index)
        finally:
            self._waiting = False

    async def _wait(self, index: int) -> int:
        now = time.perf_counter()
        behind = int((now - self._t0) * self.rate_hz) - index
        if behind >= 1:
            self._skipped += behind
            index += behind
        deadline = self._t0 + index / self.rate_hz
        if now < deadline:
            try:
                await self._waker.until(deadline)
            except NotImplementedError:  # a loop without add_reader: fall back for good
                self._waker.close()
                self._waker = SleepSpinWaker(*self._spin)
                await self._waker.until(deadline)
        self._late[self._n % _WINDOW] = time.perf_counter() - deadline
        self._n += 1
        return index

    def close(self) -> None:
        """Release the timer (fd, or helper thread); the clock cannot wait afterwards."""
        self._closed = True
        self._waker.close()

    def lateness(self, last: int = _WINDOW) -> Lateness:
        n = min(self._n, _WINDOW, max(last, 1))
        if n == 0:
            return Lateness(0, 0.0, 0.0, 0.0, self._skipped)
        late = self._late[(self._n - 1 - np.arange(n)) % _WINDOW]
        return Lateness(
            self._n,
            float(np.percentile(late, 50)),
            float(np.percentile(late, 99)),
            float(late.max()),
            self._skipped,
        )
