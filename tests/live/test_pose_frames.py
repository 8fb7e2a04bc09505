"""A pose frame labelled t holds the chains' states for t, under either clock: what a
viewer or a client lining a frame up with events relies on (the service's module order,
docs/runtime.md, "Under the real clock")."""

from __future__ import annotations

import asyncio
from functools import cache
from typing import Any

import numpy as np
import pytest
from live_helpers import THANKS

from reactive_gest.avatar import Avatar, load_avatar
from reactive_gest.modules.service import Service
from reactive_gest.protocols import topics
from reactive_gest.protocols.messages import ChainState, Load, Perform, PoseFrame
from reactive_gest.runtime import Module
from reactive_gest.runtime.clock import Clock, RealTimeClock, VirtualClock

RATE = 100.0


@cache
def avatar() -> Avatar:
    return load_avatar()


class Listener(Module):
    """Keeps every arm state and pose frame it hears."""

    subscriptions = (topics.state("right-arm"), topics.state("left-arm"), topics.POSE)
    receives_ticks = False

    def __init__(self) -> None:
        super().__init__("listener")
        self.states: list[ChainState] = []
        self.frames: list[PoseFrame] = []

    async def on_message(self, topic: str, message: Any) -> None:
        if isinstance(message, ChainState):
            self.states.append(message)
        elif isinstance(message, PoseFrame):
            self.frames.append(message)


def listen(clock: Clock, seconds: float) -> Listener:
    """Perform a sign that moves the right arm and listen for ``seconds``."""

    async def go() -> Listener:
        listener = Listener()
        service = Service(avatar(), None, clock=clock, extra=[listener])
        async with service:
            service.gateway.submit(Load(text=THANKS.read_text(), name="thanks.qsl"))
            service.gateway.submit(Perform(id="You"))
            await service.engine.run(round(seconds * RATE))
        return listener

    return asyncio.run(go())


@pytest.mark.parametrize("kind", ["virtual", "real"])
def test_a_pose_frame_holds_each_arm_s_latest_state_at_its_time(kind: str) -> None:
    clock: Clock = VirtualClock(RATE) if kind == "virtual" else RealTimeClock(RATE)
    heard = listen(clock, 1.5)
    a = avatar()
    moved = 0
    for side in ("right", "left"):
        chain, idx = f"{side}-arm", list(a.arm_indices(side))
        states = sorted((s for s in heard.states if s.chain == chain), key=lambda s: s.t)
        times = np.array([s.t for s in states])
        for frame in heard.frames[1:-1]:  # the last frame may precede its tick's states
            k = int(np.searchsorted(times, frame.t + 1e-9)) - 1
            if k < 0:
                continue
            assert np.array_equal(np.asarray(frame.q)[idx], states[k].q), (chain, frame.t)
            moved += side == "right" and k > 0
    assert moved > 20  # the right arm moved through the frames compared
