"""The broker: an XSUB/XPUB proxy where every publisher and subscriber meets.

It runs libzmq's proxy in a thread (no Python per message). Its XSUB side subscribes to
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

from reactive_gest.protocols.topics import MAX_TOPIC_BYTES

from .address import BrokerAddress
from .security import SocketSecurity

DEFAULT_HWM = 10_000
#: The largest message a subscriber may send: a subscription is one flag byte and a topic.
#: libzmq keeps subscriptions in a per-byte trie (some 80 bytes a byte, and a long one
#: overflowed its stack when removed), so a longer message drops that subscriber at once.
MAX_SUBSCRIPTION_BYTES = 1 + MAX_TOPIC_BYTES


def bound_subscriptions(xpub: zmq.Socket[Any]) -> None:
    """Make ``xpub`` (before it binds) refuse subscriptions longer than any topic."""
    xpub.setsockopt(zmq.MAXMSGSIZE, MAX_SUBSCRIPTION_BYTES)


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
        bound_subscriptions(self._xpub)
        if security is not None:
            security.server(self._xsub)
            security.server(self._xpub)
        try:
            self._xsub.bind(address.publish)
            self._xpub.bind(address.subscribe)
        except zmq.ZMQError as exc:
            self._close()
            raise OSError(f"broker cannot listen on {address}: {exc}") from None
        self.address = BrokerAddress(
            self._xsub.getsockopt_string(zmq.LAST_ENDPOINT),
            self._xpub.getsockopt_string(zmq.LAST_ENDPOINT),
        )
        self._ctl_in.bind(self._control)
        self._ctl_out.connect(self._control)
        self._xsub.send(b"\x01")  # subscribe to everything, upstream
        self._thread = threading.Thread(target=self._run, name="broker", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        with contextlib.suppress(zmq.ContextTerminated):
            zmq.proxy_steerable(self._xsub, self._xpub, None, self._ctl_in)

    def stop(self) -> None:
        """End the proxy thread and close the broker's sockets (linger 0)."""
        if self._thread.is_alive():
            self._ctl_out.send(b"TERMINATE")
            self._thread.join(timeout=5.0)
        self._close()

    def _close(self) -> None:
        for s in (self._xsub, self._xpub, self._ctl_in, self._ctl_out):
            s.close(linger=0)
