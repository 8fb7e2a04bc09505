"""The broker: an XSUB/XPUB proxy where every publisher and subscriber meets.

It runs in a thread: messages forwarded down a batch at a time, the subscriptions taken
by hand (`subscriptions.SubscriptionGate`, which bounds them). Its XSUB side subscribes to
everything, so each publisher sends all its messages to the broker and filtering happens
at the XPUB side, which holds the subscriptions of every subscriber: a module whose probe
comes back through the broker therefore knows that its subscriptions are in place.
"""

from __future__ import annotations

import contextlib
import threading
import uuid
from typing import Any

import zmq

from ..doors.frames import MessageBound
from .address import BrokerAddress
from .forward import forward
from .front_door import Listening, listen
from .security import PublicBindError, SocketSecurity, check_bind
from .subscriptions import SubscriptionGate

DEFAULT_HWM = 10_000
#: The largest message a subscriber may send. A subscription is one flag byte and a topic
#: (at most 129 bytes); the bound also admits the handshake of a peer with a long routing
#: id (NULL: a READY of at most about 300 bytes; CURVE: an INITIATE of about 600, and only
#: authorised peers get past it). libzmq keeps subscriptions in a trie of one node per byte
#: (about 80 bytes of memory a byte, and removing a 100 KB one overflowed its stack), so a
#: longer message cuts that subscriber off before anything is stored.
MAX_SUBSCRIBER_MESSAGE = {"null": 512, "curve": 1024}


def bound_subscriptions(xpub: zmq.Socket[Any], secured: bool = False) -> None:
    """Make ``xpub`` (before it binds) cut off a subscriber that sends a long message."""
    xpub.setsockopt(zmq.MAXMSGSIZE, MAX_SUBSCRIBER_MESSAGE["curve" if secured else "null"])


def listen_at(
    xsub: zmq.Socket[Any],
    xpub: zmq.Socket[Any],
    address: BrokerAddress,
    *,
    secured: bool,
    max_message_bytes: int,
) -> list[Listening]:
    """Bind a broker's two sockets at ``address`` (`front_door.listen`). A publisher's
    message holds at most 16 frames and twice ``max_message_bytes`` in all (a bus message
    is 4 frames); a subscriber sends single frames (subscriptions) only."""
    bounds = (
        MessageBound(bytes=2 * max_message_bytes, frames=16),
        MessageBound(bytes=MAX_SUBSCRIBER_MESSAGE["null"], frames=1),
    )
    for endpoint in (address.publish, address.subscribe):  # both, before either listens
        check_bind(endpoint, secured)
    listening: list[Listening] = []
    try:
        for socket, endpoint, bound in zip(
            (xsub, xpub), (address.publish, address.subscribe), bounds, strict=True
        ):
            listening.append(listen(socket, endpoint, secured=secured, bound=bound))
    except BaseException:
        for done in listening:
            done.close()
        raise
    return listening


class Broker:
    """Bind the two endpoints of ``address`` and forward between them until `stop`."""

    def __init__(
        self,
        context: zmq.Context[zmq.Socket[bytes]],
        address: BrokerAddress,
        *,
        hwm: int = DEFAULT_HWM,
        max_message_bytes: int = 4 * 1024 * 1024,
        security: SocketSecurity | None = None,
    ) -> None:
        self._ctx = context
        self._xsub = context.socket(zmq.XSUB)
        self._xpub = context.socket(zmq.XPUB)
        self._control = f"inproc://broker-control-{uuid.uuid4().hex}"
        self._ctl_in = context.socket(zmq.PAIR)
        self._ctl_out = context.socket(zmq.PAIR)
        for s in (self._xsub, self._xpub, self._ctl_in, self._ctl_out):
            s.setsockopt(zmq.LINGER, 0)
        self._xsub.setsockopt(zmq.RCVHWM, hwm)
        self._xsub.setsockopt(zmq.MAXMSGSIZE, max_message_bytes)
        self._xpub.setsockopt(zmq.SNDHWM, hwm)
        bound_subscriptions(self._xpub, secured=security is not None)
        self._gate = SubscriptionGate(self._xpub, context)
        if security is not None:
            security.server(self._xsub)
            security.server(self._xpub)
        try:
            self._listening = listen_at(
                self._xsub,
                self._xpub,
                address,
                secured=security is not None,
                max_message_bytes=max_message_bytes,
            )
        except (PublicBindError, OSError):
            self._listening = []
            self._close()
            raise
        self.address = BrokerAddress(*(done.address for done in self._listening))
        self._ctl_in.bind(self._control)
        self._ctl_out.connect(self._control)
        self._xsub.send(b"\x01")  # subscribe to everything, upstream
        self._thread = threading.Thread(target=self._run, name="broker", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        """Forward messages down and subscriptions (through the gate) up until told to
        stop."""
        poller = zmq.Poller()
        for s in (self._xsub, self._xpub, self._ctl_in):
            poller.register(s, zmq.POLLIN)
        with contextlib.suppress(zmq.ContextTerminated):
            while True:
                ready = dict(poller.poll())
                if self._ctl_in in ready and self._ctl_in.recv() == b"TERMINATE":
                    return
                if self._xsub in ready:
                    forward(self._xsub, self._xpub)
                if self._xpub in ready:
                    self._gate.pump()

    def stop(self) -> None:
        """End the proxy thread and close the broker's sockets (linger 0)."""
        if self._thread.is_alive():
            self._ctl_out.send(b"TERMINATE")
            self._thread.join(timeout=5.0)
        self._close()

    def _close(self) -> None:
        self._gate.close()
        for s in (self._xsub, self._xpub, self._ctl_in, self._ctl_out):
            s.close(linger=0)
        for done in self._listening:
            done.close()
