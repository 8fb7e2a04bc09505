"""A hostile subscriber against `serve` and `broker`, as real processes on real sockets."""

from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path

import msgspec.msgpack as msgpack
import pytest
import zmq
import zmtp_raw
from live_helpers import running, served


def rss_bytes(pid: int) -> int:
    with open(f"/proc/{pid}/status") as f:
        line = next(line for line in f if line.startswith("VmRSS"))
    return int(line.split()[1]) * 1024


def status_ok(ctx: zmq.Context[zmq.Socket[bytes]], to: str) -> bool:
    dealer = ctx.socket(zmq.DEALER)
    dealer.linger = 0
    dealer.connect(to)
    dealer.send(msgpack.encode({"v": 1, "type": "status"}))
    answered = bool(dealer.poll(5000))
    dealer.close()
    return answered


def bomb(streams: str, sizes: list[int]) -> None:
    """Subscribe to random topics of these sizes, then disconnect."""
    peer = zmtp_raw.connect(streams, "SUB")
    with contextlib.suppress(OSError):  # cut off: the point
        for size in sizes:
            zmtp_raw.subscribe(peer, os.urandom(size))
    time.sleep(1.0)
    peer.close()
    time.sleep(0.5)


@pytest.mark.parametrize("sizes", [[200_000], [1 << 20], [20_000] * 2000])
def test_serve_survives_huge_subscriptions_and_keeps_its_memory(
    tmp_path: Path, sizes: list[int]
) -> None:
    with served(tmp_path) as (proc, to, streams):
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            before = rss_bytes(proc.proc.pid)
            bomb(streams, sizes)
            assert proc.proc.poll() is None, proc.lines
            assert rss_bytes(proc.proc.pid) - before < 30 << 20
            assert status_ok(ctx, to)
        finally:
            ctx.term()
        assert proc.stop() == 0


def test_broker_survives_a_huge_subscription(tmp_path: Path) -> None:
    with running("broker", "--bind", "tcp://127.0.0.1:0", cwd=tmp_path) as proc:
        streams = proc.address("streams")
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            bomb(streams, [1 << 20])
            assert proc.proc.poll() is None, proc.lines
        finally:
            ctx.term()
        assert proc.stop() == 0


def test_a_subscriber_of_a_normal_topic_still_gets_the_pose_stream(tmp_path: Path) -> None:
    with served(tmp_path) as (proc, _, streams):
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            bomb(streams, [200_000])
            sub = ctx.socket(zmq.SUB)
            sub.linger = 0
            sub.subscribe(b"pose")
            sub.connect(streams)
            assert sub.poll(5000)
            assert sub.recv_multipart()[0] == b"pose"
            sub.close()
        finally:
            ctx.term()
        assert proc.stop() == 0
