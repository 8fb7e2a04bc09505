"""The Python API for an agent in the same process: the live service in your asyncio loop.

    async with Engine(lexicon=["signs/"]) as engine:
        handle = await engine.perform("Thank you")
        print(handle.estimates)
        await handle.started
        await handle.ended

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

from .avatar import Side, load_avatar
from .modules.service import Addresses, Service
from .protocols.messages import (
    Accepted,
    Diagnostic,
    ErrorReply,
    Estimate,
    EstimateRequest,
    Event,
    Interrupt,
    Load,
    Mode,
    Perform,
    Reply,
    Status,
    StatusReply,
    SystemEvent,
)
from .qsl.loading import QSL_SUFFIX, lexicon_files
from .runtime.clock import Clock, RealTimeClock

#: Events an `events()` iterator holds for a slow reader before dropping the oldest.
EVENT_BUFFER = 10_000


class CommandError(Exception):
    """A command was refused; ``reply`` says why, ``diagnostics`` hold the QSL positions."""

    def __init__(self, reply: ErrorReply) -> None:
        self.reply = reply
        self.diagnostics: list[Diagnostic] = list(reply.diagnostics)
        text = "\n".join(d.text or d.message for d in reply.diagnostics) or reply.reason
        super().__init__(text)


@dataclass
class Handle:
    """One accepted performance: its id, estimates, and futures for its start and end."""

    request_id: int
    root: str
    estimates: list[Estimate]
    started: asyncio.Future[float]
    ended: asyncio.Future[float]
    events: list[Event] = field(default_factory=list)

    @property
    def cancelled(self) -> bool:
        """Whether it ended without playing through (interrupted or dropped)."""
        last = next((e for e in reversed(self.events) if e.key == self.root), None)
        return last is not None and last.detail in ("interrupted", "cancelled")


def _is_qsl(text: str) -> bool:
    return "\n" in text or text.lstrip().startswith("begin ")


class Engine:
    """The live engine of one avatar, as an async context manager."""

    def __init__(
        self,
        lexicon: Sequence[str | Path] = (),
        *,
        rate: float = 100.0,
        clock: Clock | None = None,
        bind: str | None = None,
        curve_keys: str | Path | None = None,
        height: float = 1.75,
        dominant: Side = "right",
    ) -> None:
        self._service = Service(
            load_avatar(height, dominant),
            bind,
            clock=clock or RealTimeClock(rate),
            curve_keys=curve_keys,
        )
        self._lexicon = list(lexicon)
        self._handles: dict[int, Handle] = {}
        self._queues: list[asyncio.Queue[Event | SystemEvent]] = []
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

    def _check_running(self) -> None:
        if self._task is not None and self._task.done() and self._task.exception() is not None:
            raise RuntimeError("the engine has stopped") from self._task.exception()

    def _submit(self, command: Interrupt | Status) -> Reply:
        self._check_running()
        return _accepted(self._service.gateway.submit(command))

    async def _answer(self, command: Perform | EstimateRequest | Load) -> Reply:
        """The reply, the heavy work done off the event loop under the real clock."""
        self._check_running()
        return _accepted(await self._service.gateway.answer(command))

    async def perform(
        self, qsl_or_id: str, *, mode: Mode = "queue", after: Handle | int | None = None
    ) -> Handle:
        """Perform QSL text (a description, or several: the last is performed) or the id
        of a loaded description; `CommandError` if it is refused."""
        after_id = after.request_id if isinstance(after, Handle) else after
        if after_id is not None and mode == "queue":
            mode = "after"
        text, name = (qsl_or_id, None) if _is_qsl(qsl_or_id) else (None, qsl_or_id)
        reply = await self._answer(Perform(qsl=text, id=name, mode=mode, after=after_id))
        assert isinstance(reply, Accepted)
        loop = asyncio.get_running_loop()
        handle = Handle(
            reply.request_id,
            reply.root,
            reply.estimates,
            loop.create_future(),
            loop.create_future(),
        )
        self._handles[reply.request_id] = handle
        await asyncio.sleep(0)
        return handle

    async def estimate(self, qsl_or_id: str) -> list[Estimate]:
        """Timing only: every description's start (from the performance's start) and length."""
        text, name = (qsl_or_id, None) if _is_qsl(qsl_or_id) else (None, qsl_or_id)
        reply = await self._answer(EstimateRequest(qsl=text, id=name))
        assert isinstance(reply, Accepted)
        return reply.estimates

    async def load(self, text: str, name: str = "<load>") -> list[str]:
        """Add lexicon text; the ids it added."""
        reply = await self._answer(Load(text=text, name=name))
        assert isinstance(reply, Accepted)
        return reply.loaded

    def interrupt(self) -> None:
        """End everything, smoothly back to rest."""
        self._submit(Interrupt())

    async def status(self) -> StatusReply:
        reply = self._submit(Status())
        assert isinstance(reply, StatusReply)
        return reply

    async def events(self) -> AsyncIterator[Event | SystemEvent]:
        """Every event from now on, as it comes (until the engine stops)."""
        queue: asyncio.Queue[Event | SystemEvent] = asyncio.Queue(EVENT_BUFFER)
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

    def _hear(self, message: Event | SystemEvent) -> None:
        for queue in self._queues:
            if queue.full():
                queue.get_nowait()
            queue.put_nowait(message)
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


def _accepted(reply: Reply) -> Reply:
    if isinstance(reply, ErrorReply):
        raise CommandError(reply)
    return reply
