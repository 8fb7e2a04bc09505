"""A blocking client of the live service: commands to the gateway, the streams back.

What `reactive-gest send` uses; a program in another language does the same with any
ZeroMQ and msgpack library (protocols/PROTOCOL.md).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from types import TracebackType
from typing import Any

import zmq

from ..protocols import codec, topics
from ..protocols.messages import Command, Event, Feedback, Reply, SystemEvent
from ..runtime.address import wants_ipv6
from .curve import Curve

#: The streams a client listens to by default.
STREAMS = (topics.EVENT, topics.SYSTEM)


class Client:
    """A DEALER to the gateway; `request` sends one command and waits for its reply."""

    def __init__(self, address: str, *, curve: Curve | None = None, timeout: float = 5.0) -> None:
        self._ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        self._ctx.setsockopt(zmq.IPV6, wants_ipv6(address))
        self._sock = self._ctx.socket(zmq.DEALER)
        self._sock.setsockopt(zmq.LINGER, 0)
        self._sock.setsockopt(zmq.MAXMSGSIZE, codec.MAX_MESSAGE_BYTES)
        if curve is not None:
            curve.client(self._sock)
        self._sock.connect(address)
        self.address, self.timeout, self.curve = address, timeout, curve
        self._sub: zmq.Socket[bytes] | None = None

    def request(self, command: Command) -> Reply:
        """The reply to ``command``; `TimeoutError` when none comes within the timeout."""
        header, _ = codec.encode(command)
        self._sock.send(header)
        if not self._sock.poll(int(self.timeout * 1000)):
            raise TimeoutError(f"no reply from {self.address} within {self.timeout:g} s")
        reply: Reply = codec.decode(self._sock.recv(), b"", Reply)
        return reply

    def subscribe(self, streams: str, topics_: tuple[str, ...] = STREAMS) -> None:
        """Listen to ``topics_`` at the broker's subscribe address ``streams``."""
        sub = self._ctx.socket(zmq.SUB)
        sub.setsockopt(zmq.LINGER, 0)
        sub.setsockopt(zmq.RCVHWM, 10_000)
        sub.setsockopt(zmq.MAXMSGSIZE, codec.MAX_MESSAGE_BYTES)
        if self.curve is not None:
            self.curve.client(sub)
        for t in topics_:
            sub.setsockopt(zmq.SUBSCRIBE, t.encode())
        sub.connect(streams)
        self._sub = sub

    def messages(self, timeout: float) -> Iterator[tuple[str, Any]]:
        """``(topic, message)`` as they come, until ``timeout`` s pass without one."""
        if self._sub is None:
            raise RuntimeError("subscribe first")
        while self._sub.poll(int(timeout * 1000)):
            frames = self._sub.recv_multipart()
            try:
                yield codec.decode_frames(frames[:3])
            except codec.ProtocolError:
                continue

    def events(self, timeout: float) -> Iterator[Event | SystemEvent | Feedback]:
        """Events, system news and BML feedback, as they come."""
        for _, message in self.messages(timeout):
            if isinstance(message, Event | SystemEvent | Feedback):
                yield message

    def wait_connected(self, timeout: float = 1.0) -> None:
        """Give a fresh subscription a moment to reach the broker (ZeroMQ connects lazily)."""
        time.sleep(min(timeout, 0.3))

    def close(self) -> None:
        self._sock.close(linger=0)
        if self._sub is not None:
            self._sub.close(linger=0)
        self._ctx.term()

    def __enter__(self) -> Client:
        return self

    def __exit__(
        self, et: type[BaseException] | None, ev: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
