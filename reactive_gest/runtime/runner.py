"""Runs one module on the bus: wire, join, start, the tick loop, stop.

The same runner serves a module in the engine's process and one in its own process.
Under the virtual clock it holds the barrier's module side: tick k waits until every
message published during tick k - 1 on its topics has arrived (the engine's `Tick`
message says how many per topic), then hands them over sorted by (publisher, seq).
"""

from __future__ import annotations

import asyncio
import time
from collections import Counter
from collections.abc import Awaitable
from typing import Any

from reactive_gest.protocols import control as ctl
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import SystemEvent, SystemKind

from .bus import Endpoint, Incoming
from .clock import Tick
from .errors import JoinFailed, ModuleFailed, Stalled
from .module import Module
from .wiring import wire

JOIN_INTERVAL = 0.05
MAX_PER_TICK = 1000
#: Seconds a runner waiting with no deadline goes between looks at a stop it was told of.
STOP_LOOK = 0.25
#: Seconds without a tick after which a runner under the real clock joins again.
LOST_AFTER = 3.0
#: Under the virtual clock's fast path, a runner that expects no message still looks at
#: its socket this often (in ticks), for a request to stop (and a sleeping module is
#: woken): with the coordinator's turns of the loop (`YIELD_EVERY`), 32.
CONTROL_EVERY = 32


class ModuleRunner:
    """Drive ``module`` through its life cycle on ``endpoint``."""

    def __init__(
        self,
        module: Module,
        endpoint: Endpoint,
        *,
        where: str,
        join_timeout: float = 10.0,
        idle_timeout: float | None = None,
        max_per_tick: int = MAX_PER_TICK,
    ) -> None:
        self.module, self.ep = module, endpoint
        self._where, self._join_timeout, self._idle = where, join_timeout, idle_timeout
        self._max_per_tick = max_per_tick
        self._subs = tuple(topics.check_topic(t) if t else t for t in module.topics())
        self._virtual = True
        self._rate = 1.0
        self._stall = 10.0
        self._inbox: dict[int, list[Incoming]] = {}
        self._pending: list[ctl.Tick] = []
        self._stopping = False
        self._backlog: list[Incoming] = []
        self._control = topics.control(module.name)
        self._wanted_cache: dict[str, bool] = {}
        self.skipped = 0
        self._release: asyncio.Event | None = None
        self._folded: Counter[str] | None = None
        self._failed = False
        self._done = -1
        self._stop_sent = False
        self._expected_of: tuple[ctl.Tick | None, int] = (None, 0)

    async def run(self) -> None:
        """The whole life; raises `ModuleFailed`, `JoinFailed` or `Stalled`."""
        try:
            await wire(
                self.ep,
                (*self._subs, topics.CLOCK, topics.control(self.module.name)),
                self._join_timeout,
                self._where,
            )
            welcome = await self._join()
            if not welcome.started and not await self._until_start():
                self.ep.publish(topics.JOIN, ctl.Left(src=self.module.name), count=False)
                return
            self.module.attach(self._publish)
            self.module.tick = Tick(-1, self._rate)
            await self._call("on_start", self.module.on_start())
            self._end_tick(-1)
            if self._release is not None:
                await self._release.wait()
                if self._failed:
                    return
            await self._loop()
            await self._call("on_stop", self.module.on_stop())
            self.ep.publish(topics.JOIN, ctl.Left(src=self.module.name), count=False)
        finally:
            self.module.attach(None)

    def _publish(self, topic: str, message: Any) -> bool:
        if topic.startswith(topics.CONTROL_PREFIX):
            raise ValueError(f"topic {topic!r} is reserved for the runtime")
        if self._virtual and self.ep.counted >= self._max_per_tick:
            raise RuntimeError(f"more than {self._max_per_tick} messages in one tick")
        return self.ep.publish(topic, message)

    async def _call(self, hook: str, work: Awaitable[None]) -> None:
        """Run a hook; a failure is published on ``system`` and raised naming the module."""
        try:
            await work
        except Exception as exc:
            raise self._hook_failed(hook, exc) from exc

    def _refused(self, inc: Incoming, exc: Exception) -> None:
        """Under the real clock a message that its module cannot take is dropped and said
        on ``system`` (``message-refused``): no message from the bus ends a service. (Under
        the virtual clock the engine's own modules are the only senders, and a failure
        there is a bug to stop at.)"""
        detail = f"on {inc.topic!r} from {inc.src or '?'}: {type(exc).__name__}: {exc}"
        self.ep.rejected += 1
        self.ep.last_error = detail
        self._say("message-refused", detail)

    def _hook_failed(self, hook: str, exc: Exception) -> ModuleFailed:
        """Say on ``system`` that ``hook`` failed; the error to raise (the tick's hooks
        catch it themselves: one coroutine less per call than `_call`)."""
        detail = f"{hook}: {type(exc).__name__}: {exc}"
        self._say("module-failed", detail)
        return ModuleFailed(self.module.name, detail)

    def _say(self, kind: SystemKind, detail: str) -> None:
        """This module's news on ``system`` (outside the barrier's counts)."""
        event = SystemEvent(
            kind=kind, module=self.module.name, t=max(self.module.tick.t, 0.0), detail=detail[:4000]
        )
        self.ep.publish(topics.SYSTEM, event, count=False)

    async def _join(self) -> ctl.Welcome:
        mine = topics.control(self.module.name)
        deadline = time.monotonic() + self._join_timeout
        join = ctl.Join(src=self.module.name, subscriptions=list(self._subs))
        while time.monotonic() < deadline and not self._stopping:
            self.ep.publish(topics.JOIN, join, count=False)
            batch = await self.ep.receive(timeout=JOIN_INTERVAL)
            for i, inc in enumerate(batch):
                if inc.topic == mine and isinstance(inc.message, ctl.Welcome):
                    self._backlog = batch[i + 1 :]
                    return self._welcomed(inc.message)
        raise JoinFailed(
            f"module {self.module.name!r}: no engine answered at {self._where} "
            f"within {self._join_timeout:g} s"
        )

    def _welcomed(self, w: ctl.Welcome) -> ctl.Welcome:
        if not w.accepted:
            raise JoinFailed(f"module {self.module.name!r} was refused: {w.reason}")
        self._virtual, self._rate, self._stall = w.clock == "virtual", w.rate_hz, w.stall_timeout
        self.module.virtual = self._virtual
        return w

    def request_stop(self) -> None:
        """Stop after the current hook (from a signal handler, say): ``on_stop``, then leave.
        It holds even when the broker is gone: the stop is noted here, and the Stop sent to
        oneself only wakes a receive under way sooner."""
        self._stopping = True
        self.ep.publish(topics.control(self.module.name), ctl.Stop(reason="requested"), count=False)
        self._stop_sent = True  # a driven tick looks at its socket at once, not in a while

    async def _until_start(self) -> bool:
        """Wait for the engine's start; False if told to stop first."""
        while not self._stopping:
            batch = await self._receive(None)
            for i, inc in enumerate(batch):
                if isinstance(inc.message, ctl.Start) and inc.topic == topics.CLOCK:
                    self._backlog = batch[i + 1 :]
                    return True
                if isinstance(inc.message, ctl.Stop) and self._is_control(inc.topic):
                    return False
        return False

    async def _receive(self, wait: float | None) -> list[Incoming]:
        if self._backlog:
            batch, self._backlog = self._backlog, []
            return batch
        timeout = self._idle if wait is None else wait
        if timeout is None:  # wait for ever, but look at a stop noted meanwhile
            while not (batch := await self.ep.receive(timeout=STOP_LOOK)):
                if self._stopping:
                    return []
            return batch
        batch = await self.ep.receive(timeout=timeout)
        if not batch and timeout is not None:
            raise Stalled(self._silence(timeout))
        return batch

    def _silence(self, waited: float) -> str:
        name = self.module.name
        if not self._pending:
            return f"module {name!r}: no word from the engine for {waited:g} s"
        k = self._pending[0].index
        have, want = len(self._inbox.get(k - 1, [])), self._expected(self._pending[0])
        return (
            f"module {name!r}: tick {k} still lacks messages from tick {k - 1} after "
            f"{waited:g} s ({have} of {want} arrived; a queue overflowed or a module died)"
        )

    async def _loop(self) -> None:
        while not self._stopping:
            if self._virtual:
                batch = await self._receive(self._stall if self._pending else None)
            else:
                batch = await self._receive_or_rejoin()
            for inc in batch:
                await self._take(inc)
            if self._virtual:
                while self._pending and self._ready(self._pending[0]):
                    await self._virtual_tick(self._pending.pop(0))
            elif self._pending:
                self.skipped += len(self._pending) - 1
                await self._run_tick(self._pending[-1].index)
                self._pending.clear()

    async def _receive_or_rejoin(self) -> list[Incoming]:
        """Under the real clock: what comes; after `LOST_AFTER` s without a word (the
        broker went away), join again, for as long as it takes (the sockets reconnect on
        their own when a broker comes back at the address)."""
        if self._backlog:
            return await self._receive(0)
        batch = await self.ep.receive(timeout=LOST_AFTER)
        while not batch and not self._stopping:
            try:
                await self._join()
            except JoinFailed:
                continue
            self._done = -1  # a new engine counts its ticks from 0
            batch, self._backlog = self._backlog, []
        return batch

    def park(self, release: asyncio.Event, folded: Counter[str]) -> None:
        """After its start, wait for ``release`` instead of looping: a driver steps it and
        takes its ends of tick, their counts added up in ``folded``."""
        self._release, self._folded = release, folded

    async def drive(self, tick: ctl.Tick) -> bool:
        """Run ``tick`` (handed over by a driver): under the virtual clock once every message
        of the tick before has arrived (awaited if missing), under the real clock with what
        has arrived; False if the module was asked to stop (it then needs its own loop)."""
        try:
            if (
                self._virtual
                and tick.index % CONTROL_EVERY
                and not (self._pending or self._backlog or self._stop_sent or self._stopping)
                and await self._driven_tick(tick)
            ):
                return True
            self._pending.append(tick)
            while True:
                batch, self._backlog = self._backlog, []
                batch += self._take_socket(tick)
                for inc in batch:
                    await self._take(inc)
                if self._stopping:
                    self._pending.remove(tick)
                    return False
                if not self._virtual:
                    self._pending.clear()
                    await self._run_tick(tick.index)
                    return True
                while self._pending and self._ready(self._pending[0]):
                    await self._virtual_tick(self._pending.pop(0))
                if self._done >= tick.index:
                    return True
                self._backlog = await self._receive(self._stall)
        except BaseException:
            self._failed = True
            raise

    def sleeps_through(self, tick: ctl.Tick) -> bool:
        """For a driver, under the virtual clock, at a tick that carries no message for
        anyone: whether the module sleeps through it (marked run, nothing called)."""
        if (
            self._pending
            or self._backlog
            or self._inbox
            or self._stop_sent
            or self._stopping
            or tick.index % CONTROL_EVERY == 0
        ):
            return False
        if self._asleep(tick.index):
            self._done = tick.index
            return True
        return False

    def _asleep(self, index: int) -> bool:
        """Whether the module wants no `on_tick` at tick ``index`` (`sleep_until`, or it
        takes no ticks); only a tick with nothing to hand it over may then be left out."""
        module = self.module
        return index < module.sleep_until or not module.receives_ticks

    async def _driven_tick(self, tick: ctl.Tick) -> bool:
        """The usual driven virtual tick (nothing pending, no look for a stop due): take
        the messages the counts say are missing and run it; False, the tick not run, when
        they are not all there (or too many, or a stop came): `drive`'s general way."""
        want = self._expected(tick)
        inbox = self._inbox.get(tick.index - 1)
        have = len(inbox) if inbox else 0
        if have < want:
            for inc in self.ep.take(want - have):
                await self._take(inc)
            inbox = self._inbox.get(tick.index - 1)
            have = len(inbox) if inbox else 0
        if have != want or self._stopping:
            return False
        if not want and self._asleep(tick.index):
            self._done = tick.index  # nothing to hand over, and no tick wanted
            return True
        await self._virtual_tick(tick)
        return True

    async def take_arrived(self) -> None:
        """Real clock, between two driven ticks: hand what has arrived to ``on_message``
        now rather than at the start of the next tick (as it would be then, in order)."""
        batch, self._backlog = self._backlog, []
        for inc in batch + self.ep.take_queued():
            await self._take(inc)

    def _take_socket(self, tick: ctl.Tick) -> list[Incoming]:
        """What a driven tick takes from the socket: all it holds under the real clock;
        under the virtual clock, the messages the tick's counts say are still missing
        (each look at a socket costs a system call or two in libzmq, for nothing most
        ticks), and every `CONTROL_EVERY` ticks (or after a stop of its own) whatever
        else is there, for a stop sent from elsewhere. Whatever else is there is taken
        at a later look, in the same order."""
        if not self._virtual or self._stop_sent:
            return self.ep.take_queued()
        missing = self._expected(tick) - len(self._inbox.get(tick.index - 1, ()))
        out = self.ep.take(missing) if missing > 0 else []
        if tick.index % CONTROL_EVERY == 0:
            out += self.ep.take_queued()
        return out

    @property
    def _driven(self) -> bool:
        return self._release is not None and not self._release.is_set()

    def _is_control(self, topic: str) -> bool:
        return topic == topics.CLOCK or topic == self._control

    def _wanted(self, topic: str) -> bool:
        """Whether a data topic is one of ours (cached: the rule runs once per topic)."""
        wanted = self._wanted_cache.get(topic)
        if wanted is None:
            wanted = not topic.startswith(topics.CONTROL_PREFIX) and topics.matches_any(
                self._subs, topic
            )
            if len(self._wanted_cache) < 4096:
                self._wanted_cache[topic] = wanted
        return wanted

    async def _take(self, inc: Incoming) -> None:
        if self._is_control(inc.topic):
            if isinstance(inc.message, ctl.Tick) and inc.topic == topics.CLOCK:
                # a driven runner gets its ticks from the driver; a tick already run (the
                # bus's copy of one a driver handed over before handing back) is old news
                if not self._driven and inc.message.index > self._done:
                    self._pending.append(inc.message)
            elif isinstance(inc.message, ctl.Stop):
                self._stopping = True
        elif not self._wanted(inc.topic):
            return
        elif not self._virtual:
            try:
                await self.module.on_message(inc.topic, inc.message)
            except Exception as exc:
                self._refused(inc, exc)
        elif inc.src:
            self._inbox.setdefault(inc.tick, []).append(inc)
        else:
            self.ep.rejected += 1
            self.ep.last_error = f"unstamped message on {inc.topic!r} under the virtual clock"

    def _expected(self, tick: ctl.Tick) -> int:
        """How many of tick ``tick.index - 1``'s messages are ours (once per tick)."""
        cached, n = self._expected_of
        if cached is not tick:
            known, n = self._wanted_cache, 0
            for topic, count in tick.counts.items():
                wanted = known.get(topic)
                if wanted is None:
                    wanted = self._wanted(topic)
                if wanted:
                    n += count
            self._expected_of = (tick, n)
        return n

    def _ready(self, tick: ctl.Tick) -> bool:
        have, want = len(self._inbox.get(tick.index - 1, [])), self._expected(tick)
        if have > want:
            raise Stalled(
                f"module {self.module.name!r}: {have} messages from tick "
                f"{tick.index - 1} but the engine counted {want}"
            )
        return have == want

    async def _virtual_tick(self, tick: ctl.Tick) -> None:
        self.ep.tick = tick.index
        self.module.tick = Tick(tick.index, self._rate)
        batch = self._inbox.pop(tick.index - 1, None)
        if batch:
            batch.sort(key=_stamp_order)
            module = self.module
            for inc in batch:
                try:
                    await module.on_message(inc.topic, inc.message)
                except Exception as exc:
                    raise self._hook_failed("on_message", exc) from exc
        await self._run_tick(tick.index)

    async def _run_tick(self, index: int) -> None:
        self.ep.tick = index
        if self.module.tick.index != index:
            self.module.tick = Tick(index, self._rate)
        if self.module.receives_ticks:
            try:
                await self.module.on_tick(self.module.tick)
            except Exception as exc:
                raise self._hook_failed("on_tick", exc) from exc
        self._done = index
        self._end_tick(index)

    def _end_tick(self, index: int) -> None:
        folded = self._folded
        if index >= 0 and folded is not None and self._driven:
            if self.ep.counts:
                folded.update(self.ep.take_counts())
            return
        end = ctl.TickEnd(src=self.module.name, index=index, counts=self.ep.take_counts())
        self.ep.publish(topics.TICK_END, end, count=False)


def _stamp_order(inc: Incoming) -> tuple[str, int]:
    """The barrier's order of one tick's messages: by publisher, then sequence number."""
    return (inc.src, inc.seq)
