"""`status` tells a client the clock's rate, lateness and missed ticks, and the pose's
joints; missed ticks are reported on `system` as `overrun`."""

from __future__ import annotations

import asyncio
import time
from pathlib import Path

import msgspec.msgpack as msgpack
import zmq
from live_helpers import served

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.client_budget import BURST as BURST_TOKENS
from reactive_gest.modules.service import Service
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import Status, StatusReply, SystemEvent
from reactive_gest.runtime.clock import RealTimeClock

BURST = int(BURST_TOKENS)


def test_a_stalled_loop_is_reported_as_overrun_and_shows_in_status() -> None:
    async def scenario() -> tuple[StatusReply, StatusReply, list[SystemEvent]]:
        service = Service(load_avatar(), None, clock=RealTimeClock(100.0))
        async with service:
            engine = service.engine
            async with engine.tap(topics.SYSTEM) as tap:
                await engine.run(20)
                before = service.gateway.submit(Status())
                time.sleep(0.2)  # the loop is held: about 20 ticks are missed
                await engine.run(20)
                after = service.gateway.submit(Status())
                news = []
                while (got := await tap.get(0.1)) is not None:
                    news.append(got.message)
        assert isinstance(before, StatusReply) and isinstance(after, StatusReply)
        return before, after, [n for n in news if isinstance(n, SystemEvent)]

    before, after, news = asyncio.run(scenario())
    assert before.rate_hz == 100.0 and before.missed == 0
    assert len(before.joints) == 54 and before.joints == list(load_avatar().joint_names)
    assert after.missed >= 15 and after.late_max < 0.2
    overruns = [n for n in news if n.kind == "overrun"]
    assert len(overruns) == 1 and "ticks missed" in overruns[0].detail


def test_a_client_past_its_budget_is_told_busy_and_others_are_served(tmp_path: Path) -> None:
    with served(tmp_path) as (proc, to, _):
        ctx: zmq.Context[zmq.Socket[bytes]] = zmq.Context()
        try:
            fast, calm = ctx.socket(zmq.DEALER), ctx.socket(zmq.DEALER)
            for s in (fast, calm):
                s.connect(to)
            for _ in range(400):  # all at once: far past a burst
                fast.send(msgpack.encode({"v": 1, "type": "status"}))
            reasons = []
            while len(reasons) < 400 and fast.poll(5000):
                reasons.append(msgpack.decode(fast.recv()).get("reason", "ok"))
            assert len(reasons) == 400 and {"ok", "busy"} == set(reasons)
            assert reasons[:BURST] == ["ok"] * BURST
            calm.send(msgpack.encode({"v": 1, "type": "status"}))
            assert calm.poll(5000) and msgpack.decode(calm.recv())["type"] == "status-reply"
        finally:
            ctx.destroy(linger=0)
        assert proc.stop() == 0
