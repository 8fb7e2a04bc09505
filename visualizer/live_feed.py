"""The pose stream of a running engine, read on a thread of its own into a `LatestPose`.

Two SUB sockets: one for `pose` with a tiny receive queue (a pose that cannot be drawn in
time is worth nothing: the newest replaces it) and one for `event` with a deep one (a
`started` event must not be lost, it sets the caption). The thread only decodes and
offers, so it keeps up with a 100 Hz stream however slowly the window draws, and a
viewer that stops reading costs the engine nothing: ZeroMQ's publisher drops for a full
subscriber, it never waits for one. ZeroMQ reconnects by itself when the engine comes
back at the same address; a pose whose time goes back marks the engine's restart.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np
import zmq
from zmq.utils.monitor import recv_monitor_message

from reactive_gest.modules.curve import Curve
from reactive_gest.protocols import codec, topics
from reactive_gest.protocols.messages import Event, PoseBlock, PoseFrame
from reactive_gest.runtime.address import wants_ipv6

from .live_caption import LiveCaption
from .viewer import LatestPose, ViewPose

POSE_HWM = 4
EVENT_HWM = 10_000
POLL_MS = 50


class FeedError(ValueError):
    """An address the viewer cannot connect to."""


class PoseFeed:
    """Subscribes at ``address`` (the streams address `serve` prints); ``start``, ``close``."""

    def __init__(self, address: str, joints: int, *, curve: Curve | None = None) -> None:
        self.address, self.joints = address, joints
        self.slot = LatestPose()
        self.caption = LiveCaption()
        self.received = self.refused = self.restarts = 0
        self.last_heard: float | None = None  # time.monotonic() of the last pose
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._last_seq: int | None = None
        self._broken = False  # the pose connection broke since the last pose
        self._ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        self._ctx.setsockopt(zmq.IPV6, wants_ipv6(address))
        try:
            self._poses = self._socket(topics.POSE, POSE_HWM, curve)
            self._events = self._socket(topics.EVENT, EVENT_HWM, curve)
        except zmq.ZMQError as exc:
            self._ctx.destroy(linger=0)
            raise FeedError(f"cannot subscribe at {address!r}: {exc}") from None
        self._monitor = self._poses.get_monitor_socket(zmq.EVENT_DISCONNECTED)
        self._thread = threading.Thread(target=self._run, name="pose-feed", daemon=True)

    def _socket(self, topic: str, hwm: int, curve: Curve | None) -> zmq.Socket[bytes]:
        sock = self._ctx.socket(zmq.SUB)
        sock.setsockopt(zmq.LINGER, 0)
        sock.setsockopt(zmq.RCVHWM, hwm)
        sock.setsockopt(zmq.MAXMSGSIZE, codec.MAX_MESSAGE_BYTES)
        sock.setsockopt(zmq.RECONNECT_IVL, 100)
        sock.setsockopt(zmq.RECONNECT_IVL_MAX, 1000)
        sock.setsockopt(zmq.HEARTBEAT_IVL, 1000)  # a remote engine that vanishes is noticed
        sock.setsockopt(zmq.HEARTBEAT_TIMEOUT, 3000)
        if curve is not None:
            curve.client(sock)
        sock.setsockopt(zmq.SUBSCRIBE, topic.encode())
        sock.connect(self.address)
        return sock

    def start(self) -> PoseFeed:
        self._thread.start()
        return self

    def silent_for(self) -> float:
        """Seconds since the last pose (infinite before the first)."""
        with self._lock:
            heard = self.last_heard
        return float("inf") if heard is None else time.monotonic() - heard

    def caption_text(self) -> str:
        with self._lock:
            return self.caption.text

    def _run(self) -> None:
        poller = zmq.Poller()
        poller.register(self._poses, zmq.POLLIN)
        poller.register(self._events, zmq.POLLIN)
        poller.register(self._monitor, zmq.POLLIN)
        while not self._stop.is_set():
            for sock, _ in poller.poll(POLL_MS):
                if sock is self._monitor:
                    self._disconnected()
                    continue
                while not self._stop.is_set():  # drain: only the newest pose matters
                    try:
                        frames = sock.recv_multipart(zmq.NOBLOCK, copy=True)
                    except zmq.Again:
                        break
                    self._hear(frames)
        self._close_sockets()

    def _disconnected(self) -> None:
        while True:
            try:
                recv_monitor_message(self._monitor, zmq.NOBLOCK)
            except zmq.Again:
                return
            with self._lock:
                self._broken = True

    def _close_sockets(self) -> None:
        self._poses.disable_monitor()
        self._monitor.close(linger=0)
        self._poses.close(linger=0)
        self._events.close(linger=0)

    def _hear(self, frames: list[Any]) -> None:
        try:
            topic, msg = codec.decode_frames(frames[:3], PoseFrame | PoseBlock | Event)
        except codec.ProtocolError:
            self.refused += 1
            return
        if isinstance(msg, Event) and topics.matches(topics.EVENT, topic):
            with self._lock:
                self.caption.hear(msg)
        elif isinstance(msg, PoseFrame) and topic == topics.POSE:
            self._show(msg.t, msg.seq, np.asarray(msg.q, dtype=np.float64))
        elif isinstance(msg, PoseBlock) and topic == topics.POSE:
            q = np.asarray(msg.q, dtype=np.float64)
            if q.ndim != 2 or not len(q) or len(q) != len(msg.t):
                self.refused += 1
                return
            self._show(msg.t[-1], msg.seq + len(q) - 1, q[-1])  # a viewer shows the newest

    def _show(self, t: float, seq: int, q: np.ndarray) -> None:
        if q.shape != (self.joints,) or not np.all(np.isfinite(q)):
            self.refused += 1
            return
        now = time.monotonic()
        with self._lock:
            if self._restarted(seq):
                self.restarts += 1
                self.caption.reset()
            self._broken = False
            self._last_seq = seq
            self.last_heard = now
            self.received += 1
        self.slot.offer(ViewPose(t=t, seq=seq, q=q))

    def _restarted(self, seq: int) -> bool:
        """Whether ``msg`` comes from a new run of the engine: the connection broke since
        the last pose (the engine went away; a paused one keeps it), or the sequence went
        back (a new run that came back before the break was noticed)."""
        if self._last_seq is None:
            return False
        return self._broken or seq < self._last_seq

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2)
        else:
            self._close_sockets()
        self._ctx.term()
