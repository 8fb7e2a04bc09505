"""A module that dies mid-performance: its request ends with an error, new requests for
its chains are refused until it rejoins, then accepted again (real processes)."""

from __future__ import annotations

import signal
import time
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import msgspec.msgpack as msgpack
import zmq
from live_helpers import THANKS, running

from reactive_gest.modules.service import free_port

MODULES = ("rtc", "right-arm", "left-arm", "right-hand", "left-hand")


class Client:
    def __init__(self, ctx: zmq.Context[zmq.Socket[bytes]], to: str, streams: str) -> None:
        self.dealer = ctx.socket(zmq.DEALER)
        self.dealer.connect(to)
        self.sub = ctx.socket(zmq.SUB)
        for topic in (b"event", b"system"):
            self.sub.subscribe(topic)
        self.sub.connect(streams)

    def ask(self, **command: Any) -> dict[str, Any]:
        self.dealer.send(msgpack.encode({"v": 1, **command}))
        assert self.dealer.poll(20_000)
        return dict(msgpack.decode(self.dealer.recv()))

    def until(self, seconds: float, done: Any) -> list[dict[str, Any]]:
        heard: list[dict[str, Any]] = []
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if self.sub.poll(200):
                heard.append(msgpack.decode(self.sub.recv_multipart()[1]))
                if done(heard[-1]):
                    return heard
        raise AssertionError(f"not heard within {seconds} s: {heard[-10:]}")


def test_a_dead_module_ends_its_request_and_blocks_its_chains_until_it_rejoins(
    tmp_path: Path,
) -> None:
    gate = f"tcp://127.0.0.1:{free_port('127.0.0.1')}"
    ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
    with ExitStack() as stack:
        broker = stack.enter_context(running("broker", "--bind", "tcp://127.0.0.1:0", cwd=tmp_path))
        base, streams = broker.address("broker"), broker.address("streams")
        client = Client(ctx, gate, streams)
        time.sleep(0.3)
        procs = {m: stack.enter_context(running("run", m, "--broker", base, cwd=tmp_path))
                 for m in MODULES}  # fmt: skip
        stack.enter_context(running("run", "gateway", "--broker", base, "--bind", gate,
                                    cwd=tmp_path))  # fmt: skip
        joined: set[str] = set()
        client.until(30, lambda h: (h.get("kind") == "module-joined" and joined.add(h["module"]))
                     or joined >= {*MODULES, "gateway"})  # fmt: skip
        reply = client.ask(type="perform", qsl=THANKS.read_text())
        assert reply["type"] == "accepted", reply
        rid, root = reply["request_id"], reply["root"]
        client.until(10, lambda h: h.get("kind") == "started" and h.get("request_id") == rid)
        procs["right-arm"].proc.send_signal(signal.SIGKILL)
        heard = client.until(15, lambda h: h.get("kind") == "ended" and h.get("key") == root)
        errors = [h for h in heard if h.get("kind") == "error" and h.get("request_id") == rid]
        assert errors and "right-arm" in errors[0]["detail"], heard
        refused = client.ask(type="perform", qsl=THANKS.read_text())
        assert refused["type"] == "error" and refused["reason"] == "unavailable", refused
        assert client.ask(type="status")["playing"] == []
        stack.enter_context(running("run", "right-arm", "--broker", base, cwd=tmp_path))
        client.until(20, lambda h: h.get("kind") == "module-joined" and h["module"] == "right-arm")
        again = client.ask(type="perform", qsl=THANKS.read_text())
        assert again["type"] == "accepted", again
    ctx.destroy(linger=0)
