"""Wrong and spoofed messages on a live service's bus.

A stranger in another process publishing on the broker is dropped there: no runtime
control, no speaking as a local module, no data from non-members (a real `serve`
process, raw sockets). Messages that do reach a module (from the engine's own process or
a member) are checked by it: refused and said on `system`, and the service plays on."""

from __future__ import annotations

import asyncio
import time
from pathlib import Path
from typing import Any

import msgspec.msgpack as msgpack
import numpy as np
import pytest
import zmq
from live_helpers import served

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.service import Service
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import Event, Play, SystemEvent, TargetTrack
from reactive_gest.runtime.clock import RealTimeClock


def track(**over: Any) -> dict[str, Any]:
    base = {
        "v": 1, "type": "track", "chain": "right-arm", "kind": "position",
        "values": {"dtype": "<f8", "shape": [1, 2]}, "accuracy": [0.02], "window": [0.0],
        "frame": [], "coarticulated": False, "key": "x", "request_id": 0, "t": 0.0,
    }  # fmt: skip
    return {**base, **over}


SPOOFED: dict[str, tuple[str, str, dict[str, Any], bytes]] = {
    "stop on the clock": ("engine", "_rt.clock", {"v": 1, "type": "stop"}, b""),
    "stop for the RTC": ("engine", "_rt.ctl.rtc", {"v": 1, "type": "stop"}, b""),
    "an ended event as the RTC": (
        "rtc",
        "event",
        {
            "v": 1,
            "type": "event",
            "request_id": 1,
            "description_id": "You",
            "kind": "ended",
            "t": 0.0,
            "key": "You",
        },
        b"",
    ),
    "a module-failed as a stranger": (
        "stranger",
        "system",
        {"v": 1, "type": "system", "kind": "module-failed", "module": "right-arm"},
        b"",
    ),
    "a bad track from a non-member": ("stranger", "target.right-arm", track(), b"\0" * 16),
}


def test_a_stranger_cannot_stop_fake_or_feed_the_service(tmp_path: Path) -> None:
    with served(tmp_path) as (proc, to, streams):
        publish = proc.address("broker").split(",")[0]
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            dealer = ctx.socket(zmq.DEALER)
            dealer.connect(to)
            sub = ctx.socket(zmq.SUB)
            for t in (b"event", b"system"):
                sub.subscribe(t)
            sub.connect(streams)
            pub = ctx.socket(zmq.PUB)
            pub.connect(publish)
            time.sleep(0.5)
            dealer.send(msgpack.encode({"v": 1, "type": "perform", "id": "You"}))
            assert dealer.poll(10_000) and msgpack.decode(dealer.recv())["type"] == "accepted"
            for src, topic, header, payload in SPOOFED.values():
                stamp = msgpack.encode([src, 0, -1])
                pub.send_multipart([topic.encode(), msgpack.encode(header), payload, stamp])
            heard: list[dict[str, Any]] = []
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline and sub.poll(1000):
                heard.append(msgpack.decode(sub.recv_multipart()[1]))
                if heard[-1].get("kind") == "ended" and heard[-1].get("key") == "You":
                    break
            ended = [h for h in heard if h.get("kind") == "ended" and h.get("key") == "You"]
            assert ended and ended[0]["t"] > 1.0, heard  # the real end, not the fake one
            assert not [h for h in heard if h.get("type") == "system"], heard
            dealer.send(msgpack.encode({"v": 1, "type": "status"}))
            assert dealer.poll(5000)
            status = msgpack.decode(dealer.recv())
            assert {"rtc", "right-arm", "gateway"} <= set(status["modules"])
        finally:
            ctx.destroy(linger=0)
        assert proc.proc.poll() is None
        assert proc.stop() == 0


WRONG = {
    "a track with 2 columns": (
        "target.right-arm",
        TargetTrack(chain="right-arm", kind="position", values=np.zeros((1, 2)),
                    accuracy=[0.02], window=[0.0], key="x"),
    ),
    "a configuration track for an arm": (
        "target.right-arm",
        TargetTrack(chain="right-arm", kind="configuration", values=np.zeros((1, 20)),
                    accuracy=[0.02], window=[0.0], key="x"),
    ),
    "a track of NaN": (
        "target.right-arm",
        TargetTrack(chain="right-arm", kind="position", values=np.full((1, 3), np.nan),
                    accuracy=[0.02], window=[0.0], key="x"),
    ),
    "a Score nested 200,000 deep": (
        "command", Play(request_id=7, score="[" * 200_000 + "]" * 200_000)
    ),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(WRONG))
def test_a_wrong_message_from_inside_is_refused_and_the_service_plays_on(name: str) -> None:
    topic, message = WRONG[name]

    async def scenario() -> list[Any]:
        service = Service(load_avatar(), None, clock=RealTimeClock(100.0))
        async with service:
            engine = service.engine
            async with engine.tap(topics.SYSTEM, topics.EVENT) as tap:
                engine.publish(topic, message)
                heard = []
                for _ in range(100):
                    await engine.run(1)
                    while (got := await tap.get(0)) is not None:
                        heard.append(got.message)
                    if heard:
                        break
                await engine.run(20)  # the modules go on ticking
                assert {"rtc", "right-arm"} <= engine.coordinator.members
            return heard

    heard = asyncio.run(scenario())
    kinds = {m.kind for m in heard if isinstance(m, Event | SystemEvent)}
    assert kinds & {"message-refused", "error", "unreachable"}, heard
    assert "module-failed" not in kinds
