"""The bus on real sockets: addresses, arrays, garbage from a client, slow subscribers."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import zmq
import zmq.asyncio

from reactive_gest.protocols.messages import PoseFrame
from reactive_gest.runtime import AddressError, Broker, BrokerAddress, Endpoint, Incoming
from reactive_gest.runtime.wiring import wire


def test_one_base_address_names_both_broker_endpoints() -> None:
    assert BrokerAddress.parse("ipc:///tmp/x/bus") == BrokerAddress(
        "ipc:///tmp/x/bus.in", "ipc:///tmp/x/bus.out"
    )
    assert BrokerAddress.parse("tcp://127.0.0.1:5550") == BrokerAddress(
        "tcp://127.0.0.1:5550", "tcp://127.0.0.1:5551"
    )
    explicit = BrokerAddress("tcp://127.0.0.1:7000", "tcp://127.0.0.1:9000")
    assert BrokerAddress.parse(str(explicit)) == explicit
    assert BrokerAddress.parse("tcp://127.0.0.1:*") == BrokerAddress(
        "tcp://127.0.0.1:*", "tcp://127.0.0.1:*"
    )


@pytest.mark.parametrize(
    ("bad", "why"),
    [
        ("udp://x", "is not inproc"),
        ("ipc://", "no name"),
        ("tcp://127.0.0.1:65535", "port must be"),
        ("ipc:///" + "d" * 120, "too long"),
    ],
)
def test_bad_broker_addresses_say_what_is_wrong(bad: str, why: str) -> None:
    with pytest.raises(AddressError, match=why):
        BrokerAddress.parse(bad)


def on_bus(base: str, body: Callable[[zmq.asyncio.Context, BrokerAddress], object]) -> None:
    """Run ``body`` with a broker on ``base`` and a context; everything closed afterwards."""

    async def main() -> None:
        ctx = zmq.asyncio.Context()
        broker = Broker(zmq.Context.shadow(ctx.underlying), BrokerAddress.parse(base))
        try:
            await body(ctx, broker.address)  # type: ignore[misc]
        finally:
            broker.stop()
            ctx.term()

    asyncio.run(main())


async def receive_until(ep: Endpoint, want: int) -> list[Incoming]:
    got: list[Incoming] = []
    while len(got) < want:
        batch = await ep.receive(timeout=5.0)
        assert batch, "nothing arrived"
        got += [i for i in batch if not i.topic.startswith("_rt")]
    return got


@pytest.mark.parametrize("transport", ["inproc", "ipc", "tcp"])
def test_arrays_cross_the_broker_with_their_stamp(transport: str, ipc_dir: Path) -> None:
    bases = {"inproc": "inproc://t", "ipc": f"ipc://{ipc_dir}/bus", "tcp": "tcp://127.0.0.1:*"}
    base = bases[transport]

    async def body(ctx: zmq.asyncio.Context, address: BrokerAddress) -> None:
        a, b = Endpoint(ctx, address, "a"), Endpoint(ctx, address, "b")
        try:
            await wire(a, (), 5.0, base)
            await wire(b, ("pose",), 5.0, base)
            q = np.linspace(0.0, 1.0, 40)
            a.tick = 3
            for seq in range(5):
                assert a.publish("pose", PoseFrame(t=0.1, seq=seq, q=q * seq))
            got = await receive_until(b, 5)
            assert [(i.src, i.tick, i.message.seq) for i in got] == [("a", 3, s) for s in range(5)]
            assert np.array_equal(got[4].message.q, q * 4)
            assert a.take_counts() == {"pose": 5}
        finally:
            a.close()
            b.close()

    on_bus(base, body)


def test_garbage_from_a_raw_client_is_counted_and_the_subscriber_keeps_going() -> None:
    async def body(ctx: zmq.asyncio.Context, address: BrokerAddress) -> None:
        good = Endpoint(ctx, address, "good")
        sub = Endpoint(ctx, address, "sub")
        raw = ctx.socket(zmq.PUB)
        raw.setsockopt(zmq.LINGER, 0)
        raw.connect(address.publish)
        try:
            await wire(good, (), 5.0, "inproc")
            await wire(sub, ("pose",), 5.0, "inproc")
            await asyncio.sleep(0.1)  # the raw socket has no probe: give it time to connect
            for frames in (
                [b"pose"],
                [b"pose", b"\xc1", b""],
                [b"pose", b"\x80", b"", b"junk"],
                [b"pose", b"x" * 100, b"", b"", b""],
            ):
                await raw.send_multipart(frames)
            good.publish("pose", PoseFrame(t=0.0, seq=9, q=np.zeros(2)))
            got = await receive_until(sub, 1)
            assert got[0].message.seq == 9
            assert sub.rejected == 4 and sub.last_error
        finally:
            raw.close(linger=0)
            good.close()
            sub.close()

    on_bus("inproc://g", body)


def test_a_subscriber_that_never_reads_does_not_block_the_publisher() -> None:
    async def body(ctx: zmq.asyncio.Context, address: BrokerAddress) -> None:
        pub, idle = Endpoint(ctx, address, "pub", hwm=50), Endpoint(ctx, address, "idle", hwm=50)
        try:
            await wire(pub, (), 5.0, "inproc")
            await wire(idle, ("pose",), 5.0, "inproc")
            frame = PoseFrame(t=0.0, seq=0, q=np.zeros(30))
            for _ in range(20_000):  # far beyond every queue on the way: dropped, not blocked
                pub.publish("pose", frame)
            assert pub.take_counts() == {"pose": 20_000}
        finally:
            pub.close()
            idle.close()

    on_bus("inproc://slow", body)
