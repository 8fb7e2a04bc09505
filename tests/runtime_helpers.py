"""Small real modules for the runtime's tests: counters, echoes, loggers, failures."""

from __future__ import annotations

import asyncio
import os
import random
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np

from reactive_gest.protocols.messages import ChainState
from reactive_gest.runtime import Module, Tick

LogEntry = tuple[int, str, str, int, tuple[float, ...]]


def state(chain: str, tick: Tick, values: Any) -> ChainState:
    return ChainState(chain=chain, t=max(tick.t, 0.0), seq=tick.index, q=np.asarray(values, float))


class Counter(Module):
    """Publishes its tick index on ``state.<name>`` every tick; ``jitter`` s of real delay
    at random before publishing shuffles the arrival order between publishers."""

    def __init__(self, name: str, jitter: float = 0.0, burst: int = 1) -> None:
        super().__init__(name)
        self.jitter, self.burst = jitter, burst
        self._rng = random.Random()

    async def on_start(self) -> None:
        self.publish(f"state.{self.name}", state(self.name, self.tick, [-1.0]))

    async def on_tick(self, tick: Tick) -> None:
        for i in range(self.burst):
            if self.jitter:
                await asyncio.sleep(self._rng.uniform(0.0, self.jitter))
            self.publish(f"state.{self.name}", state(self.name, tick, [tick.index, i]))


class Doubler(Module):
    """Answers every ``state.<source>`` message with its values doubled on ``state.<name>``."""

    receives_ticks = False

    def __init__(self, name: str, source: str) -> None:
        super().__init__(name)
        self.source = source

    def topics(self) -> tuple[str, ...]:
        return (f"state.{self.source}",)

    async def on_message(self, topic: str, message: Any) -> None:
        values = [*(2.0 * message.q), self.tick.index]
        self.publish(f"state.{self.name}", state(self.name, self.tick, values))


class Log(Module):
    """Records every message on ``state`` with the tick at which it was handed over."""

    subscriptions = ("state",)

    def __init__(self, name: str = "log") -> None:
        super().__init__(name)
        self.entries: list[LogEntry] = []
        self.ticks_seen: list[int] = []
        self.stopped = False

    async def on_tick(self, tick: Tick) -> None:
        self.ticks_seen.append(tick.index)

    async def on_message(self, topic: str, message: Any) -> None:
        q = tuple(float(x) for x in message.q)
        self.entries.append((self.tick.index, topic, message.chain, message.seq, q))

    async def on_stop(self) -> None:
        self.stopped = True


class Failing(Module):
    """Raises at tick ``at``."""

    def __init__(self, name: str = "faulty", at: int = 3) -> None:
        super().__init__(name)
        self.at = at

    async def on_tick(self, tick: Tick) -> None:
        if tick.index == self.at:
            raise ValueError(f"broken joint at tick {tick.index}")


def make_doubler() -> Module:
    """The factory a subprocess runs: doubles ``state.a`` onto ``state.echo``."""
    return Doubler("echo", "a")


def make_failing() -> Module:
    return Failing("remote-faulty", at=2)


TESTS = Path(__file__).resolve().parent


def spawn(factory: str, address: str, cwd: Path) -> subprocess.Popen[bytes]:
    """``python -m reactive_gest.runtime.process`` with the test helpers importable."""
    env = dict(os.environ, PYTHONPATH=str(TESTS))
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "reactive_gest.runtime.process",
            f"runtime_helpers:{factory}",
            address,
        ],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )


def finish(proc: subprocess.Popen[bytes]) -> tuple[int, str]:
    try:
        _, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err.decode()
