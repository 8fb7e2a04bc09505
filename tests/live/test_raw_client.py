"""A client written only against protocols/PROTOCOL.md (raw pyzmq and msgpack, not the
project's codec; msgspec's untyped msgpack functions serve as the msgpack library) driving a real `reactive-gest serve` process on free ports."""

from __future__ import annotations

import signal
import time
from collections.abc import Iterator
from typing import Any

import msgspec.msgpack as msgpack  # untyped: plain msgpack, not the project's codec
import pytest
import zmq
from live_helpers import Process, served

WAIT_MS = 10_000
ASK = "right-arm"
POINT = """begin gesture Point
  parbegin elementary-gesture
    begin seq-gestem
      pointing(point(right-forward, distal))
    end seq-gestem
  parend elementary-gesture
end gesture
"""


class Raw:
    """DEALER for commands, SUB for the streams, msgpack by hand."""

    def __init__(self, commands: str, streams: str) -> None:
        self.ctx = zmq.Context()
        self.dealer = self.ctx.socket(zmq.DEALER)
        self.dealer.linger = 0
        self.dealer.connect(commands)
        self.sub = self.ctx.socket(zmq.SUB)
        self.sub.linger = 0
        for topic in (b"event", b"pose", b"system"):
            self.sub.subscribe(topic)
        self.sub.connect(streams)

    def ask_frames(self, frames: list[bytes]) -> dict[str, Any]:
        self.dealer.send_multipart(frames)
        assert self.dealer.poll(WAIT_MS), "no reply"
        (reply,) = self.dealer.recv_multipart()
        out: dict[str, Any] = msgpack.decode(reply)
        return out

    def ask(self, **command: Any) -> dict[str, Any]:
        return self.ask_frames([msgpack.encode({"v": 1, **command})])

    def stream(self, seconds: float) -> Iterator[tuple[str, dict[str, Any], bytes]]:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if not self.sub.poll(100):
                continue
            topic, header, payload, stamp = self.sub.recv_multipart()
            assert msgpack.decode(stamp)[0]  # [src, seq, tick]
            yield topic.decode(), msgpack.decode(header), payload

    def close(self) -> None:
        self.dealer.close()
        self.sub.close()
        self.ctx.term()


@pytest.fixture(scope="module")
def service(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Process, Raw]]:
    with served(tmp_path_factory.mktemp("serve")) as (proc, commands, streams):
        raw = Raw(commands, streams)
        try:
            yield proc, raw
        finally:
            raw.close()
            assert proc.stop(signal.SIGTERM) == 0


def events_until_ended(raw: Raw, reply: dict[str, Any], seconds: float) -> list[dict[str, Any]]:
    seen = []
    for topic, msg, _ in raw.stream(seconds):
        if topic == "event" and msg["request_id"] == reply["request_id"]:
            seen.append(msg)
            if msg["kind"] == "ended" and msg["key"] == reply["root"]:
                return seen
    raise AssertionError(f"request {reply['request_id']} did not end: {seen}")


def test_perform_is_answered_at_once_with_estimates_and_its_events_follow(service: Any) -> None:
    _, raw = service
    time.sleep(0.3)  # the subscription reaches the service
    reply = raw.ask(type="perform", id="Thank you", ref="a")
    assert reply["type"] == "accepted" and reply["ref"] == "a" and reply["v"] == 1
    est = reply["estimates"]
    assert est[0]["description_id"] == "Thank you" and est[0]["duration"] > 0.3
    events = events_until_ended(raw, reply, 15.0)
    started = next(e for e in events if e["kind"] == "started" and e["key"] == reply["root"])
    # on the engine's clock; a few ticks more where a loaded machine stalls the service
    # and the clock skips the ticks it missed
    assert started["t"] == pytest.approx(est[0]["start"], abs=0.2)
    assert {e["kind"] for e in events} >= {"started", "ended", "reached"}


def test_pose_frames_carry_a_little_endian_float64_array_as_their_payload(service: Any) -> None:
    _, raw = service
    frames = [(m, p) for t, m, p in raw.stream(0.5) if t == "pose"]
    assert len(frames) >= 10
    header, payload = frames[-1]
    assert header["q"]["dtype"] == "<f8"
    (n,) = header["q"]["shape"]
    assert len(payload) == 8 * n and n > 40
    seqs = [m["seq"] for m, _ in frames]
    assert seqs == sorted(seqs)


def test_qsl_errors_come_back_with_positions_as_check_prints_them(service: Any) -> None:
    _, raw = service
    reply = raw.ask(type="perform", qsl=POINT.replace("right-forward", "rigth-forward"))
    assert reply["type"] == "error" and reply["reason"] == "qsl"
    (d, *_) = reply["diagnostics"]
    assert (d["source"], d["line"], d["column"]) == ("<perform>", 4, 22)
    assert "^" in d["text"] and d["text"].startswith("<perform>:4:22: error:")


def test_an_unknown_id_is_refused_by_name(service: Any) -> None:
    _, raw = service
    reply = raw.ask(type="perform", id="Nobody")
    assert reply["type"] == "error" and reply["reason"] == "unknown-id"
    assert "Nobody" in reply["diagnostics"][0]["message"]


BAD_REQUESTS = {
    "not msgpack": [b"\xc1\xc1\xc1"],
    "not a map": [msgpack.encode([1, 2, 3])],
    "unknown type": [msgpack.encode({"v": 1, "type": "dance"})],
    "unknown version": [msgpack.encode({"v": 99, "type": "status"})],
    "missing field": [msgpack.encode({"v": 1, "type": "load"})],
    "extra field": [msgpack.encode({"v": 1, "type": "status", "colour": "red"})],
    "wrong field type": [msgpack.encode({"v": 1, "type": "perform", "mode": 3})],
    "bad mode": [msgpack.encode({"v": 1, "type": "perform", "id": "You", "mode": "later"})],
    "two frames": [msgpack.encode({"v": 1, "type": "status"}), b"more"],
    "empty frame": [b""],
    "oversized": [msgpack.encode({"v": 1, "type": "load", "text": "#" * (5 << 20)})],
}


@pytest.mark.parametrize("frames", BAD_REQUESTS.values(), ids=BAD_REQUESTS.keys())
def test_every_kind_of_bad_request_gets_a_protocol_error_and_the_service_goes_on(
    service: Any, frames: list[bytes]
) -> None:
    _, raw = service
    before = raw.ask(type="status")["dropped"]
    reply = raw.ask_frames(frames)
    assert reply["type"] == "error" and reply["reason"] == "protocol", reply
    assert reply["diagnostics"][0]["message"]
    after = raw.ask(type="status")
    assert after["type"] == "status-reply" and after["dropped"] == before + 1


def test_both_qsl_and_id_or_neither_is_invalid(service: Any) -> None:
    _, raw = service
    for fields in ({}, {"qsl": POINT, "id": "You"}):
        assert raw.ask(type="perform", **fields)["reason"] == "invalid"


def test_after_an_id_never_issued_is_refused(service: Any) -> None:
    _, raw = service
    reply = raw.ask(type="perform", id="You", mode="after", after=10**9)
    assert reply["type"] == "error" and reply["reason"] == "unknown-id"


def test_load_then_perform_by_id_and_estimate_without_motion(service: Any) -> None:
    _, raw = service
    loaded = raw.ask(type="load", text=POINT, name="point.qsl")
    assert loaded["type"] == "accepted" and loaded["loaded"] == ["Point"]
    est = raw.ask(type="estimate", id="Point")
    assert est["request_id"] == 0 and est["estimates"][0]["start"] == 0.0
    status = raw.ask(type="status")
    assert status["playing"] == [] and status["queued"] == []


def test_a_subscriber_that_never_reads_does_not_stall_the_engine(service: Any) -> None:
    proc, raw = service
    stuck = raw.ctx.socket(zmq.SUB)
    stuck.linger = 0
    stuck.rcvhwm = 1
    stuck.subscribe(b"")
    stuck.connect(proc.address("streams"))
    try:
        time.sleep(0.3)
        reply = raw.ask(type="perform", id="Me")
        events = events_until_ended(raw, reply, 15.0)
        assert events[-1]["kind"] == "ended"
        assert sum(t == "pose" for t, _, _ in raw.stream(0.3)) >= 5
    finally:
        stuck.close()
