"""One clock for every module: a real-time clock and a virtual one, with the same ticks.

Modules see only `Tick` (index, t = index / rate): the same module code runs under both.
The real-time clock is one master task: it sleeps until shortly before each deadline and
then spins (yielding to the loop) to it. The sleep is a ``time.sleep`` on a helper thread
(the loop's own timers wake about 2 ms late here: epoll rounds up to whole milliseconds),
and the spin margin adapts to how late those sleeps have been.
"""

from __future__ import annotations

import asyncio
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np

MIN_RATE_HZ = 1.0
MAX_RATE_HZ = 10_000.0
_WINDOW = 4096


@dataclass(frozen=True, slots=True)
class Tick:
    """Tick ``index`` at ``t = index / rate_hz`` seconds on the engine's clock."""

    index: int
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

    def lateness(self) -> Lateness: ...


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

    def lateness(self) -> Lateness:
        return Lateness(0, 0.0, 0.0, 0.0, 0)


class RealTimeClock:
    """Wall-clock ticks: sleep, then spin to the deadline; missed ticks are skipped."""

    kind: Literal["real"] = "real"

    def __init__(self, rate_hz: float, *, spin_min: float = 2e-4, spin_max: float = 1.5e-3) -> None:
        self.rate_hz = _check_rate(rate_hz)
        self._spin_min, self._spin_max = spin_min, spin_max
        self._spin = spin_max
        self._t0 = time.perf_counter()
        self._late = np.zeros(_WINDOW)
        self._over = np.zeros(_WINDOW)
        self._n = 0
        self._skipped = 0
        self._sleeper = ThreadPoolExecutor(1, thread_name_prefix="clock")

    def start(self) -> None:
        self._t0 = time.perf_counter()

    async def wait(self, index: int) -> int:
        period = 1.0 / self.rate_hz
        now = time.perf_counter()
        behind = int((now - self._t0) * self.rate_hz) - index
        if behind >= 1:
            self._skipped += behind
            index += behind
        deadline = self._t0 + index * period
        nap = deadline - now - self._spin
        if nap > 0:
            await asyncio.get_running_loop().run_in_executor(self._sleeper, time.sleep, nap)
            self._over[self._n % _WINDOW] = time.perf_counter() - (now + nap)
        while time.perf_counter() < deadline:
            await asyncio.sleep(0)
        self._late[self._n % _WINDOW] = time.perf_counter() - deadline
        self._n += 1
        if self._n % 64 == 0:
            self._adapt()
        return index

    def _adapt(self) -> None:
        """Spin for the 99th percentile of recent oversleeping, plus a little."""
        n = min(self._n, _WINDOW)
        want = float(np.percentile(self._over[:n], 99)) + 1e-4
        self._spin = min(self._spin_max, max(self._spin_min, want))

    def lateness(self) -> Lateness:
        n = min(self._n, _WINDOW)
        if n == 0:
            return Lateness(0, 0.0, 0.0, 0.0, self._skipped)
        late = self._late[:n]
        return Lateness(
            self._n,
            float(np.percentile(late, 50)),
            float(np.percentile(late, 99)),
            float(late.max()),
            self._skipped,
        )
