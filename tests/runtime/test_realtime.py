"""The real-time clock with a module in another process: join, silence, rejoin; taps."""

from __future__ import annotations

import asyncio
from pathlib import Path

from runtime_helpers import Counter, Log, finish, spawn

from reactive_gest.protocols.messages import SystemEvent
from reactive_gest.runtime import Engine, RealTimeClock, VirtualClock


def test_a_killed_module_process_is_reported_and_a_restarted_one_rejoins(ipc_dir: Path) -> None:
    address = f"ipc://{ipc_dir}/bus"
    log = Log()
    first = spawn("make_doubler", address, ipc_dir)
    second = None
    try:

        async def main() -> list[SystemEvent]:
            engine = Engine(
                [Counter("a"), log], RealTimeClock(100.0), broker=address, remote=["echo"]
            )
            async with engine, engine.tap("system") as system:
                await engine.run(30)
                first.kill()
                died = None
                while died is None:  # the silence is noticed after 0.5 s
                    await engine.run(10)
                    got = await system.get(timeout=0.0)
                    died = got.message if got is not None else None
                nonlocal second
                second = spawn("make_doubler", address, ipc_dir)
                before = len(log.entries)
                while not any(e[2] == "echo" for e in log.entries[before:]):
                    await engine.run(10)
                return engine.coordinator.events

        events = asyncio.run(main())
    finally:
        finish(first)
        code, err = finish(second) if second is not None else (0, "")
    assert [(e.kind, e.module) for e in events] == [
        ("module-died", "echo"),
        ("module-joined", "echo"),
    ]
    assert code == 0, err


def test_a_tap_sees_what_modules_publish_without_taking_part_in_the_barrier() -> None:
    async def main() -> list[tuple[str, int]]:
        engine = Engine([Counter("a"), Counter("b")], VirtualClock(100.0))
        async with engine, engine.tap("state.a") as tap:
            await engine.run(5)
            got = []
            while (inc := await tap.get(timeout=0.3)) is not None:
                got.append((inc.topic, inc.message.seq))
            return got

    assert asyncio.run(main()) == [("state.a", k) for k in range(5)]
