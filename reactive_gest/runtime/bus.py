"""One participant's sockets on the bus: a PUB into the broker and a SUB out of it.

Every message goes out as ``[topic, header, payload, stamp]``: the first three frames are
the protocol's (`reactive_gest.protocols.codec`), the stamp is ``[src, seq, tick]`` in
msgpack: who published it, its number in that publisher's stream and the tick during
which it was published. The tick barrier sorts on the stamp; other clients may ignore it.
Publishing never blocks: at the high-water mark a message is dropped and counted.
"""

from __future__ import annotations

import time
from collections import Counter
from typing import Any, NamedTuple, cast

import msgspec
import zmq
import zmq.asyncio

from reactive_gest.protocols import codec
from reactive_gest.protocols.topics import check_topic

from .address import BrokerAddress
from .broker import DEFAULT_HWM
from .security import SocketSecurity

MAX_DRAIN = 256
#: Payloads from this size on are sent without a copy (do not change such an array after
#: publishing it); smaller ones are copied, which is faster for them.
ZERO_COPY_BYTES = 64 * 1024
MAX_CACHED_TOPICS = 1024
_MORE = int(zmq.NOBLOCK | zmq.SNDMORE)
_LAST = int(zmq.NOBLOCK)
_EVENTS, _POLLIN = int(zmq.EVENTS), int(zmq.POLLIN)
_STAMP_ENC = msgspec.msgpack.Encoder()
_STAMP_DEC = msgspec.msgpack.Decoder(tuple[str, int, int])
#: libzmq's send as pyzmq's backend has it, without the wrapper that handles draft
#: socket options (routing ids, groups) this bus never uses.
_send = zmq.backend.Socket.send
#: And its getsockopt, which returns a plain int (the wrapper makes `EVENTS` an enum).
_get = zmq.backend.Socket.get


class Incoming(NamedTuple):
    """A received message with its stamp (``src`` is empty for unstamped messages).

    A named tuple: built for every message received, at a fifth of a frozen dataclass's
    cost."""

    topic: str
    message: Any
    src: str
    seq: int
    tick: int


class Endpoint:
    """Connect to a broker as ``name``; `publish` is synchronous, `receive` awaits.

    ``publisher`` is a socket to publish on instead of a PUB of one's own: the XPUB of a
    broker on the same thread (`LoopBroker.publisher`), so that a message from one of the
    engine's modules reaches its subscribers in one hop, not two."""

    def __init__(
        self,
        context: zmq.asyncio.Context,
        address: BrokerAddress,
        name: str,
        *,
        hwm: int = DEFAULT_HWM,
        security: SocketSecurity | None = None,
        publisher: zmq.Socket[bytes] | None = None,
    ) -> None:
        self.name = check_topic(name)
        self._sub = context.socket(zmq.SUB)
        self._sub.setsockopt(zmq.LINGER, 0)
        self._sub.setsockopt(zmq.RCVHWM, hwm)
        self._sub.setsockopt(zmq.MAXMSGSIZE, codec.MAX_MESSAGE_BYTES)
        if security is not None:
            security.client(self._sub)
        self._pub: zmq.asyncio.Socket | None = None
        if publisher is None:
            self._pub = context.socket(zmq.PUB)
            self._pub.setsockopt(zmq.LINGER, 0)
            self._pub.setsockopt(zmq.SNDHWM, hwm)
            if security is not None:
                security.client(self._pub)
            self._pub.connect(address.publish)
            publisher = zmq.Socket.shadow(self._pub.underlying)
        self._pub_sync: zmq.Socket[bytes] = publisher
        self._sub_sync: zmq.Socket[bytes] = zmq.Socket.shadow(self._sub.underlying)
        self._sub.connect(address.subscribe)
        self.seq = 0
        self.tick = -1
        self.counts: Counter[str] = Counter()
        #: The sum of `counts` (read at every publish, kept rather than summed).
        self.counted = 0
        self.dropped = 0
        self.rejected = 0
        self.last_error = ""
        self._topics: dict[str, bytes] = {}
        self._seen_topics: dict[bytes, str] = {}

    def subscribe(self, topic: str) -> None:
        self._sub.setsockopt(zmq.SUBSCRIBE, topic.encode())

    def publish(self, topic: str, message: Any, *, count: bool = True) -> bool:
        """Send ``message`` on ``topic``; False if the high-water mark dropped it.

        ``count=False`` is for the runtime's own control messages, which the barrier
        does not count."""
        header, payload = codec.encode(message)
        stamp = _STAMP_ENC.encode((self.name, self.seq, self.tick))
        sock = self._pub_sync
        try:  # frame by frame with plain int flags: a third of send_multipart's cost
            _send(sock, self._topic_bytes(topic), _MORE)
            _send(sock, header, _MORE)
            if len(payload) < ZERO_COPY_BYTES:
                _send(sock, payload, _MORE)
            else:
                _send(sock, payload, _MORE, False)
            _send(sock, stamp, _LAST)
        except zmq.Again:
            self.dropped += 1
            return False
        self.seq += 1
        if count:
            self.counts[topic] += 1
            self.counted += 1
        return True

    def _topic_bytes(self, topic: str) -> bytes:
        cached = self._topics.get(topic)
        if cached is None:
            cached = self._topics[topic] = check_topic(topic).encode()
        return cached

    def take_counts(self) -> dict[str, int]:
        """The per-topic counts published since the last call (for a tick's end)."""
        out = dict(self.counts)
        self.counts.clear()
        self.counted = 0
        return out

    async def receive(self, timeout: float | None = None) -> list[Incoming]:
        """Wait for at least one valid message (or ``timeout`` s), then take what is queued.

        An empty list means the time ran out; rejected messages are only counted."""
        out = self.take_queued()  # a queued message never costs a loop iteration
        if out:
            return out
        deadline = None if timeout is None else time.monotonic() + timeout
        while not out:
            if deadline is not None:
                left = max(deadline - time.monotonic(), 0.0)
                if not await self._sub.poll(int(left * 1000)):
                    return out
            self._accept(await self._sub.recv_multipart(), out)
            self._drain(out)
        return out

    def take_queued(self) -> list[Incoming]:
        """What has already arrived (at most a batch), without waiting."""
        out: list[Incoming] = []
        self._drain(out)
        return out

    def take(self, n: int) -> list[Incoming]:
        """At most the next ``n`` messages, fewer if the socket runs out, without waiting.

        For a reader that knows that many are there (the virtual clock's counts): it
        skips the look at the socket's events before each message, a system call or two
        in libzmq; a receive that finds nothing costs about as much, once."""
        out: list[Incoming] = []
        for _ in range(min(n, MAX_DRAIN)):
            try:
                frames = self._frames()
            except zmq.Again:
                break
            self._accept(frames, out)
        return out

    def _drain(self, out: list[Incoming]) -> None:
        """One look at the socket's events per message, then its frames (`_frames`): with
        each `more` flag read from its frame, half the cost of ``recv_multipart(NOBLOCK)``
        in a loop (every socket option read through pyzmq's wrapper costs an enum)."""
        sock = self._sub_sync
        for _ in range(MAX_DRAIN):
            if not cast(int, _get(sock, _EVENTS)) & _POLLIN:
                return
            self._accept(self._frames(), out)

    def _frames(self) -> list[bytes]:
        """The frames of the next message (`zmq.Again` if there is none), each frame's
        `more` flag read from the frame, not asked of the socket."""
        recv = self._sub_sync.recv
        frame = recv(_LAST, copy=False)
        frames = [frame.bytes]
        while frame.more:
            frame = recv(_LAST, copy=False)
            frames.append(frame.bytes)
        return frames

    def _accept(self, frames: list[bytes], out: list[Incoming]) -> None:
        """Decode one message; a bad one is counted and remembered, never raised."""
        try:
            if len(frames) not in (3, 4):
                raise codec.ProtocolError("framing", f"expected 3 or 4 frames, got {len(frames)}")
            topic = self._seen_topics.get(frames[0])
            if topic is None:
                topic = codec.decode_topic(frames[0])
                if len(self._seen_topics) < MAX_CACHED_TOPICS:
                    self._seen_topics[frames[0]] = topic
            message = codec.decode(frames[1], frames[2])
            src, seq, tick = ("", 0, -1)
            if len(frames) == 4:
                src, seq, tick = _STAMP_DEC.decode(frames[3])
        except (codec.ProtocolError, msgspec.DecodeError) as exc:
            self.rejected += 1
            self.last_error = str(exc)
            return
        out.append(Incoming(topic, message, src, seq, tick))

    def close(self) -> None:
        if self._pub is not None:
            self._pub.close(linger=0)
        self._sub.close(linger=0)
