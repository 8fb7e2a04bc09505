"""The engine's side of the clock: membership, ticks and the barrier's counting.

Under the virtual clock, tick k is announced only when every member has reported the
end of tick k - 1, and the announcement carries how many messages each topic carried
during tick k - 1, so each module knows how many to wait for. Under the real clock,
ticks go out on time and the ends of ticks only serve as signs of life.
"""

from __future__ import annotations

import asyncio
import math
import time
from collections import Counter
from collections.abc import Callable, Set

from reactive_gest.protocols import control as ctl
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import SystemEvent, SystemKind

from .bus import Endpoint, Incoming
from .clock import Clock
from .driver import LocalDriver
from .errors import JoinFailed, ModuleFailed, Stalled
from .wiring import wire

ENGINE = "engine"
#: Seconds between two ``overrun`` reports at most.
OVERRUN_EVERY = 1.0
#: Under the virtual clock's fast path, the ticks run between two turns of the event loop
#: (a tick there takes a fifth of a millisecond, so a turn comes every 6-7 ms; a turn
#: and the look at the engine's socket cost about 15 us: 8 ticks gave 204 us a tick on
#: the long phrase, 16 gave 200, 32 gave 193).
YIELD_EVERY = 32


class Coordinator:
    """Welcomes the ``members``, starts them, drives the clock and stops them."""

    def __init__(
        self,
        endpoint: Endpoint,
        clock: Clock,
        members: set[str],
        *,
        where: str,
        stall_timeout: float = 10.0,
        liveness: float = 2.0,
    ) -> None:
        self.ep, self.clock, self.where = endpoint, clock, where
        self.members = set(members)
        self._missed, self._overrun_said = 0, -math.inf
        self.stall_timeout, self.liveness = stall_timeout, liveness
        self.virtual = clock.kind == "virtual"
        self.next_index = 0
        self.started = False
        self.stopping = False
        self.stop_requested = False
        self._counts: Counter[str] = Counter()
        self._ended: set[str] = set()
        #: The members a driver stepped through the tick under way.
        self._stepped: Set[str] = frozenset()
        self._seen: dict[str, float] = {}
        self._left: set[str] = set()
        self.events: list[SystemEvent] = []
        #: Set by the engine when every member is local (the virtual clock's fast path).
        self.driver: LocalDriver | None = None

    async def wire(self, timeout: float) -> None:
        await wire(self.ep, (topics.JOIN, topics.TICK_END, topics.SYSTEM), timeout, self.where)

    async def gather(self, timeout: float) -> None:
        """Wait until every member has joined; `JoinFailed` names the missing ones."""
        joined: set[str] = set()
        deadline = time.monotonic() + timeout
        while joined < self.members:
            left = deadline - time.monotonic()
            if left <= 0:
                missing = ", ".join(sorted(self.members - joined))
                raise JoinFailed(f"modules did not join within {timeout:g} s: {missing}")
            for inc in await self.ep.receive(timeout=left):
                if isinstance(inc.message, ctl.Join) and self._welcome(inc.message):
                    joined.add(inc.message.src)
                self._watch(inc)

    async def start(self) -> None:
        """Run every member's ``on_start``; their messages make up tick -1."""
        self.ep.publish(topics.CLOCK, ctl.Start(), count=False)
        self.started = True
        await self._collect(-1)
        self.clock.start()

    async def run(self, ticks: int, until: Callable[[], bool] | None = None) -> int:
        """Advance ``ticks`` ticks (as fast as allowed, or on time under the real clock),
        or fewer: up to the first tick after which ``until()`` is true; the ticks run."""
        rate, virtual = self.clock.rate_hz, self.virtual
        for done in range(ticks):
            if self.stop_requested:
                return done
            index = await self.clock.wait(self.next_index)
            if index > self.next_index:
                self._overrun(index)
            if self.ep.counts:
                self._counts.update(self.ep.take_counts())
            tick = ctl.Tick(index=index, t=index / rate, counts=dict(self._counts))
            self._counts.clear()
            driver = self.driver if self.driver is not None and self.driver.active else None
            # a driver hands the tick to its runners; the bus carries it to the others
            remote = driver is None or not self.members <= driver.names
            if remote:
                self.ep.publish(topics.CLOCK, tick, count=False)
            self.ep.tick = index
            self.next_index = index + 1
            if driver is not None:
                await self._drive(driver, tick, remote)
            if virtual:
                if not (index % YIELD_EVERY and self._stepped >= self.members):
                    await self._collect(index)  # else every member was stepped: see there
                self._stepped = frozenset()
            else:
                await self._drain()
            if until is not None and until():
                return done + 1
        return ticks

    def _overrun(self, index: int) -> None:
        """Ticks were missed (the loop was late): say so on ``system``, at most once a
        second (the count covers every tick missed since the last report)."""
        self._missed += index - self.next_index
        now = time.monotonic()
        if now - self._overrun_said >= OVERRUN_EVERY:
            missed, self._missed, self._overrun_said = self._missed, 0, now
            self._report("overrun", ENGINE, f"{missed} ticks missed: the loop ran late")

    async def _drive(self, driver: LocalDriver, tick: ctl.Tick, remote: bool) -> None:
        """Let ``driver`` run ``tick`` on the local members and take their ends of tick."""
        if self.virtual and tick.index % YIELD_EVERY == 0:
            await asyncio.sleep(0)  # the loop stays responsive (taps, signals)
        done = await driver.tick(tick, pump=remote)
        if driver.counts:
            self._counts.update(driver.take_counts())
        if not done and not remote:  # handed back part way: the rest need the bus's tick
            self.ep.publish(topics.CLOCK, tick, count=False)
        if not self.virtual or tick.index % YIELD_EVERY == 0:  # only liveness reads it
            now = time.monotonic()
            for name in driver.stepped & self.members:
                self._seen[name] = now
        self._stepped = driver.stepped

    async def stop(self, timeout: float = 5.0) -> None:
        """Ask every member to stop and wait until they have left (or ``timeout`` s)."""
        self.ep.publish(topics.CLOCK, ctl.Stop(), count=False)
        self.stopping = True
        if self.driver is not None:
            self.driver.hand_back()
        waiting = set(self.members)
        deadline = time.monotonic() + timeout
        while not waiting <= self._left and time.monotonic() < deadline:
            for inc in await self.ep.receive(timeout=max(deadline - time.monotonic(), 0.0)):
                self._watch(inc)

    def _welcome(self, join: ctl.Join) -> bool:
        accepted = join.src in self.members or not self.virtual
        fresh = join.src not in self.members
        reason = "" if accepted else "not a member of this virtual-clock engine"
        if accepted and join.src not in self.members:
            self.members.add(join.src)
        welcome = ctl.Welcome(
            src=join.src,
            accepted=accepted,
            clock=self.clock.kind,
            rate_hz=self.clock.rate_hz,
            stall_timeout=self.stall_timeout,
            started=self.started,
            reason=reason,
        )
        self.ep.publish(topics.control(join.src), welcome, count=False)
        if accepted:
            if self.started and (fresh or join.src not in self._seen):
                self._report("module-joined", join.src, "joined a running engine")
            self._seen[join.src] = time.monotonic()
            self._left.discard(join.src)
        return accepted

    async def _collect(self, index: int) -> None:
        """Wait for every member's end of tick ``index``, adding up their counts. (When a
        driver stepped every member, `run` comes here only every `YIELD_EVERY` ticks:
        joins and news wait a few ticks.)"""
        self._ended = self.members & self._stepped  # a set: `_watch` adds to it
        self._stepped = frozenset()
        for inc in self.ep.take_queued():
            self._watch(inc, index)
        while self._ended < self.members:
            batch = await self.ep.receive(timeout=self.stall_timeout)
            if not batch:
                missing = ", ".join(sorted(self.members - self._ended))
                raise Stalled(
                    f"tick {index}: no end of tick from {missing} within {self.stall_timeout:g} s"
                )
            for inc in batch:
                self._watch(inc, index)

    async def _drain(self) -> None:
        """Real clock: take what has arrived without waiting, and notice silent members."""
        while batch := await self.ep.receive(timeout=0):
            for inc in batch:
                self._watch(inc)
        now = time.monotonic()
        for name in sorted(self.members):
            if now - self._seen.get(name, now) > self.liveness:
                self.members.discard(name)
                self._seen.pop(name, None)
                self._report("module-died", name, f"silent for more than {self.liveness:g} s")

    def _watch(self, inc: Incoming, index: int | None = None) -> None:
        msg = inc.message
        if isinstance(msg, ctl.TickEnd) and msg.src in self.members:
            self._seen[msg.src] = time.monotonic()
            if index is not None and msg.index == index:
                self._ended.add(msg.src)
                self._counts.update(msg.counts)
        elif isinstance(msg, ctl.Join) and self.started:
            self._welcome(msg)
        elif isinstance(msg, ctl.Left):
            self._left.add(msg.src)
            if not self.stopping and msg.src in self.members:
                self.members.discard(msg.src)
                self._seen.pop(msg.src, None)
                self._report("module-stopped", msg.src, msg.error)
        elif isinstance(msg, SystemEvent) and msg.kind == "module-failed":
            if msg.module in self.members and self.virtual:
                raise ModuleFailed(msg.module, msg.detail)
            self.members.discard(msg.module)
            self._seen.pop(msg.module, None)
            self.events.append(msg)

    def _report(self, kind: SystemKind, module: str, detail: str) -> None:
        event = SystemEvent(
            kind=kind,
            module=module,
            detail=detail,
            t=max(self.next_index - 1, 0) / self.clock.rate_hz,
        )
        self.events.append(event)
        self.ep.publish(topics.SYSTEM, event, count=False)
