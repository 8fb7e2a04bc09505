"""The broker's XPUB takes subscriptions by hand (`runtime/subscriptions.py`): at most
`MAX_PER_PEER` per connection from another process, well-formed topic prefixes only."""

from __future__ import annotations

import time

import pytest
import zmq

from reactive_gest.runtime.subscriptions import MAX_PER_PEER, SubscriptionGate


@pytest.fixture
def bus():  # type: ignore[no-untyped-def]
    ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
    xpub = ctx.socket(zmq.XPUB)
    xpub.linger = 0
    gate = SubscriptionGate(xpub, ctx)
    port = xpub.bind_to_random_port("tcp://127.0.0.1")
    xpub.bind("inproc://gate-test")
    yield ctx, xpub, gate, f"tcp://127.0.0.1:{port}"
    gate.close()
    ctx.destroy(linger=0)  # with any socket a failed test left open


def _settle(gate) -> None:  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + 1.0
    while time.monotonic() < deadline:
        gate.pump()
        time.sleep(0.02)


def _received(sub, xpub, topics: list[bytes]) -> set[bytes]:  # type: ignore[no-untyped-def]
    for t in topics:
        xpub.send(t + b" x")
    got = set()
    while sub.poll(200):
        got.add(sub.recv().split(b" ")[0])
    return got


def test_a_connection_keeps_its_first_subscriptions_only(bus) -> None:  # type: ignore[no-untyped-def]
    ctx, xpub, gate, tcp = bus
    sub = ctx.socket(zmq.SUB)
    sub.linger = 0
    names = [f"t.{k:03d}".encode() for k in range(MAX_PER_PEER + 6)]
    for name in names:
        sub.subscribe(name)
    sub.connect(tcp)
    _settle(gate)
    assert _received(sub, xpub, names) == set(names[:MAX_PER_PEER])
    assert gate.refused == 6
    sub.unsubscribe(names[0])  # a cancellation frees a place
    sub.subscribe(b"late")
    _settle(gate)
    assert _received(sub, xpub, [names[0], b"late"]) == {b"late"}
    sub.close()


def test_a_new_connection_counts_from_nothing(bus) -> None:  # type: ignore[no-untyped-def]
    ctx, xpub, gate, tcp = bus
    names = [f"t.{k:03d}".encode() for k in range(MAX_PER_PEER)]
    for _ in range(3):
        sub = ctx.socket(zmq.SUB)
        sub.linger = 0
        for name in names:
            sub.subscribe(name)
        sub.connect(tcp)
        _settle(gate)
        assert _received(sub, xpub, names[-1:]) == set(names[-1:])
        sub.close()
        time.sleep(0.1)
    assert gate.refused == 0


def test_the_engine_s_own_modules_are_not_counted(bus) -> None:  # type: ignore[no-untyped-def]
    ctx, xpub, gate, _ = bus
    sub = ctx.socket(zmq.SUB)
    sub.linger = 0
    names = [f"t.{k:03d}".encode() for k in range(2 * MAX_PER_PEER)]
    for name in names:
        sub.subscribe(name)
    sub.connect("inproc://gate-test")
    _settle(gate)
    assert _received(sub, xpub, names) == set(names)
    sub.close()


def test_what_is_no_topic_prefix_is_refused(bus) -> None:  # type: ignore[no-untyped-def]
    ctx, xpub, gate, tcp = bus
    sub = ctx.socket(zmq.SUB)
    sub.linger = 0
    sub.subscribe(b"bad topic")
    sub.subscribe(b"\xff\x00")
    sub.subscribe(b"x" * 129)
    sub.subscribe(b"")  # everything: a prefix of every topic
    sub.connect(tcp)
    _settle(gate)
    assert gate.refused == 3
    assert _received(sub, xpub, [b"pose"]) == {b"pose"}
    sub.close()
