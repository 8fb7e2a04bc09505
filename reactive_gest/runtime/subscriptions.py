"""The broker's subscriptions, taken one by one: a bound on what each subscriber may store.

libzmq keeps the subscriptions of an XPUB in a trie of one node per byte and has no bound
on how many a subscriber sends: a client on the stream port could make the broker hold
gigabytes with tens of thousands of distinct short ones. So the broker's XPUB takes them
by hand (`ZMQ_XPUB_MANUAL`): each subscription or cancellation that arrives is read here
and applied, or not, to the connection it came from. A connection from another process
(tcp or ipc, known by its file descriptor) may hold at most `MAX_PER_PEER` subscriptions,
each a prefix of a topic name (the topic alphabet, at most `topics.MAX_TOPIC_BYTES`
bytes); past that a subscription is refused and counted, and that subscriber gets
nothing on it. The engine's own modules (inproc) are not counted. A connection's count
is forgotten when it closes (the XPUB's monitor says so), when libzmq drops what it
stored too.
"""

from __future__ import annotations

import re
import uuid
from typing import Any

import zmq
from zmq.utils.monitor import parse_monitor_message

from ..protocols import topics
from .forward import MAX_BATCH, NOBLOCK, readable

#: The most subscriptions one connection from another process may hold.
MAX_PER_PEER = 64
#: What a subscription may be: a prefix of a topic name (the empty one: everything).
_PREFIX = re.compile(rb"[A-Za-z0-9_.\-]*")
_SUBSCRIBE, _CANCEL = 1, 0
#: A connection's count is forgotten when it closes. (Not when one is accepted: libzmq
#: may report that after the first subscriptions have come in on it.)
_EVENTS = zmq.EVENT_DISCONNECTED


class SubscriptionGate:
    """Applies an XPUB's subscriptions by hand, within the bounds above."""

    def __init__(
        self,
        xpub: zmq.Socket[Any],
        context: zmq.Context[Any],
        max_per_peer: int = MAX_PER_PEER,
    ) -> None:
        """Set `xpub` (before it binds) to hand its subscriptions to this gate; its
        monitor is read on a socket of `context` (a plain one)."""
        xpub.setsockopt(zmq.XPUB_MANUAL, 1)
        self._xpub = xpub
        self._max = max_per_peer
        #: per connection (its file descriptor) the subscriptions it holds
        self._held: dict[int, set[bytes]] = {}
        #: the XPUB's monitor: connections closed
        address = f"inproc://xpub-monitor-{uuid.uuid4().hex}"
        xpub.monitor(address, _EVENTS)
        self.monitor: zmq.Socket[Any] = context.socket(zmq.PAIR)
        self.monitor.linger = 0
        self.monitor.connect(address)
        self.refused = 0

    def take(self, frame: zmq.Frame) -> bool:
        """One message that arrived at the XPUB (every one is a single frame: longer
        messages are cut off by the XPUB's size bound); whether it was applied."""
        data = frame.bytes
        if not data or data[0] not in (_SUBSCRIBE, _CANCEL):
            return False  # not a subscription: nothing to apply
        topic = data[1:]
        peer = _source(frame)
        if data[0] == _CANCEL:
            # without a source it is libzmq's own, for a connection that closed (it has
            # dropped those already), or from one of the engine's modules, whose SUB
            # filters anyway and whose entries go when it closes: nothing to apply
            held = self._held.get(peer) if peer is not None else None
            if held is None or topic not in held:
                return False
            held.discard(topic)
            self._xpub.setsockopt(zmq.UNSUBSCRIBE, topic)
            return True
        if len(topic) > topics.MAX_TOPIC_BYTES or not _PREFIX.fullmatch(topic):
            self.refused += 1
            return False
        if peer is not None:
            held = self._held.setdefault(peer, set())
            if topic not in held and len(held) >= self._max:
                self.refused += 1
                return False
            held.add(topic)
        self._xpub.setsockopt(zmq.SUBSCRIBE, topic)
        return True

    def pump(self) -> int:
        """Take what has arrived at the XPUB, at most a batch, each subscription applied
        or refused; how many.

        Nothing goes upstream: the broker's XSUB subscribes to everything already, so a
        publisher sends all it has whatever its subscribers want."""
        self.closed()  # before a closed connection's descriptor is taken again
        xpub = self._xpub
        for n in range(MAX_BATCH):
            if not readable(xpub):
                return n
            frame = xpub.recv(NOBLOCK, copy=False)
            first = frame
            while frame.more:  # not a subscription: its parts are dropped
                frame = xpub.recv(NOBLOCK, copy=False)
            if first is frame:
                self.take(frame)
        return MAX_BATCH

    def closed(self) -> None:
        """Forget the connections that closed: what the monitor has queued. (A new
        connection that takes a closed one's descriptor before this is read starts from
        that one's count and is then forgotten once: it may hold up to twice the bound.)"""
        while readable(self.monitor):
            event = parse_monitor_message(self.monitor.recv_multipart())
            self._held.pop(int(event["value"]), None)

    def close(self) -> None:
        """Stop monitoring (before the XPUB closes)."""
        self.monitor.close(linger=0)


def _source(frame: zmq.Frame) -> int | None:
    """The file descriptor of the connection a message came in on (None for inproc and
    for libzmq's own messages)."""
    try:
        fd = int(frame.get(zmq.SRCFD))
    except zmq.ZMQError:
        return None
    return fd if fd >= 0 else None
