"""`status` tells a client the clock's rate, lateness and missed ticks, and the pose's
joints; missed ticks are reported on `system` as `overrun`."""

from __future__ import annotations

import asyncio
import time

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.service import Service
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import Status, StatusReply, SystemEvent
from reactive_gest.runtime.clock import RealTimeClock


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
