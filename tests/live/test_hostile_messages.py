"""Schema-valid but wrong messages published on a live service's bus: each is refused
and said on `system`; the service keeps playing."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import msgspec.msgpack as msgpack
import pytest
import zmq
from live_helpers import served


def stamp() -> bytes:
    return msgpack.encode(["stranger", 0, -1])


def track(**over: Any) -> dict[str, Any]:
    base = {
        "v": 1, "type": "track", "chain": "right-arm", "kind": "position",
        "values": {"dtype": "<f8", "shape": [1, 3]}, "accuracy": [0.02], "window": [0.0],
        "frame": [], "coarticulated": False, "key": "x", "request_id": 0, "t": 0.0,
    }  # fmt: skip
    return {**base, **over}


def deep_score(depth: int) -> str:
    return "[" * depth + "]" * depth


HOSTILE: dict[str, tuple[str, dict[str, Any], bytes]] = {
    "a track with 2 columns": (
        "target.right-arm",
        track(values={"dtype": "<f8", "shape": [1, 2]}),
        b"\0" * 16,
    ),
    "a configuration track for an arm": (
        "target.right-arm",
        track(kind="configuration", values={"dtype": "<f8", "shape": [1, 20]}),
        b"\0" * 160,
    ),
    "a track of NaN": ("target.right-arm", track(), b"\xff" * 24),
    "a Score nested 200,000 deep": (
        "command",
        {"v": 1, "type": "play", "request_id": 7, "score": deep_score(200_000)},
        b"",
    ),
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_a_wrong_message_is_refused_and_the_service_goes_on(tmp_path: Path, name: str) -> None:
    topic, header, payload = HOSTILE[name]
    with served(tmp_path) as (proc, to, streams):
        publish = proc.address("broker").split(",")[0]
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            sub = ctx.socket(zmq.SUB)
            sub.linger = 0
            sub.subscribe(b"system")
            sub.subscribe(b"event")
            sub.connect(streams)
            pub = ctx.socket(zmq.PUB)
            pub.linger = 0
            pub.connect(publish)
            time.sleep(0.5)
            pub.send_multipart([topic.encode(), msgpack.encode(header), payload, stamp()])
            heard = []
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline and sub.poll(500):
                frames = sub.recv_multipart()
                heard.append(msgpack.decode(frames[1]))
                if any(h.get("kind") in ("message-refused", "error", "unreachable") for h in heard):
                    break
            kinds = [h.get("kind") for h in heard]
            assert {"message-refused", "error", "unreachable"} & set(kinds), heard
            assert "module-failed" not in kinds
            dealer = ctx.socket(zmq.DEALER)
            dealer.linger = 0
            dealer.connect(to)
            dealer.send(msgpack.encode({"v": 1, "type": "perform", "id": "Me"}))
            assert dealer.poll(10_000)
            assert msgpack.decode(dealer.recv())["type"] == "accepted"
        finally:
            ctx.destroy(linger=0)
        assert proc.proc.poll() is None
        assert proc.stop() == 0
