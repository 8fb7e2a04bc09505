"""The embedded engine: every module in one process, and `simulate` on top of it.

The modules: the RTC, an arm task and a hand task per side, the pose aggregator and the
recorder, meeting at an inproc broker; nothing to start by hand.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from ..avatar import Avatar
from ..avatar.arm_chain import SIDES
from ..compiler.rest import rest_tracks
from ..control.avatar_sms import AvatarParams
from ..motion import Motion
from ..protocols import topics
from ..protocols.messages import Play
from ..runtime.clock import Tick, VirtualClock
from ..runtime.engine import Engine
from ..runtime.module import UNTIL_MESSAGE, Module
from ..score.json_form import score_to_json
from ..score.model import Estimate, Part, Score
from ..score.printer import format_score
from .pose import PoseModule
from .recorder import RecorderModule
from .rtc import RtcModule
from .sms import ArmModule, FingerAngles, HandModule

#: Seconds of rest recorded after the avatar is back at rest.
HOLD_AFTER_REST = 0.2
#: A performance longer than this (s) is cut short: a Score cannot run forever.
MAX_SECONDS = 3600.0
#: Ticks per state and pose message in `simulate` (docs/modules.md, "Blocks"): the same
#: motion as one message per tick, for a 32nd of the messages.
SIMULATE_BLOCK = 32


@dataclass
class EmbeddedModules:
    """The modules of one avatar, with handles on the RTC and the recorder.

    In `all`, the pose module comes first: where the order counts (a driven tick under
    the real clock, docs/runtime.md), tick k's pose frame then holds the states the SMS
    tasks computed for t_k during tick k - 1, as under the virtual clock, and goes out
    right after the tick's deadline, before the control loops run."""

    rtc: RtcModule
    recorder: RecorderModule
    pose: PoseModule
    sms: list[Module]

    @property
    def all(self) -> list[Module]:
        return [self.pose, self.rtc, *self.sms, self.recorder]


def embedded_modules(avatar: Avatar, *, block: int = 1, tempo: float = 1.0) -> EmbeddedModules:
    """The modules; ``block`` ticks per state and pose message under the virtual clock;
    the loops at ``tempo`` (`AvatarParams.at_tempo`)."""
    p = AvatarParams().at_tempo(tempo)
    rest = np.asarray(avatar.rest_q)
    # each hand's angles, for its arm
    fingers = {s: FingerAngles(rest[list(avatar.hand_indices(s))].tolist()) for s in SIDES}
    sms: list[Module] = [ArmModule(avatar, s, p, block=block, fingers=fingers[s]) for s in SIDES]
    sms += [HandModule(avatar, s, p, block=block, fingers=fingers[s]) for s in SIDES]
    return EmbeddedModules(
        RtcModule(rest_tracks(avatar)),
        RecorderModule(avatar),
        PoseModule(avatar, block=block),
        sms,
    )


@dataclass(frozen=True)
class Order:
    """A Score handed to the RTC at ``t`` (s on the virtual clock), as a gateway would:
    ``mode`` queue, now (cutting what plays) or after."""

    t: float
    score: Score
    mode: str = "queue"
    request_id: int = 0


async def simulate(
    score: Score,
    avatar: Avatar,
    rate: float = 100.0,
    *,
    fast_path: bool = True,
    block: int = SIMULATE_BLOCK,
    tempo: float = 1.0,
) -> Motion:
    """Perform `score` through the full runtime under the virtual clock; the motion.

    ``fast_path=False`` runs the general barrier protocol, ``block`` sets the ticks per
    state and pose message: neither changes the motion, only how fast it comes. ``tempo``
    is the motion model's global speed factor."""
    return await simulate_orders(
        [Order(0.0, score)], avatar, rate, fast_path=fast_path, block=block, tempo=tempo
    )


async def simulate_orders(
    orders: list[Order],
    avatar: Avatar,
    rate: float = 100.0,
    *,
    fast_path: bool = True,
    block: int = SIMULATE_BLOCK,
    tempo: float = 1.0,
) -> Motion:
    """Perform Scores given to the RTC at their times, through the full runtime under the
    virtual clock, until the avatar is back at rest; the motion (its Score: the one
    performed, or all of them under one root when there are several)."""
    mods = embedded_modules(avatar, block=block, tempo=tempo)
    ordered = sorted(orders, key=lambda o: o.t)
    for order in ordered:
        if order.t <= 0:
            mods.rtc.perform(order.score, order.request_id, order.mode)
    later = [o for o in ordered if o.t > 0]
    feeder = _OrderFeeder(later)
    roots = {o.score.root for o in ordered}
    seconds = sum(o.score.duration for o in ordered) + max((o.t for o in ordered), default=0.0)
    limit = min(round((seconds * 4 + 10.0) * rate), round(MAX_SECONDS * rate))
    hold = round(HOLD_AFTER_REST * rate)
    recorder = mods.recorder
    members = [*mods.all, feeder] if later else mods.all
    async with Engine(members, VirtualClock(rate), fast_path=fast_path) as engine:
        await engine.run(limit, until=lambda: _all_ended(recorder, roots) and mods.rtc.idle)
        await engine.run(hold + 1)
        # the recording ends where one message per tick would end it: the frames of every
        # tick run but the last (its frame would come in at the next tick) and the events
        # heard so far; the last block's frames need up to `block` more ticks to come in
        frames, events = engine.tick - 1, len(recorder.events)
        for _ in range(block + 1):
            if len(recorder.times) >= frames:
                break
            await engine.run(1)
        recorder.keep(frames, events)
    return recorder.motion(format_score(_one_score([o.score for o in ordered])), rate)


def _all_ended(recorder: RecorderModule, roots: set[str]) -> bool:
    """Whether every order's performance has ended (played, cut short or dropped)."""
    ended = {e.key for e in recorder.events if e.kind == "ended"}
    return roots <= ended


class _OrderFeeder(Module):
    """Hands each later order to the RTC on the command topic at its tick, as the
    gateway does (a module publishes from its hooks, so the ticks stay in step)."""

    def __init__(self, orders: list[Order]) -> None:
        super().__init__("orders")
        self.orders = list(orders)

    async def on_tick(self, tick: Tick) -> None:
        while self.orders and self.orders[0].t <= tick.t + 1e-9:
            order = self.orders.pop(0)
            text = json.dumps(score_to_json(order.score), separators=(",", ":"))
            self.publish(
                topics.COMMAND, Play(request_id=order.request_id, mode=order.mode, score=text)
            )  # type: ignore[arg-type]
        next_t = self.orders[0].t if self.orders else None
        self.sleep_until = (
            UNTIL_MESSAGE
            if next_t is None
            else max(tick.index + 1, math.floor(next_t * tick.rate_hz) - 1)
        )


def _one_score(scores: list[Score]) -> Score:
    """The Scores of a run as one (for the motion file): several under a root of their own."""
    if len(scores) == 1:
        return scores[0]
    roots = [s.part(s.root) for s in scores]
    end = max(r.estimate.start + r.estimate.duration for r in roots)
    root = Part(
        "performance",
        "phrase",
        roots[0].arm,
        children=tuple(r.key for r in roots),
        estimate=Estimate(0.0, end),
    )
    return Score(root.key, (root, *(p for s in scores for p in s.parts)))
