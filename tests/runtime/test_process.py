"""Modules in another process over ipc: the same barrier, the same messages, failures."""

from __future__ import annotations

import asyncio
import os
import subprocess
import sys
from pathlib import Path

import pytest
import zmq
import zmq.asyncio
from runtime_helpers import TESTS, Counter, Doubler, Log, LogEntry, finish, spawn

from reactive_gest.protocols import codec
from reactive_gest.protocols.messages import SystemEvent
from reactive_gest.runtime import (
    BrokerAddress,
    Endpoint,
    Engine,
    JoinFailed,
    Module,
    ModuleFailed,
    RealTimeClock,
    VirtualClock,
)
from reactive_gest.runtime.runner import ModuleRunner


def run_log(
    modules: list[Module], log: Log, broker: str | None = None, remote: tuple[str, ...] = ()
) -> list[LogEntry]:
    async def main() -> None:
        async with Engine(modules, VirtualClock(100.0), broker=broker, remote=remote) as e:
            await e.run(25)

    asyncio.run(main())
    return log.entries


def test_a_module_in_a_subprocess_gives_the_same_messages_as_embedded(ipc_dir: Path) -> None:
    log = Log()
    embedded = run_log([Counter("a", burst=2), Doubler("echo", "a"), Counter("b"), log], log)
    address = f"ipc://{ipc_dir}/bus"
    proc = spawn("make_doubler", address, ipc_dir)
    try:
        log = Log()
        spread = run_log([Counter("a", burst=2), Counter("b"), log], log, address, ("echo",))
    finally:
        code, err = finish(proc)
    assert code == 0, err
    assert spread == embedded
    assert any(entry[2] == "echo" for entry in spread)


def test_a_failing_module_in_a_subprocess_stops_the_engine_naming_it(ipc_dir: Path) -> None:
    address = f"ipc://{ipc_dir}/bus"
    proc = spawn("make_failing", address, ipc_dir)
    try:
        with pytest.raises(ModuleFailed) as info:
            run_log([Counter("a")], Log(), address, ("remote-faulty",))
    finally:
        code, err = finish(proc)
    assert info.value.module == "remote-faulty"
    assert "broken joint at tick 2" in info.value.detail
    assert code == 1 and "module 'remote-faulty' failed" in err


def test_a_missing_remote_module_is_named_when_joining_times_out(ipc_dir: Path) -> None:
    async def main() -> None:
        engine = Engine(
            [Counter("a")],
            VirtualClock(100.0),
            broker=f"ipc://{ipc_dir}/bus",
            remote=["ghost"],
            join_timeout=0.3,
        )
        async with engine:
            await engine.run(1)

    with pytest.raises(JoinFailed, match=r"did not join within 0\.3 s: ghost"):
        asyncio.run(main())


def test_a_module_process_without_a_broker_exits_with_a_clear_error(ipc_dir: Path) -> None:
    env = dict(os.environ, PYTHONPATH=str(TESTS))
    code = (
        "from reactive_gest.runtime import run_module_process\n"
        "from runtime_helpers import make_doubler\n"
        f"raise SystemExit(run_module_process(make_doubler, 'ipc://{ipc_dir}/none', "
        "join_timeout=0.3))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ipc_dir, env=env, capture_output=True, timeout=30
    )
    assert done.returncode == 1
    assert b"could not reach the broker" in done.stderr
    assert b"Traceback" not in done.stderr


def test_module_failures_are_published_on_the_system_topic(ipc_dir: Path) -> None:
    address = f"ipc://{ipc_dir}/bus"
    seen: list[SystemEvent] = []

    async def main() -> None:
        from runtime_helpers import Failing

        async with Engine(
            [Counter("a"), Failing("faulty", at=4)], VirtualClock(100.0), broker=address
        ) as engine:
            ctx = zmq.asyncio.Context()
            sub = ctx.socket(zmq.SUB)
            sub.setsockopt(zmq.LINGER, 0)
            sub.connect(engine.address.subscribe)
            sub.setsockopt(zmq.SUBSCRIBE, b"system")
            await asyncio.sleep(0.2)  # let the subscription reach the broker
            try:
                await engine.run(10)
            finally:
                while await sub.poll(500):
                    frames = await sub.recv_multipart()
                    seen.append(codec.decode_frames(frames[:3])[1])
                sub.close(linger=0)
                ctx.term()

    with pytest.raises(ModuleFailed):
        asyncio.run(main())
    assert [(e.kind, e.module) for e in seen] == [("module-failed", "faulty")]
    assert "broken joint at tick 4" in seen[0].detail and seen[0].t == 0.04


def test_a_module_that_is_not_a_member_is_refused_under_the_virtual_clock(ipc_dir: Path) -> None:
    address = f"ipc://{ipc_dir}/bus"

    async def main() -> None:
        async with Engine([Counter("a")], VirtualClock(100.0), broker=address) as engine:
            ctx = zmq.asyncio.Context()
            endpoint = Endpoint(ctx, BrokerAddress.parse(address), "intruder")
            try:
                joining = asyncio.ensure_future(
                    ModuleRunner(Counter("intruder"), endpoint, where=address).run()
                )
                while not joining.done():  # the engine answers while it runs
                    await engine.run(10)
                    await asyncio.sleep(0.001)
                await joining
            finally:
                endpoint.close()
                ctx.term()

    with pytest.raises(JoinFailed, match="'intruder' was refused: not a member"):
        asyncio.run(main())


def test_sigterm_stops_a_module_process_cleanly(ipc_dir: Path) -> None:
    address = f"ipc://{ipc_dir}/bus"
    proc = spawn("make_doubler", address, ipc_dir)
    try:

        async def main() -> list[SystemEvent]:
            engine = Engine([Counter("a")], RealTimeClock(100.0), broker=address, remote=["echo"])
            async with engine:
                await engine.run(10)
                proc.terminate()
                while not engine.coordinator.events:
                    await engine.run(5)
                return engine.coordinator.events

        events = asyncio.run(main())
    finally:
        code, err = finish(proc)
    assert code == 0, err
    assert [(e.kind, e.module) for e in events] == [("module-stopped", "echo")]
