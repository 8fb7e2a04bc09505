"""When the broker dies, modules still stop on a signal, and rejoin a broker that comes
back at the same address (real processes)."""

from __future__ import annotations

import signal
import time
from pathlib import Path

import msgspec.msgpack as msgpack
import zmq
from live_helpers import running

from reactive_gest.modules.service import free_port


def joined(streams: str, wanted: set[str], seconds: float) -> set[str]:
    ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
    sub = ctx.socket(zmq.SUB)
    sub.subscribe(b"system")
    sub.connect(streams)
    seen: set[str] = set()
    deadline = time.monotonic() + seconds
    while seen < wanted and time.monotonic() < deadline:
        if sub.poll(200):
            news = msgpack.decode(sub.recv_multipart()[1])
            if news.get("kind") == "module-joined":
                seen.add(news["module"])
    ctx.destroy(linger=0)
    return seen


def test_modules_outlive_their_broker_stop_on_signals_and_rejoin(tmp_path: Path) -> None:
    port = free_port("127.0.0.1")
    base = f"tcp://127.0.0.1:{port}"
    with running("broker", "--bind", base, cwd=tmp_path) as broker:
        streams = broker.address("streams")
        with running("run", "left-arm", "--broker", base, cwd=tmp_path) as arm, \
                running("run", "rtc", "--broker", base, cwd=tmp_path) as rtc:  # fmt: skip
            assert joined(streams, {"left-arm", "rtc"}, 20) == {"left-arm", "rtc"}
            broker.proc.send_signal(signal.SIGKILL)
            broker.proc.wait()
            time.sleep(0.5)
            started = time.monotonic()
            assert rtc.stop(signal.SIGTERM, timeout=10) == 0
            assert time.monotonic() - started < 3
            with running("broker", "--bind", base, cwd=tmp_path) as again:
                assert joined(again.address("streams"), {"left-arm"}, 20) == {"left-arm"}
                assert arm.stop(signal.SIGINT, timeout=10) == 0
                assert again.stop() == 0
