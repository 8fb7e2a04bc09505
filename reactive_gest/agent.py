"""The Python API for an agent in the same process: the live service in your asyncio loop.

    async with Engine(lexicon=["signs/"]) as engine:
        handle = await engine.perform(id="Thank you")     # or perform(qsl=text)
        print(handle.estimates)
        await handle.started
        await handle.wait()   # PerformanceInterrupted, ...Cancelled, ...Failed if not played

The engine runs as a task of the caller's loop (the real-time clock sleeps between ticks,
so the loop stays free); commands go straight to the gateway, with the same replies and
errors as over the wire. Pass ``bind`` to also serve wire clients and viewers.
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import AsyncIterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import Any, TypeVar

from .avatar import Side, load_avatar
from .modules.service import Addresses, Service
from .protocols.messages import (
    Accepted,
    Bml,
    Diagnostic,
    ErrorReply,
    Estimate,
    EstimateRequest,
    Event,
    Feedback,
    Interrupt,
    Load,
    Mode,
    Perform,
    Place,
    Reply,
    Status,
    StatusReply,
    SystemEvent,
    TextFormat,
)
from .qsl.loading import QSL_SUFFIX, lexicon_files
from .runtime.clock import Clock, RealTimeClock

#: Events an `events()` iterator holds for a slow reader before dropping the oldest.
EVENT_BUFFER = 10_000
#: Requests whose feedback is kept until their handle exists.
EARLY_KEPT = 64
#: Ticks per second of the engine's real-time clock unless told otherwise.
DEFAULT_RATE = 100.0


class CommandError(Exception):
    """A command was refused; ``reply`` says why, ``diagnostics`` hold the QSL positions."""

    def __init__(self, reply: ErrorReply) -> None:
        self.reply = reply
        self.diagnostics: list[Diagnostic] = list(reply.diagnostics)
        text = "\n".join(d.text or d.message for d in reply.diagnostics) or reply.reason
        super().__init__(text)


class PerformanceError(Exception):
    """A performance that was accepted did not play through: `Handle.wait` raises it.
    ``detail`` is what its last event said, ``t`` when it ended (engine clock)."""

    def __init__(self, handle: Handle, detail: str, t: float) -> None:
        self.handle, self.detail, self.t = handle, detail, t
        super().__init__(f"{handle.root!r} (request {handle.request_id}): {detail} at {t:.3f} s")


class PerformanceInterrupted(PerformanceError):
    """It was playing when an interrupt (or a `now` performance) ended it."""


class PerformanceCancelled(PerformanceError):
    """It was queued and dropped before it started."""


class PerformanceFailed(PerformanceError):
    """The engine could not play it (its `error` event, e.g. a chain lost on the way)."""


_ENDINGS: dict[str, type[PerformanceError]] = {
    "interrupted": PerformanceInterrupted,
    "cancelled": PerformanceCancelled,
}


@dataclass
class Handle:
    """One accepted performance: its id, estimates, and futures for its start and end."""

    request_id: int
    root: str
    estimates: list[Estimate]
    started: asyncio.Future[float]
    ended: asyncio.Future[float]
    events: list[Event] = field(default_factory=list)
    #: a BML block's feedback messages (XML elements), in the order they came
    feedback: list[str] = field(default_factory=list)
    _news: asyncio.Event = field(default_factory=asyncio.Event, repr=False)

    async def feedback_messages(self) -> AsyncIterator[str]:
        """A BML block's feedback as it comes, until the performance has ended (its
        ``blockProgress`` end is the last)."""
        said = 0
        while True:
            if said < len(self.feedback):
                said += 1
                yield self.feedback[said - 1]
            elif self.ended.done():
                return
            else:
                self._news.clear()
                news = asyncio.ensure_future(self._news.wait())
                waits: set[asyncio.Future[Any]] = {news, self.ended}
                await asyncio.wait(waits, return_when="FIRST_COMPLETED")
                news.cancel()

    @property
    def cancelled(self) -> bool:
        """Whether it ended without playing through (interrupted or dropped)."""
        last = self._last()
        return last is not None and last.detail in ("interrupted", "cancelled")

    async def wait(self) -> float:
        """When it ended (engine clock), once it has played through; else the
        `PerformanceError` that says how it ended instead. (`ended` resolves with the
        time of the end whatever happened.)"""
        t = await self.ended
        last = self._last()
        if last is not None and last.kind == "error":
            raise PerformanceFailed(self, last.detail or "error", t)
        if last is not None and last.detail in _ENDINGS:
            raise _ENDINGS[last.detail](self, last.detail, t)
        return t

    def _last(self) -> Event | None:
        return next((e for e in reversed(self.events) if e.key == self.root), None)


class Engine:
    """The live engine of one avatar, as an async context manager."""

    def __init__(
        self,
        lexicon: Sequence[str | Path] = (),
        *,
        rate: float | None = None,
        clock: Clock | None = None,
        bind: str | None = None,
        curve_keys: str | Path | None = None,
        height: float = 1.75,
        dominant: Side = "right",
        web: str | None = None,
    ) -> None:
        """`rate` (ticks per second, default 100) runs the real-time clock; `clock` gives
        another (a `VirtualClock` in tests), which has its own rate: not both. `web`
        (``HOST:PORT``, port 0 for a free one) serves the web viewer too, at
        ``addresses.web`` (docs/web.md)."""
        if clock is not None and rate is not None:
            raise ValueError("give the engine a rate or a clock, not both (a clock has a rate)")
        self._service = Service(
            load_avatar(height, dominant),
            bind,
            clock=clock or RealTimeClock(DEFAULT_RATE if rate is None else rate),
            curve_keys=curve_keys,
            web=web,
        )
        self._lexicon = list(lexicon)
        self._handles: dict[int, Handle] = {}
        self._early: dict[int, list[str]] = {}
        self._queues: list[asyncio.Queue[Event | SystemEvent | Feedback]] = []
        self._stop = asyncio.Event()
        self._task: asyncio.Task[None] | None = None

    @property
    def addresses(self) -> Addresses:
        """Where wire clients reach this engine (when it was given ``bind``)."""
        return self._service.addresses

    @property
    def ids(self) -> list[str]:
        """The ids of the loaded lexicon's descriptions."""
        return sorted(self._service.gateway.commands.ids)

    @property
    def t(self) -> float:
        """The engine's clock (seconds since it started)."""
        return self._service.gateway.now

    async def __aenter__(self) -> Engine:
        await self._service.__aenter__()
        self._service.gateway.listeners.append(self._hear)
        self._task = asyncio.create_task(self._service.serve(self._stop), name="engine")
        try:
            for path in self._lexicon:
                files = lexicon_files(path) if Path(path).is_dir() else [Path(path)]
                for f in files:
                    if f.suffix == QSL_SUFFIX or not Path(path).is_dir():
                        await self.load(f.read_text(encoding="utf-8"), str(f))
        except BaseException:
            await self.__aexit__(None, None, None)
            raise
        return self

    async def __aexit__(
        self, et: type[BaseException] | None, ev: BaseException | None, tb: TracebackType | None
    ) -> None:
        self._stop.set()
        if self._task is not None:
            with contextlib.suppress(asyncio.CancelledError):
                await self._task
        await self._service.__aexit__(et, ev, tb)
        for handle in self._handles.values():
            for fut in (handle.started, handle.ended):
                if not fut.done():
                    fut.cancel()

    def _feedback(self, message: Feedback) -> None:
        handle = self._handles.get(message.request_id)
        if handle is None:
            _keep_early(self._early, message)
            return
        handle.feedback.append(message.xml)
        handle._news.set()

    def _check_running(self) -> None:
        if self._task is not None and self._task.done() and self._task.exception() is not None:
            raise RuntimeError("the engine has stopped") from self._task.exception()

    def _submit(self, command: Interrupt | Status | Place) -> Reply:
        self._check_running()
        return _accepted(self._service.gateway.submit(command))

    async def _answer(self, command: Perform | EstimateRequest | Load | Bml) -> Accepted:
        """The reply, the heavy work done off the event loop under the real clock."""
        self._check_running()
        return _expect(_accepted(await self._service.gateway.answer(command)), Accepted)

    async def perform(
        self,
        *,
        id: str | None = None,
        qsl: str | None = None,
        sigml: str | None = None,
        mode: Mode = "queue",
        after: Handle | int | None = None,
    ) -> Handle:
        """Perform the loaded description `id`, QSL text `qsl` (one description, or
        several: the last is performed) or gestural SiGML `sigml` (its last sign);
        exactly one of them. `CommandError` if it is refused, with the text's positions."""
        if sum(x is not None for x in (id, qsl, sigml)) != 1:
            raise ValueError("perform takes exactly one of id=, qsl= and sigml=")
        after_id = after.request_id if isinstance(after, Handle) else after
        if after_id is not None and mode == "queue":
            mode = "after"
        fmt: TextFormat = "sigml" if sigml is not None else "qsl"
        text = sigml if sigml is not None else qsl
        command = Perform(qsl=text, id=id, mode=mode, after=after_id, format=fmt)
        reply = await self._answer(command)
        handle = self._handle(reply)
        await asyncio.sleep(0)
        return handle

    def _handle(self, reply: Accepted) -> Handle:
        loop = asyncio.get_running_loop()
        handle = Handle(
            reply.request_id,
            reply.root,
            reply.estimates,
            loop.create_future(),
            loop.create_future(),
        )
        self._handles[reply.request_id] = handle
        return handle

    async def perform_bml(self, xml: str) -> Handle:
        """Realize a BML 1.0 block (docs/bml.md): its gestures name descriptions of the
        loaded lexicon and the co-speech one. The handle's `feedback_messages` gives the
        block's feedback as it comes; `CommandError` if the block cannot be read."""
        reply = await self._answer(Bml(xml=xml))
        handle = self._handle(reply)
        handle.feedback += self._early.pop(reply.request_id, [])
        await asyncio.sleep(0)
        return handle

    async def estimate(self, *, id: str | None = None, qsl: str | None = None) -> list[Estimate]:
        """Timing only, of `id` or `qsl` as `perform` takes them: every description's start
        (from the performance's start) and length."""
        if (id is None) == (qsl is None):
            raise ValueError("estimate takes exactly one of id= and qsl=")
        return (await self._answer(EstimateRequest(qsl=qsl, id=id))).estimates

    async def load(self, text: str, name: str = "<load>", format: TextFormat = "qsl") -> list[str]:
        """Add lexicon text (QSL, or gestural SiGML with ``format="sigml"``); the ids it
        added."""
        return (await self._answer(Load(text=text, name=name, format=format))).loaded

    def place(self, name: str, position: tuple[float, float, float] | None) -> None:
        """Put a named target in the scene for BML pointing to aim at (m, the avatar's
        frame: x right, y forward, z up), or remove it (None). `CommandError` if refused."""
        where = None if position is None else [float(v) for v in position]
        self._submit(Place(name=name, position=where))

    def interrupt(self) -> None:
        """End everything, smoothly back to rest."""
        self._submit(Interrupt())

    def status(self) -> StatusReply:
        """What plays, what is queued, the clock's figures."""
        return _expect(self._submit(Status()), StatusReply)

    async def events(self) -> AsyncIterator[Event | SystemEvent | Feedback]:
        """Every event (and BML feedback) from now on, as it comes (until the engine
        stops)."""
        queue: asyncio.Queue[Event | SystemEvent | Feedback] = asyncio.Queue(EVENT_BUFFER)
        self._queues.append(queue)
        try:
            while not self._stop.is_set():
                getter = asyncio.ensure_future(queue.get())
                stopper = asyncio.ensure_future(self._stop.wait())
                done, _ = await asyncio.wait({getter, stopper}, return_when="FIRST_COMPLETED")
                stopper.cancel()
                if getter not in done:
                    getter.cancel()
                    return
                yield getter.result()
        finally:
            self._queues.remove(queue)

    def _hear(self, message: Event | SystemEvent | Feedback) -> None:
        for queue in self._queues:
            if queue.full():
                queue.get_nowait()
            queue.put_nowait(message)
        if isinstance(message, Feedback):
            self._feedback(message)
            return
        if not isinstance(message, Event):
            return
        handle = self._handles.get(message.request_id)
        if handle is None or message.chain is not None:
            return
        handle.events.append(message)
        if message.key != handle.root:
            return
        if message.kind == "started" and not handle.started.done():
            handle.started.set_result(message.t)
        elif message.kind in ("ended", "error"):
            if not handle.started.done():
                handle.started.set_result(message.t)
            if not handle.ended.done():
                handle.ended.set_result(message.t)
            del self._handles[message.request_id]


def _keep_early(early: dict[int, list[str]], message: Feedback) -> None:
    """Feedback said before its handle exists (a block's prediction comes with its
    reply), kept for the few latest requests."""
    early.setdefault(message.request_id, []).append(message.xml)
    while len(early) > EARLY_KEPT:
        del early[next(iter(early))]


def _accepted(reply: Reply) -> Reply:
    if isinstance(reply, ErrorReply):
        raise CommandError(reply)
    return reply


_R = TypeVar("_R")


def _expect(reply: Reply, kind: type[_R]) -> _R:
    """The reply as the command's kind of answer (another is the gateway's bug, said so)."""
    if not isinstance(reply, kind):
        raise RuntimeError(f"the gateway answered a {type(reply).__name__}, not {kind.__name__}")
    return reply
