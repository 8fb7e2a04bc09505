"""How the real-time clock wakes at a deadline: a kernel timer fd, or sleep then spin.

``TimerFdWaker`` arms a timer fd at the deadline and awaits it becoming readable on the
running loop (``loop.add_reader``): the loop sleeps in epoll until then and wakes within
tens of microseconds, without spinning. ``SleepSpinWaker`` is the fallback where timer
fds are not available: a ``time.sleep`` on a helper thread until a margin before the
deadline (the loop's own timers wake about 2 ms late: epoll rounds up to whole
milliseconds), then a spin that yields to the loop; the margin adapts to how late the
sleeps woke.
"""

from __future__ import annotations

import asyncio
import time
import weakref
from concurrent.futures import ThreadPoolExecutor
from typing import Literal, Protocol

import numpy as np

from .timerfd import TimerFd

TimerKind = Literal["timerfd", "sleep-spin"]
_WINDOW = 4096


class Waker(Protocol):
    """Returns from ``until`` at or after a perf_counter deadline (maybe a little after)."""

    @property
    def kind(self) -> TimerKind: ...

    async def until(self, deadline: float) -> None: ...

    def close(self) -> None: ...


class TimerFdWaker:
    """A one-shot timer fd armed per deadline, read on whichever loop is running.

    One-shot rather than periodic: a periodic interval is a whole number of nanoseconds,
    so at most rates its expiries drift from ``t0 + k / rate`` (at 120 Hz, 1/3 ns a tick,
    0.14 ms early after an hour), and a periodic timer would keep waking an idle loop.
    """

    kind: TimerKind = "timerfd"

    def __init__(self) -> None:
        self._fd = _Registration(TimerFd())
        self._timer = self._fd.timer
        self._waiter: asyncio.Future[None] | None = None
        self.fires = 0  # expirations read (including ones nobody waited for)
        # never leak the fd, even if close() is never called
        self._finalizer = weakref.finalize(self, self._fd.release)

    async def until(self, deadline: float) -> None:
        if self._timer.closed:
            raise RuntimeError("the timer is closed")
        if self._waiter is not None:
            raise RuntimeError("the timer is already being waited on by another task")
        loop = asyncio.get_running_loop()
        if loop is not self._fd.loop:
            self._fd.attach(loop, weakref.ref(self))
        while time.perf_counter() < deadline:
            self._timer.arm_at(deadline)
            self._waiter = loop.create_future()
            try:
                await self._waiter
            except asyncio.CancelledError:
                self._timer.disarm()
                raise
            finally:
                self._waiter = None

    def _readable(self) -> None:
        self.fires += self._timer.expirations()
        waiter = self._waiter
        if waiter is not None and not waiter.done():
            waiter.set_result(None)

    def close(self) -> None:
        self._finalizer()


class _Registration:
    """The fd and the loop it is registered with: what must be released, held apart from
    the waker so that a finalizer can release it after the waker is gone."""

    def __init__(self, timer: TimerFd) -> None:
        self.timer = timer
        self.loop: asyncio.AbstractEventLoop | None = None

    def attach(self, loop: asyncio.AbstractEventLoop, waker: weakref.ref[TimerFdWaker]) -> None:
        """Move the fd's reader to ``loop`` (a clock may be used under several loops)."""
        self.detach()
        loop.add_reader(self.timer.fd, _on_readable, waker)
        self.loop = loop

    def detach(self) -> None:
        if self.loop is not None and not self.loop.is_closed():
            self.loop.remove_reader(self.timer.fd)
        self.loop = None

    def release(self) -> None:
        """Unregister (a stale fd number in a loop's selector would break a later reader)."""
        if not self.timer.closed:
            self.detach()
            self.timer.close()


def _on_readable(ref: weakref.ref[TimerFdWaker]) -> None:
    waker = ref()  # a weak reference: a registered reader does not keep the clock alive
    if waker is not None:
        waker._readable()


class SleepSpinWaker:
    """Sleep on a helper thread until a margin before the deadline, then spin (yielding)."""

    kind: TimerKind = "sleep-spin"

    def __init__(self, spin_min: float = 2e-4, spin_max: float = 1.5e-3) -> None:
        self._spin_min, self._spin_max = spin_min, spin_max
        self._spin = spin_max
        self._over = np.zeros(_WINDOW)
        self._n = 0
        self._sleeper: ThreadPoolExecutor | None = None

    async def until(self, deadline: float) -> None:
        now = time.perf_counter()
        nap = deadline - now - self._spin
        if nap > 0:
            if self._sleeper is None:
                self._sleeper = ThreadPoolExecutor(1, thread_name_prefix="clock")
            loop = asyncio.get_running_loop()
            await loop.run_in_executor(self._sleeper, time.sleep, nap)
            self._over[self._n % _WINDOW] = time.perf_counter() - (now + nap)
            self._n += 1
            if self._n % 64 == 0:
                self._adapt()
        while time.perf_counter() < deadline:
            await asyncio.sleep(0)

    def _adapt(self) -> None:
        """Spin for the 99th percentile of recent oversleeping, plus a little."""
        want = float(np.percentile(self._over[: min(self._n, _WINDOW)], 99)) + 1e-4
        self._spin = min(self._spin_max, max(self._spin_min, want))

    def close(self) -> None:
        if self._sleeper is not None:
            self._sleeper.shutdown(wait=False)
            self._sleeper = None
