"""A message that never ends, against every port of `serve`, as real processes: frames
under the size bound, every one marked "more". libzmq keeps the frames of a message until
its last, so before the front door the service grew by what the peer sent; now the
connection is closed when the message passes its bound, and the service answers on."""

from __future__ import annotations

import socket
import time
from pathlib import Path

import pytest
import zmq
import zmtp_raw
from live_helpers import rss_bytes, running, served, status_ok

#: 48 MiB in all: past every bound (the command port's and the publishers' are 8 MiB)
TOTAL = 48 << 20


def _endless(address: str, kind: str, frame_bytes: int) -> tuple[int, bool]:
    """Send frames of ``frame_bytes``, every one marked "more", until the peer closes or
    `TOTAL` bytes are sent: how many bytes were sent, and whether the connection closed."""
    peer = zmtp_raw.connect(address, kind)
    chunk = zmtp_raw.frames([b"\0" * frame_bytes] * max(1, (1 << 20) // frame_bytes))
    sent = 0
    try:
        while sent < TOTAL:
            peer.sendall(chunk)
            sent += len(chunk)
        peer.settimeout(2.0)
        closed = peer.recv(1) == b""
    except (ConnectionResetError, BrokenPipeError):
        closed = True
    except TimeoutError:
        closed = False
    finally:
        peer.close()
    return sent, closed


@pytest.mark.parametrize("port", ["commands", "publish", "streams"])
def test_serve_closes_a_message_that_never_ends(tmp_path: Path, port: str) -> None:
    with served(tmp_path) as (proc, to, streams):
        address = {
            "commands": to,
            "publish": proc.address("broker").split(",")[0],
            "streams": streams,
        }[port]
        kind = {"commands": "DEALER", "publish": "PUB", "streams": "SUB"}[port]
        # under the size bound of a frame there (a subscriber's frame is at most 512 bytes)
        frame_bytes = 256 if port == "streams" else 65536
        before = rss_bytes(proc.proc.pid)
        sent, closed = _endless(address, kind, frame_bytes)
        assert closed, f"{sent} bytes taken without an end"
        assert sent < 16 << 20  # cut near the bound, not at the end
        time.sleep(0.5)
        assert rss_bytes(proc.proc.pid) - before < 30 << 20
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            assert status_ok(ctx, to)
        finally:
            ctx.term()
        assert proc.stop() == 0


def test_the_broker_closes_a_message_that_never_ends(tmp_path: Path) -> None:
    with running("broker", "--bind", "tcp://127.0.0.1:0", cwd=tmp_path) as proc:
        publish = proc.address("broker").split(",")[0]
        before = rss_bytes(proc.proc.pid)
        sent, closed = _endless(publish, "PUB", 65536)
        assert closed and sent < 16 << 20, sent
        assert rss_bytes(proc.proc.pid) - before < 30 << 20
        assert proc.stop() == 0


def test_a_long_message_within_the_bound_still_arrives(tmp_path: Path) -> None:
    """The door passes what keeps to the bound: a 3 MiB perform text is answered (with a
    QSL error, as it is no QSL), not cut off."""
    with served(tmp_path) as (_, to, _streams):
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            import msgspec.msgpack as msgpack

            dealer = ctx.socket(zmq.DEALER)
            dealer.linger = 0
            dealer.connect(to)
            dealer.send(msgpack.encode({"v": 1, "type": "perform", "qsl": "x" * (3 << 20)}))
            assert dealer.poll(20_000)
            reply = msgpack.decode(dealer.recv())
            assert reply["type"] == "error", reply
            dealer.close()
        finally:
            ctx.term()


def _children(pid: int) -> list[int]:
    with open(f"/proc/{pid}/task/{pid}/children") as f:
        return [int(c) for c in f.read().split()]


def _cmdline(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode()
    except FileNotFoundError:
        return ""


def test_the_doors_end_with_a_service_that_is_killed(tmp_path: Path) -> None:
    """The doors' process holds the public ports: killed without a word, the service
    must not leave it listening (it sees the end of its orders socket and leaves)."""
    with served(tmp_path) as (proc, to, _streams):
        doors = [c for c in _children(proc.proc.pid) if "reactive_gest.doors" in _cmdline(c)]
        assert len(doors) == 1, [_cmdline(c) for c in _children(proc.proc.pid)]
        proc.proc.kill()
        proc.proc.wait(10)
        deadline = time.monotonic() + 10
        while _cmdline(doors[0]) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _cmdline(doors[0]), "the doors' process outlived the service"
        host, _, port = to.removeprefix("tcp://").rpartition(":")
        with socket.socket() as again:  # the port is free
            again.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            again.bind((host, int(port)))
