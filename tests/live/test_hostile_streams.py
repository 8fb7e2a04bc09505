"""A hostile subscriber against `serve` and `broker`, as real processes on real sockets."""

from __future__ import annotations

import contextlib
import os
import socket
import time
from pathlib import Path

import pytest
import zmq
import zmtp_raw
from live_helpers import rss_bytes, running, served, status_ok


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


def _flood(streams: str, count: int, size: int) -> socket.socket:
    """A connection that has sent `count` distinct well-formed subscriptions of `size`
    bytes (given a moment to be taken in), left open."""
    peer = zmtp_raw.connect(streams, "SUB")
    for k in range(count):
        zmtp_raw.subscribe(peer, f"{k:0{size}d}".encode())
    time.sleep(2.0)
    return peer


def test_serve_holds_few_subscriptions_of_one_connection(tmp_path: Path) -> None:
    """50,000 distinct 120-byte subscriptions on one connection: libzmq stored every one
    (about 490 MB, freed only at the disconnect); now the first 64 are kept and the rest
    refused, so the service's memory barely moves while the connection is open."""
    with served(tmp_path) as (proc, to, streams):
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            before = rss_bytes(proc.proc.pid)
            peer = _flood(streams, 50_000, 120)
            grown = rss_bytes(proc.proc.pid) - before
            assert grown < 20 << 20, grown
            assert status_ok(ctx, to)
            peer.close()
        finally:
            ctx.term()
        assert proc.stop() == 0


def test_a_subscriber_past_the_cap_gets_nothing_on_the_topics_refused(tmp_path: Path) -> None:
    """A SUB that subscribes to 64 other topics first and then to `pose` gets no pose
    frames; one that reconnects starts its count again and gets them."""
    with served(tmp_path) as (proc, _, streams):
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            sub = ctx.socket(zmq.SUB)
            sub.linger = 0
            for k in range(64):
                sub.subscribe(f"nothing.{k}".encode())
            sub.subscribe(b"pose")
            sub.connect(streams)
            assert not sub.poll(1500)
            sub.close()
            again = ctx.socket(zmq.SUB)
            again.linger = 0
            again.subscribe(b"pose")
            again.connect(streams)
            assert again.poll(5000)
            assert again.recv_multipart()[0] == b"pose"
            again.close()
        finally:
            ctx.term()
        assert proc.stop() == 0


def test_the_broker_bounds_subscriptions_too(tmp_path: Path) -> None:
    """The standalone broker (its thread, not the engine's loop) takes them by hand too:
    a bus member still gets what it subscribes to, a flood is refused."""
    with running("broker", "--bind", "tcp://127.0.0.1:0", cwd=tmp_path) as proc:
        streams = proc.address("streams")
        before = rss_bytes(proc.proc.pid)
        peer = _flood(streams, 20_000, 120)
        grown = rss_bytes(proc.proc.pid) - before
        assert grown < 20 << 20, grown
        peer.close()
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            sub = ctx.socket(zmq.SUB)
            sub.linger = 0
            sub.subscribe(b"_rt.clock")
            sub.connect(streams)
            assert sub.poll(5000), proc.lines  # the broker's clock ticks on
            sub.close()
        finally:
            ctx.term()
        assert proc.stop() == 0
