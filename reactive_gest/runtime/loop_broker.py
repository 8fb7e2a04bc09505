"""The broker as a task on the engine's own event loop: the embedded default's broker.

When every socket of an inproc bus is serviced by one thread, no message wakes another
thread. On a busy two-core machine each cross-thread wake-up may cost a context switch,
more than forwarding the frames in Python: simulations ran 20-25% faster this way.
Same sockets and rules as `Broker` (XSUB subscribed to everything, filtering at XPUB).
A broker that listens on ipc or tcp for other processes also listens on a private inproc
address for the engine's own modules (`local`): their messages then never leave the
loop's thread (over loopback tcp, each message sent costs some 80 us of system calls).

What comes in through its XSUB therefore comes from other processes, and passes
``admit`` (the engine's rule, `Admission`) before it is forwarded: the runtime's clock and
control topics come only from the engine itself, no one speaks under a local module's
name, and only the engine's members (modules that joined) publish data.
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import Callable

import zmq
import zmq.asyncio

from .address import BrokerAddress
from .broker import DEFAULT_HWM, bound_subscriptions, listen_at
from .forward import MAX_BATCH, MORE, NOBLOCK, forward, readable
from .front_door import Listening
from .security import PublicBindError
from .subscriptions import SubscriptionGate

#: How often (s) subscriptions left unread are looked for when no tick runs.
SUBSCRIPTION_WATCH = 0.02
#: A message from another process: its frames -> whether to forward it.
Admit = Callable[[list[zmq.Frame]], bool]
#: Frames a bus message has at most ([topic, header, payload, stamp]).
MAX_FRAMES = 4


class LoopBroker:
    """Bind ``address`` and forward on the running loop until `stop`."""

    def __init__(
        self,
        context: zmq.asyncio.Context,
        address: BrokerAddress,
        *,
        hwm: int = DEFAULT_HWM,
        max_message_bytes: int = 4 * 1024 * 1024,
        local: BrokerAddress | None = None,
        admit: Admit | None = None,
    ) -> None:
        self._xsub = context.socket(zmq.XSUB)
        self._xpub = context.socket(zmq.XPUB)
        for s in (self._xsub, self._xpub):
            s.setsockopt(zmq.LINGER, 0)
        self._xsub.setsockopt(zmq.RCVHWM, hwm)
        self._xsub.setsockopt(zmq.MAXMSGSIZE, max_message_bytes)
        self._xpub.setsockopt(zmq.SNDHWM, hwm)
        bound_subscriptions(self._xpub)
        self._out: zmq.Socket[bytes] = zmq.Socket.shadow(self._xpub.underlying)
        self._gate = SubscriptionGate(self._out, zmq.Context.shadow(context.underlying))
        self._listening: list[Listening] = []
        try:
            self._listening = listen_at(
                self._xsub, self._xpub, address, secured=False, max_message_bytes=max_message_bytes
            )
            if local is not None:
                self._xsub.bind(local.publish)
                self._xpub.bind(local.subscribe)
        except (PublicBindError, OSError):
            self._close()
            raise
        except zmq.ZMQError as exc:
            self._close()
            raise OSError(f"broker cannot listen on {local}: {exc}") from None
        self.address = BrokerAddress(*(done.address for done in self._listening))
        #: Where the engine's own modules connect (the same as `address` unless given).
        self.local = local or self.address
        self._in: zmq.Socket[bytes] = zmq.Socket.shadow(self._xsub.underlying)
        self._admit = admit
        self.refused = 0
        self._in.send(b"\x01")  # subscribe to everything, upstream
        self._task = asyncio.ensure_future(self._run())
        self._watch = asyncio.ensure_future(self._watch_subscriptions())

    async def _run(self) -> None:
        poller = zmq.asyncio.Poller()
        poller.register(self._xsub, zmq.POLLIN)
        poller.register(self._xpub, zmq.POLLIN)
        while True:
            await poller.poll()
            self._messages()
            self._gate.pump()  # subscriptions, applied

    async def _watch_subscriptions(self) -> None:
        """`subscriptions` every `SUBSCRIPTION_WATCH` s, for an engine that is not
        ticking (the driver calls it after each tick)."""
        while True:
            await asyncio.sleep(SUBSCRIPTION_WATCH)
            self.subscriptions()

    @property
    def publisher(self) -> zmq.Socket[bytes]:
        """The XPUB, for the engine's own modules to publish on (`Endpoint`'s ``publisher``):
        on this thread a message sent there goes straight to its subscribers, here and in
        other processes, instead of through the XSUB and a forward. Sent whole (a message's
        frames in one synchronous call), it cannot interleave with a forwarded one."""
        return self._out

    def pump(self) -> None:
        """Forward what is queued now, from the calling task (the virtual clock's fast
        path): on one thread, inproc delivery is then complete when this returns."""
        while self._messages() + self._gate.pump() >= MAX_BATCH:
            pass

    def subscriptions(self) -> int:
        """Take the subscriptions queued now (`SubscriptionGate.pump`). The engine's
        modules publish on the XPUB from this thread, and a send takes the XPUB's wake-up
        with it: subscriptions that came in meanwhile would wait unread for the next
        message from outside, so the driver calls this after every tick (and a watch
        every `SUBSCRIPTION_WATCH` s when none runs)."""
        return self._gate.pump() if readable(self._out) else 0

    def _messages(self) -> int:
        """Forward what other processes published (what ``admit`` lets through)."""
        if self._admit is None:
            return forward(self._in, self._out)
        return _forward_admitted(self._in, self._out, self._admit, self)

    def stop(self) -> None:
        """Cancel the forwarding task and close the sockets (linger 0)."""
        self._task.cancel()
        self._watch.cancel()
        self._close()

    def _close(self) -> None:
        self._gate.close()
        self._xsub.close(linger=0)
        self._xpub.close(linger=0)
        for done in self._listening:
            done.close()


def _forward_admitted(src: zmq.Socket[bytes], dst: zmq.Socket[bytes], admit: Admit,
                      broker: LoopBroker) -> int:  # fmt: skip
    """`_forward`, whole messages at a time, each passed through ``admit`` (a message of
    more than `MAX_FRAMES` frames is not a bus message: refused)."""
    recv, send = src.recv, dst.send
    for n in range(MAX_BATCH):
        if not readable(src):
            return n
        frame = recv(NOBLOCK, copy=False)
        frames, more = [frame], frame.more
        while more:
            frame = recv(NOBLOCK, copy=False)
            more = frame.more
            if len(frames) <= MAX_FRAMES:  # one past the bound is kept, to refuse it
                frames.append(frame)
        if len(frames) > MAX_FRAMES or not admit(frames):
            broker.refused += 1
            continue
        last = len(frames) - 1
        with contextlib.suppress(zmq.Again):
            for i, frame in enumerate(frames):
                send(frame, MORE if i < last else NOBLOCK, copy=False)
    return MAX_BATCH
