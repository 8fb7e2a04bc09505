"""Clocks: the same ticks under both; the real-time clock is never early and skips when late."""

from __future__ import annotations

import asyncio
import time

import pytest
from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.runtime import RealTimeClock, Tick, VirtualClock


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


def test_the_real_time_clock_never_returns_before_a_deadline() -> None:
    clock = RealTimeClock(500.0)

    async def main() -> list[tuple[int, float]]:
        clock.start()
        t0 = time.perf_counter()
        out = []
        k = 0
        for _ in range(30):
            k = await clock.wait(k)
            out.append((k, time.perf_counter() - t0))
            k += 1
        return out

    for index, elapsed in asyncio.run(main()):
        assert elapsed >= index / 500.0 - 1e-4
    assert clock.lateness().count == 30


def test_the_real_time_clock_skips_the_ticks_it_has_missed() -> None:
    clock = RealTimeClock(100.0)

    async def main() -> int:
        clock.start()
        time.sleep(0.055)  # a long stall of the loop
        return await clock.wait(0)

    assert asyncio.run(main()) >= 5
    assert clock.lateness().skipped >= 5


@pytest.mark.parametrize("rate", [0.0, -5.0, 1e6])
def test_rates_out_of_bounds_are_refused(rate: float) -> None:
    with pytest.raises(ValueError, match="outside"):
        VirtualClock(rate)
