"""Clocks: the same ticks under both; the real-time clock is never early and skips when late.

Every real-time test runs with both ways of waking (the kernel timer fd and the
sleep-then-spin fallback): the engine must behave the same whichever one a system has.
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import os
import sys
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.runtime import RealTimeClock, Tick, VirtualClock

linux_only = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="timer fds")
TIMERS = [pytest.param("timerfd", marks=linux_only), "sleep-spin"]


def open_timer_fds() -> int:
    """Timer fds this process holds (other tests' sockets and threads come and go)."""
    gc.collect()  # what earlier tests left unreachable goes now, not in the middle of a test
    count = 0
    for name in os.listdir("/proc/self/fd"):
        with contextlib.suppress(OSError):  # closed meanwhile (the listing's own fd, ...)
            count += os.readlink(f"/proc/self/fd/{name}") == "anon_inode:[timerfd]"
    return count


@given(st.integers(-1, 10**7), st.sampled_from([25.0, 100.0, 120.0, 1000.0]))
def test_tick_time_is_index_over_rate(index: int, rate: float) -> None:
    tick = Tick(index, rate)
    assert tick.t == index / rate and tick.dt == 1.0 / rate


def test_the_virtual_clock_runs_every_index_without_waiting() -> None:
    clock = VirtualClock(100.0)

    async def main() -> list[int]:
        clock.start()
        return [await clock.wait(k) for k in range(50)]

    assert asyncio.run(main()) == list(range(50))


async def run_ticks(clock: RealTimeClock, asked: list[int]) -> list[tuple[int, int, float]]:
    """(asked, returned, seconds since start) for each wait, in order.

    The start time is read here, not taken from the clock: a start that did not make now
    tick 0 shows as ticks returned early. (1e-4 s is allowed for reading it after start.)
    """
    clock.start()
    t_start = time.perf_counter() - 1e-4
    out = []
    for k in asked:
        got = await clock.wait(k)
        out.append((k, got, time.perf_counter() - t_start))
    return out


@pytest.mark.parametrize("timer", TIMERS)
@pytest.mark.parametrize("rate", [500.0, 10_000.0])
def test_the_real_time_clock_never_returns_before_a_deadline(timer: str, rate: float) -> None:
    clock = RealTimeClock(rate, timer=timer)  # type: ignore[arg-type]
    ticks = int(rate * 0.06)
    got = asyncio.run(run_ticks(clock, list(range(ticks))))
    clock.close()
    for asked, index, elapsed in got:
        assert index >= asked
        assert elapsed >= index / rate
    assert clock.lateness().count == ticks
    assert clock.timer == timer


@pytest.mark.parametrize("timer", TIMERS)
def test_waits_ahead_repeated_and_behind_return_the_due_tick_never_early(timer: str) -> None:
    clock = RealTimeClock(200.0, timer=timer)  # type: ignore[arg-type]
    got = asyncio.run(run_ticks(clock, [0, 6, 6, 2, 9, 3]))
    clock.close()
    for asked, index, elapsed in got:
        assert elapsed >= index / 200.0
        # ahead: exactly the tick asked for, unless it was a whole period overdue by then
        assert index == asked or (index > asked and elapsed >= (asked + 1) / 200.0)
    assert got[3][1] >= 6 and got[5][1] >= 9  # behind: the latest due tick instead


@pytest.mark.parametrize("timer", TIMERS)
@settings(max_examples=25, deadline=None)
@given(asked=st.lists(st.integers(-3, 40), min_size=1, max_size=8))
def test_any_sequence_of_waits_is_never_early_and_counts_what_it_skips(
    timer: str, asked: list[int]
) -> None:
    rate = 10_000.0  # short waits: the whole sequence takes at most a few milliseconds
    clock = RealTimeClock(rate, timer=timer)  # type: ignore[arg-type]
    got = asyncio.run(run_ticks(clock, asked))
    clock.close()
    jumped = 0
    for k, index, elapsed in got:
        assert elapsed >= index / rate
        assert index == k or (index > k and elapsed >= (k + 1) / rate)
        jumped += index - k
    assert clock.lateness().count == len(asked)
    assert clock.lateness().skipped == jumped


@pytest.mark.parametrize("timer", TIMERS)
def test_the_real_time_clock_skips_the_ticks_it_has_missed(timer: str) -> None:
    clock = RealTimeClock(100.0, timer=timer)  # type: ignore[arg-type]

    async def main() -> int:
        clock.start()
        time.sleep(0.055)  # a long stall of the loop
        return await clock.wait(0)

    assert asyncio.run(main()) >= 5
    assert clock.lateness().skipped >= 5
    clock.close()


@pytest.mark.parametrize("timer", TIMERS)
def test_start_again_makes_now_tick_zero(timer: str) -> None:
    clock = RealTimeClock(100.0, timer=timer)  # type: ignore[arg-type]

    async def main() -> list[tuple[int, int, float]]:
        await run_ticks(clock, [0, 1, 2])
        time.sleep(0.03)
        return await run_ticks(clock, [0, 1, 2])  # starts again

    again = asyncio.run(main())
    clock.close()
    for asked, index, elapsed in again:  # from the second start: 50 ms after the first
        assert elapsed >= index / 100.0
        assert index == asked or (index > asked and elapsed >= (asked + 1) / 100.0)


@pytest.mark.parametrize("timer", TIMERS)
def test_a_clock_made_in_one_loop_ticks_in_the_next(timer: str) -> None:
    clock = RealTimeClock(250.0, timer=timer)  # type: ignore[arg-type]
    first = asyncio.run(run_ticks(clock, list(range(5))))
    second = asyncio.run(run_ticks(clock, list(range(5))))
    clock.close()
    for _, index, elapsed in first + second:
        assert elapsed >= index / 250.0
    assert clock.lateness().count == 10


@pytest.mark.parametrize("timer", TIMERS)
def test_a_cancelled_wait_leaves_the_clock_usable(timer: str) -> None:
    """The timer armed for a wait that was cancelled fires with nobody waiting: harmless."""
    clock = RealTimeClock(50.0, timer=timer)  # type: ignore[arg-type]

    async def main() -> list[tuple[int, int, float]]:
        clock.start()
        with pytest.raises(TimeoutError):
            await asyncio.wait_for(clock.wait(2), 0.01)
        await asyncio.sleep(0.05)  # past tick 2's deadline: the fd fires unwatched
        return [(k, await clock.wait(k), time.perf_counter() - clock.t0) for k in (3, 4)]

    got = asyncio.run(main())
    clock.close()
    for asked, index, elapsed in got:
        assert elapsed >= index / 50.0
        assert index == asked or (index > asked and elapsed >= (asked + 1) / 50.0)


@pytest.mark.parametrize("timer", TIMERS)
def test_two_tasks_cannot_wait_on_one_clock(timer: str) -> None:
    clock = RealTimeClock(20.0, timer=timer)  # type: ignore[arg-type]

    async def main() -> None:
        clock.start()
        first = asyncio.create_task(clock.wait(1))
        await asyncio.sleep(0)
        with pytest.raises(RuntimeError, match="already being waited on"):
            await clock.wait(1)
        first.cancel()

    asyncio.run(main())
    clock.close()


@linux_only
def test_linux_clocks_wake_on_a_timer_fd_and_close_it() -> None:
    before = open_timer_fds()
    clocks = [RealTimeClock(1000.0) for _ in range(8)]
    assert {clock.timer for clock in clocks} == {"timerfd"}
    assert open_timer_fds() == before + 8
    for clock in clocks:
        asyncio.run(run_ticks(clock, [0, 1, 2]))
        clock.close()
        clock.close()  # closing twice is fine
    assert open_timer_fds() == before
    with pytest.raises(RuntimeError, match="closed"):
        asyncio.run(clocks[0].wait(0))


@linux_only
def test_a_clock_never_closed_releases_its_fd_when_collected() -> None:
    """Also from the loop: a stale fd number left in its selector would break the next one."""
    before = open_timer_fds()

    async def one_clock() -> list[tuple[int, int, float]]:
        clock = RealTimeClock(1000.0)
        return await run_ticks(clock, [0, 1])  # registered with this loop, then dropped

    async def main() -> None:
        for _ in range(3):  # the same fd number comes back each time
            assert len(await one_clock()) == 2
            assert open_timer_fds() == before

    asyncio.run(main())
    assert open_timer_fds() == before


def test_a_timer_fd_can_be_asked_for_and_an_unknown_timer_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown clock timer"):
        RealTimeClock(100.0, timer="spin")  # type: ignore[arg-type]
    if sys.platform.startswith("linux"):
        RealTimeClock(100.0, timer="timerfd").close()
    else:
        with pytest.raises(ValueError, match="no timer fd"):
            RealTimeClock(100.0, timer="timerfd")


@pytest.mark.parametrize("rate", [0.0, -5.0, 1e6])
def test_rates_out_of_bounds_are_refused(rate: float) -> None:
    with pytest.raises(ValueError, match="outside"):
        VirtualClock(rate)
    with pytest.raises(ValueError, match="outside"):
        RealTimeClock(rate)
