"""The engine in one process: life cycle, the virtual-clock barrier, failures."""

from __future__ import annotations

import asyncio
from typing import Any

import numpy as np
import pytest
from runtime_helpers import Counter, Doubler, Failing, Log, LogEntry

from reactive_gest.protocols import control as ctl
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import ChainState
from reactive_gest.runtime import (
    Engine,
    Module,
    ModuleFailed,
    RealTimeClock,
    Tick,
    VirtualClock,
)
from reactive_gest.runtime.runner import CONTROL_EVERY


def scenario(ticks: int = 30, jitter: float = 0.0, fast_path: bool = True) -> list[LogEntry]:
    """Three counters, a doubler answering one of them, and a log of everything."""
    log = Log()
    modules: list[Module] = [
        Counter("c", jitter=jitter),
        Counter("a", jitter=jitter, burst=2),
        Doubler("echo", "a"),
        Counter("b", jitter=jitter),
        log,
    ]

    async def main() -> None:
        async with Engine(modules, VirtualClock(100.0), fast_path=fast_path) as engine:
            assert (engine.coordinator.driver is not None) == fast_path
            await engine.run(ticks)

    asyncio.run(main())
    assert log.stopped
    return log.entries


def test_virtual_runs_of_the_same_modules_give_identical_message_logs() -> None:
    first = scenario(jitter=0.002)
    for _ in range(2):
        assert scenario(jitter=0.002) == first


def test_the_fast_path_and_the_general_barrier_give_the_same_message_log() -> None:
    assert scenario(jitter=0.002) == scenario(jitter=0.002, fast_path=False)


def test_messages_of_a_tick_arrive_sorted_by_publisher_before_the_next_tick() -> None:
    entries = scenario(ticks=5)
    at_tick_3 = [e for e in entries if e[0] == 3]
    # everything published during tick 2 (and only that), ordered by publisher then seq
    assert [(e[2], e[4]) for e in at_tick_3] == [
        ("a", (2.0, 0.0)),
        ("a", (2.0, 1.0)),
        ("b", (2.0, 0.0)),
        ("c", (2.0, 0.0)),
        # the doubler's answers (2 x, tick index) to tick 1's messages, sent during tick 2
        ("echo", (2.0, 0.0, 2.0)),
        ("echo", (2.0, 2.0, 2.0)),
    ]


def test_messages_published_in_on_start_arrive_before_tick_zero() -> None:
    entries = scenario(ticks=2)
    assert [(e[0], e[2], e[4]) for e in entries if e[0] == 0] == [
        (0, "a", (-1.0,)),
        (0, "b", (-1.0,)),
        (0, "c", (-1.0,)),
    ]


def test_every_module_sees_every_tick_once_in_order() -> None:
    log = Log()

    async def main() -> None:
        async with Engine([log, Counter("a")], VirtualClock(50.0)) as engine:
            await engine.run(7)
            await engine.run(3)
            assert engine.tick == 10

    asyncio.run(main())
    assert log.ticks_seen == list(range(10))


def test_a_failing_module_stops_the_engine_with_its_name_and_reason() -> None:
    async def main() -> None:
        async with Engine([Counter("a"), Failing("faulty", at=3), Log()], VirtualClock(100.0)) as e:
            await e.run(10)

    with pytest.raises(ModuleFailed) as info:
        asyncio.run(main())
    assert info.value.module == "faulty"
    assert "on_tick: ValueError: broken joint at tick 3" in str(info.value)


class _FailingFrom(Failing):
    """Raises at the first tick from ``at`` on (the real clock may skip tick ``at``)."""

    async def on_tick(self, tick: Tick) -> None:
        if tick.index >= self.at:
            raise ValueError("broken joint")


def test_a_failing_module_stops_a_real_time_engine_too_where_a_driver_steps_it() -> None:
    async def main() -> None:
        clock = RealTimeClock(200.0)
        async with Engine([Counter("a"), _FailingFrom("faulty", at=3), Log()], clock) as e:
            assert e.coordinator.driver is not None
            await e.run(10)

    with pytest.raises(ModuleFailed) as info:
        asyncio.run(main())
    assert info.value.module == "faulty"
    assert "on_tick: ValueError: broken joint" in str(info.value)


def test_a_module_flooding_one_tick_is_stopped_with_a_clear_error() -> None:
    async def main() -> None:
        async with Engine([Counter("flood", burst=1500)], VirtualClock(100.0)) as e:
            await e.run(2)

    with pytest.raises(ModuleFailed, match="more than 1000 messages in one tick"):
        asyncio.run(main())


def test_duplicate_module_names_are_refused() -> None:
    with pytest.raises(ValueError, match="unique: a"):
        Engine([Counter("a"), Counter("a")], VirtualClock(100.0))


def test_reserved_module_names_are_refused() -> None:
    with pytest.raises(ValueError, match="reserved"):
        Counter("engine")


class Stamps(Module):
    """Records the tick indices and times the real-time clock hands it."""

    def __init__(self) -> None:
        super().__init__("stamps")
        self.ticks: list[Tick] = []

    async def on_tick(self, tick: Tick) -> None:
        self.ticks.append(tick)


def test_the_real_time_clock_drives_the_same_modules_and_delivers_their_messages() -> None:
    log, stamps = Log(), Stamps()

    async def main() -> None:
        async with Engine(
            [Counter("a"), Doubler("echo", "a"), log, stamps], RealTimeClock(200.0)
        ) as engine:
            await engine.run(20)
            await asyncio.sleep(0.05)  # let the last answers arrive

    asyncio.run(main())
    indices = [t.index for t in stamps.ticks]
    assert indices == sorted(set(indices)) and indices[-1] >= 19
    assert all(t.t == t.index / 200.0 for t in stamps.ticks)
    seen = {(e[2], e[3]) for e in log.entries}
    assert {("a", i) for i in indices} <= seen
    assert any(chain == "echo" for chain, _ in seen)


class FailsIn(Module):
    """Raises in the named hook."""

    subscriptions = ("state",)

    def __init__(self, hook: str) -> None:
        super().__init__(f"fails-in-{hook.replace('_', '-')}")
        self.hook = hook

    async def on_start(self) -> None:
        if self.hook == "on_start":
            raise RuntimeError("no avatar file")

    async def on_message(self, topic: str, message: object) -> None:
        if self.hook == "on_message":
            raise KeyError("unknown chain")


@pytest.mark.parametrize("hook", ["on_start", "on_message"])
def test_a_failure_in_any_hook_names_the_module_and_the_hook(hook: str) -> None:
    async def main() -> None:
        async with Engine([Counter("a"), FailsIn(hook)], VirtualClock(100.0)) as e:
            await e.run(5)

    with pytest.raises(ModuleFailed, match=f"module 'fails-in-.*' failed: {hook}: "):
        asyncio.run(main())


def test_messages_the_engine_publishes_are_delivered_at_the_next_tick() -> None:
    log = Log()

    async def main() -> None:
        async with Engine([log], VirtualClock(100.0)) as engine:
            await engine.run(3)
            engine.publish("state.driver", ChainState(chain="driver", t=0.0, seq=7, q=np.ones(1)))
            await engine.run(2)

    asyncio.run(main())
    assert log.entries == [(3, "state.driver", "driver", 7, (1.0,))]


def test_stop_soon_ends_a_long_real_time_run_cleanly() -> None:
    log = Log()

    async def main() -> int:
        async with Engine([Counter("a"), log], RealTimeClock(100.0)) as engine:
            asyncio.get_running_loop().call_later(0.2, engine.stop_soon)
            await engine.run(10**9)
            return engine.tick

    ticks = asyncio.run(main())
    assert 5 <= ticks < 10**9 and log.stopped


@pytest.mark.parametrize("fast_path", [True, False])
def test_a_stop_sent_to_a_module_from_elsewhere_is_heard_within_a_few_ticks(
    fast_path: bool,
) -> None:
    """The fast path reads a quiet module's socket only every CONTROL_EVERY ticks: a stop
    another endpoint sends it still takes effect within that many."""
    modules: list[Module] = [Counter("a"), Counter("b"), Log()]

    async def main() -> list[str]:
        async with Engine(modules, VirtualClock(100.0), fast_path=fast_path) as engine:
            await engine.run(3)
            engine.publish(topics.control("b"), ctl.Stop(reason="told"))
            await engine.run(CONTROL_EVERY + 1)
            return [e.kind + " " + e.module for e in engine.coordinator.events]

    assert asyncio.run(main()) == ["module-stopped b"]


@pytest.mark.parametrize("fast_path", [True, False])
def test_a_module_that_stops_mid_run_leaves_and_the_others_go_on(fast_path: bool) -> None:
    log = Log()
    modules: list[Module] = [Counter("a"), Counter("b"), log]

    async def main() -> list[str]:
        async with Engine(modules, VirtualClock(100.0), fast_path=fast_path) as engine:
            await engine.run(3)
            engine.runners[1].request_stop()  # "b"
            await engine.run(3)
            return [e.kind + " " + e.module for e in engine.coordinator.events]

    assert asyncio.run(main()) == ["module-stopped b"]
    ticks = sorted({(e[0], e[2]) for e in log.entries})
    # b's messages of the first ticks arrive; a's arrive throughout
    assert [t for t, src in ticks if src == "a"] == [0, 1, 2, 3, 4, 5]
    assert max(t for t, src in ticks if src == "b") <= 4


class _Sleeper(Module):
    """Sleeps 5 ticks after each tick it is given; notes the ticks and the messages."""

    subscriptions = ("state.c",)

    def __init__(self) -> None:
        super().__init__("sleeper")
        self.ticks: list[int] = []
        self.heard: list[int] = []

    async def on_message(self, topic: str, message: Any) -> None:
        self.heard.append(self.tick.index)

    async def on_tick(self, tick: Tick) -> None:
        self.ticks.append(tick.index)
        self.sleep_until = tick.index + 5


class _Sometimes(Counter):
    async def on_tick(self, tick: Tick) -> None:
        if tick.index in (11, 12, 30):
            await super().on_tick(tick)


@pytest.mark.parametrize("fast_path", [True, False])
def test_a_sleeping_module_is_woken_by_its_tick_or_a_message(fast_path: bool) -> None:
    sleeper = _Sleeper()

    async def main() -> None:
        modules = [sleeper, _Sometimes("c")]
        async with Engine(modules, VirtualClock(100.0), fast_path=fast_path) as engine:
            await engine.run(40)

    asyncio.run(main())
    assert sleeper.heard == [0, 12, 13, 31]  # on_start's message, then a tick late each
    if not fast_path:  # the general barrier ticks everyone, asleep or not
        assert sleeper.ticks == list(range(40))
        return
    # left out: the ticks before each wake-up, but never one a stop look falls on
    woken = {0, 12, 13, 31} | set(range(0, 40, CONTROL_EVERY))
    expected, due = [], 0
    for k in range(40):
        if k >= due or k in woken:
            expected.append(k)
            due = k + 5
    assert sleeper.ticks == expected


def test_run_until_stops_after_the_first_tick_its_condition_holds() -> None:
    log = Log()

    async def main() -> tuple[int, int]:
        async with Engine([log, Counter("a")], VirtualClock(50.0)) as engine:
            ran = await engine.run(100, until=lambda: len(log.ticks_seen) >= 7)
            again = await engine.run(3, until=lambda: False)
            return ran, again

    assert asyncio.run(main()) == (7, 3)
    assert log.ticks_seen == list(range(10))
