"""The command gateway: a ZeroMQ ROUTER where clients send commands and get replies.

A request is one frame, a msgpack command map (protocols/PROTOCOL.md, "Commands"); the
reply is one frame too and comes at once. A malformed, oversized, unknown-version or
unknown-type request gets an ``error`` reply with reason ``protocol`` and is counted
(`status`'s ``dropped``); a request past twice the size limit cuts the client off (libzmq
refuses it) and is not answered. Orders for the RTC go out on the ``command`` topic;
under the virtual clock they wait for the next tick (a module publishes only from its
hooks there), under the real clock they leave at once.

The same object serves the in-process Python API: `answer` (or `submit`, inline) takes a
command and returns the reply; `listeners` get every event and system message as it
arrives.

Under the real clock a command's heavy part (parsing, checking and compiling QSL against
the lexicon) runs in a worker process (`compile_worker`), one command at a time in arrival
order, while the clock ticks on; `status` and `interrupt` are answered at once even then. At most
`MAX_WAITING_WORK` such commands wait; more get ``busy``. Under the virtual clock the work
runs inline (virtual time does not pass meanwhile, and the run stays deterministic).
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Callable, Iterable
from typing import Any

import msgspec
import zmq
import zmq.asyncio

from ..avatar import Avatar
from ..bml import feedback
from ..bml.realize import Realized
from ..doors.frames import MessageBound
from ..protocols import codec, topics
from ..protocols.messages import (
    Accepted,
    Command,
    Diagnostic,
    ErrorReply,
    Event,
    Feedback,
    Load,
    Mode,
    Reply,
    Status,
    SystemEvent,
)
from ..runtime.address import wants_ipv6
from ..runtime.clock import Lateness, Tick
from ..runtime.front_door import Listening, listen
from ..runtime.ipc_claim import PathInUse
from ..runtime.module import Module
from ..runtime.security import PublicBindError
from ..score.model import Score
from .client_budget import ClientBudget
from .commands import Commands, Heavy, Order, Outcome
from .compile_worker import CompileWorker, WorkerDied
from .curve import Curve
from .tracks import note_availability

Listener = Callable[[Event | SystemEvent | Feedback], None]
#: Seconds without a word after which a module is no longer listed by `status`.
ALIVE_FOR = 2.0
#: Heavy commands (perform, estimate, load) that may wait for the worker process.
MAX_WAITING_WORK = 64
#: The most one command may be on the wire, all its frames together (a client sends one
#: frame, or an empty one and the command): past it its connection is closed.
COMMAND_BOUND = MessageBound(bytes=2 * codec.MAX_MESSAGE_BYTES, frames=8)


class GatewayModule(Module):
    """Commands in (ROUTER at ``bind``, or `submit`), replies back, orders to the RTC."""

    subscriptions = (topics.EVENT, topics.SYSTEM, topics.STATE, topics.POSE)
    #: What the gateway listens to when the engine tells it who is alive (`roster`).
    _WITH_ROSTER = (topics.EVENT, topics.SYSTEM)

    def __init__(
        self,
        avatar: Avatar,
        bind: str | None = None,
        *,
        curve: Curve | None = None,
        name: str = "gateway",
    ) -> None:
        super().__init__(name)
        self.commands = Commands(avatar)
        self.bind, self.curve = bind, curve
        self.address = ""
        #: The stream address `status` gives clients (set by whoever runs the broker).
        self.streams = ""
        self.listeners: list[Listener] = []
        #: The engine's living members, when the gateway runs in the engine's process
        #: (set before the engine starts): then it need not watch every state and pose.
        self.roster: Callable[[], Iterable[str]] | None = None
        #: How late the engine's clock runs (set by whoever runs the clock: `Service`).
        self.lateness: Callable[[], Lateness] | None = None
        self._outbox: list[Order] = []
        #: BML feedback waiting for the next flush, and the blocks being followed
        self._said: list[Feedback] = []
        self._progress: dict[int, feedback.Progress] = {}
        self._seen: dict[str, float] = {}
        self._ctx: zmq.asyncio.Context | None = None
        self._router: zmq.asyncio.Socket | None = None
        self._task: asyncio.Task[None] | None = None
        self._worker: CompileWorker | None = None
        self._listening: Listening | None = None
        self._work_lock = asyncio.Lock()
        self._waiting: set[asyncio.Task[None]] = set()
        self._budget = ClientBudget()

    @property
    def now(self) -> float:
        return max(self.tick.t, 0.0)

    def submit(self, command: Command) -> Reply:
        """Answer one command here and now (`answer` moves the heavy work off the loop);
        its order for the RTC leaves now or at the next tick."""
        if isinstance(command, Load) and self._worker is not None:
            self._stop_worker()  # it restarts with every text, this one too
        if isinstance(command, Status):
            clock = None if self.lateness is None else (self.tick.rate_hz, self.lateness())
            return self.commands.status(command.ref, self.now, self.alive(), self.streams, clock)
        return self._order(self.commands.handle(command, self.now))

    async def answer(self, command: Command) -> Reply:
        """`submit`, with a heavy command's work in the worker process under the real
        clock (in arrival order); the reply once it is done."""
        if self.virtual or not isinstance(command, Heavy):
            return self.submit(command)
        early = self.commands.refusal(command)
        if early is not None:
            return early
        async with self._work_lock:
            if self._worker is None:
                avatar = self.commands.avatar
                self._worker = CompileWorker(avatar.height, avatar.dominant)
            try:
                commands = self.commands
                work = await self._worker.work(command, commands.lexicon, commands.scene)
            except WorkerDied as exc:
                return self._bad(f"internal error: {exc}", command.ref)
            return self._order(self.commands.finish(command, work, self.now))

    def _stop_worker(self) -> None:
        if self._worker is not None:
            self._worker.close()
            self._worker = None

    def _order(self, outcome: Outcome) -> Reply:
        if outcome.order is not None:
            self._outbox.append(outcome.order)
            if outcome.realized is not None and isinstance(outcome.reply, Accepted):
                self._follow(outcome.reply, outcome.realized)
            if not self.virtual:
                self._flush()
        return outcome.reply

    def _follow(self, reply: Accepted, realized: Realized) -> None:
        """A BML block's feedback from now on: its warnings and prediction, then its
        progress as its performance's events (and the clock) mark its sync points."""
        rid = reply.request_id
        start = self.commands.book.starts(self.now).get(rid, self.now)
        character = realized.block.character
        lines = [feedback.warning(w, character) for w in realized.warnings]
        lines.append(feedback.prediction(realized, start))
        self._said += [Feedback(request_id=rid, t=self.now, xml=x) for x in lines]
        self._progress[rid] = feedback.Progress(realized)

    def play(self, score: Score, mode: Mode = "queue", after: int | None = None) -> Reply:
        """Book an already compiled Score (what `play` does with files)."""
        return self._order(self.commands.place(score, mode, after, self.now))

    def topics(self) -> tuple[str, ...]:
        return self.subscriptions if self.roster is None else self._WITH_ROSTER

    def alive(self) -> list[str]:
        """The engine's living members, or else the modules heard from lately (their
        state, pose or events); and this one."""
        if self.roster is not None:
            return sorted({self.name, *self.roster()})
        limit = time.monotonic() - ALIVE_FOR
        return sorted({self.name, *(n for n, t in self._seen.items() if t >= limit)})

    def _flush(self) -> None:
        orders, self._outbox = self._outbox, []
        said, self._said = self._said, []
        for message in said:  # a block's prediction before anything of its performance
            self._tell(message)
        for order in orders:
            self.publish(topics.COMMAND, order)

    def _tell(self, message: Feedback) -> None:
        self.publish(topics.EVENT, message)
        for listener in list(self.listeners):
            listener(message)

    def _progress_of(self, rid: int, lines: list[str], t: float) -> None:
        for line in lines:
            self._tell(Feedback(request_id=rid, t=max(t, 0.0), xml=line))
        progress = self._progress.get(rid)
        if progress is not None and progress.ended:
            del self._progress[rid]

    async def on_start(self) -> None:
        if self.bind is None:
            return
        self._ctx = zmq.asyncio.Context()
        self._ctx.setsockopt(zmq.IPV6, wants_ipv6(self.bind))
        router = self._ctx.socket(zmq.ROUTER)
        router.setsockopt(zmq.LINGER, 0)
        router.setsockopt(zmq.MAXMSGSIZE, 2 * codec.MAX_MESSAGE_BYTES)
        router.setsockopt(zmq.SNDHWM, 1000)
        router.setsockopt(zmq.RCVHWM, 1000)
        router.setsockopt(zmq.ROUTER_MANDATORY, 0)
        if self.curve is not None:
            self.curve.server(router)
        try:
            self._listening = listen(
                router, self.bind, secured=self.curve is not None, bound=COMMAND_BOUND
            )
        except (PublicBindError, PathInUse):
            router.close(linger=0)
            raise
        except OSError as exc:
            router.close(linger=0)
            raise OSError(f"the gateway {exc}") from None
        self._router = router
        self.address = self._listening.address
        self._task = asyncio.create_task(self._serve(), name="gateway")

    async def on_tick(self, tick: Tick) -> None:
        if self._outbox or self._said:
            self._flush()
        for rid, progress in list(self._progress.items()):
            if progress.next_due <= tick.t:
                self._progress_of(rid, progress.time(tick.t), tick.t)

    async def on_message(self, topic: str, message: Any) -> None:
        now = time.monotonic()
        if topic.startswith(topics.STATE + "."):
            self._seen[topic.partition(".")[2]] = now
        elif topic == topics.POSE:
            self._seen["pose"] = now
        if isinstance(message, Event):
            chain = message.chain
            self._seen["rtc" if chain is None else chain.replace("-wrist", "-arm")] = now
            self._track(message)
            progress = self._progress.get(message.request_id)
            if progress is not None:
                m = message
                said = progress.event(m.kind, m.key, m.t, m.chain, m.index)
                self._progress_of(m.request_id, said, m.t)
        if isinstance(message, SystemEvent):
            note_availability(message, self.commands.lost)  # refused until it rejoins
        if isinstance(message, SystemEvent) and message.kind in ("module-died", "module-failed"):
            self._report_loss(message)
        if isinstance(message, Event | SystemEvent):
            for listener in list(self.listeners):
                listener(message)

    def _report_loss(self, s: SystemEvent) -> None:
        """A lost module is news for the agents on the event stream too."""
        event = Event(
            request_id=0,
            description_id=s.module,
            kind="module-died",
            t=max(s.t, 0.0),
            detail=f"{s.kind}: {s.detail}"[:4000],
        )
        self.publish(topics.EVENT, event)

    def _track(self, e: Event) -> None:
        if e.chain is not None:
            return
        if e.kind == "started":
            self.commands.book.started(e.request_id, e.key, e.t)
        elif e.kind == "ended":
            self.commands.book.ended(e.request_id, e.key, e.t)

    async def _serve(self) -> None:
        assert self._router is not None
        router = self._router
        while True:
            frames = await router.recv_multipart(copy=False)
            ident, body = frames[0].bytes, [f.buffer for f in frames[1:]]
            envelope: list[bytes] = [ident]
            if len(body) > 1 and len(body[0]) == 0:  # a REQ socket's empty delimiter
                envelope.append(b"")
                body = body[1:]
            command = self._decode(body)
            if not isinstance(command, ErrorReply) and not self._budget.allows(ident):
                command = self._too_fast(command.ref)
            if isinstance(command, Heavy) and not self.virtual:
                self._later(envelope, command)
            else:
                await self._send(envelope, self._safely(command))
            await asyncio.sleep(0)  # the clock's tick before the next command, if it is due

    async def request(self, body: bytes, client: bytes) -> Reply:
        """One command as its client sent it (a msgpack map): decoded, budgeted per
        ``client`` and answered as on the command socket (the web viewer's commands)."""
        command = self._decode([memoryview(body)])
        if isinstance(command, ErrorReply):
            return command
        if not self._budget.allows(client):
            return self._too_fast(command.ref)
        if not isinstance(command, Heavy) or self.virtual:
            return self._safely(command)
        return await self._answer_safely(command)

    def _too_fast(self, ref: str) -> ErrorReply:
        rate = self._budget.rate
        message = f"more than {rate:g} commands a second from this client: slow down"
        return ErrorReply(ref=ref, reason="busy", diagnostics=[Diagnostic(message=message)])

    def _later(self, envelope: list[bytes], command: Heavy) -> None:
        """Answer a heavy command when the worker is done with it (or ``busy`` at once)."""
        if len(self._waiting) >= MAX_WAITING_WORK:
            message = f"{MAX_WAITING_WORK} commands are being compiled: try again later"
            reply = ErrorReply(ref=command.ref, reason="busy",
                               diagnostics=[Diagnostic(message=message)])  # fmt: skip
            self._waiting.add(asyncio.ensure_future(self._send(envelope, reply)))
        else:
            self._waiting.add(asyncio.ensure_future(self._answer_later(envelope, command)))
        for task in [t for t in self._waiting if t.done()]:
            self._waiting.discard(task)

    async def _answer_later(self, envelope: list[bytes], command: Heavy) -> None:
        await self._send(envelope, await self._answer_safely(command))

    async def _answer_safely(self, command: Heavy) -> Reply:
        try:
            return await self.answer(command)
        except Exception as exc:  # a bug must not stop the service: say it, keep going
            return self._bad(f"internal error: {type(exc).__name__}: {exc}", command.ref)

    async def _send(self, envelope: list[bytes], reply: Reply) -> None:
        assert self._router is not None
        with contextlib.suppress(zmq.ZMQError):
            await self._router.send_multipart([*envelope, codec.encode(reply)[0]])

    def _decode(self, body: list[memoryview]) -> Command | ErrorReply:
        if len(body) != 1:
            return self._bad(f"a command is one frame (a msgpack map), got {len(body)}")
        try:
            return codec.decode(body[0], b"", Command)
        except codec.ProtocolError as exc:
            return self._bad(str(exc), _ref_of(body[0]))

    def _safely(self, command: Command | ErrorReply) -> Reply:
        if isinstance(command, ErrorReply):
            return command
        try:
            return self.submit(command)
        except Exception as exc:  # a bug must not stop the service: say it, keep going
            return self._bad(f"internal error: {type(exc).__name__}: {exc}", command.ref)

    def refuse(self, message: str, ref: str = "") -> ErrorReply:
        """A ``protocol`` error for a command that could not be read (counted as dropped)."""
        return self._bad(message, ref)

    def _bad(self, message: str, ref: str = "") -> ErrorReply:
        self.commands.dropped += 1
        return ErrorReply(
            ref=ref, reason="protocol", diagnostics=[Diagnostic(message=message[:4000])]
        )

    async def on_stop(self) -> None:
        for task in [self._task, *self._waiting]:
            if task is not None:
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    await task
        self._waiting.clear()
        self._stop_worker()
        if self._router is not None:
            self._router.close(linger=0)
        if self._listening is not None:
            self._listening.close()
        if self.curve is not None:
            self.curve.close()
        if self._ctx is not None:
            self._ctx.term()
        self._task = self._router = self._ctx = self._listening = None


def _ref_of(header: memoryview) -> str:
    """The ``ref`` of a request that failed to decode, when it can be read at all."""
    try:
        raw = msgspec.msgpack.decode(header)
    except (msgspec.DecodeError, RecursionError, ValueError):
        return ""
    ref = raw.get("ref") if isinstance(raw, dict) else None
    return ref[:128] if isinstance(ref, str) else ""
