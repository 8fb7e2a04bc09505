"""Queue, now, after and interrupt through the gateway and the RTC, under the virtual clock
(deterministic, faster than real time): what starts when, what is cut, and no jump."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np
import pytest
from live_helpers import THANKS

from reactive_gest.avatar import load_avatar
from reactive_gest.modules.recorder import RecorderModule
from reactive_gest.modules.service import Service
from reactive_gest.protocols.messages import (
    Accepted,
    ErrorReply,
    Event,
    Interrupt,
    Load,
    Perform,
)
from reactive_gest.runtime.clock import VirtualClock

RATE = 100.0


@cache
def avatar() -> Any:
    return load_avatar()


Step = tuple[float, Callable[[Service], Any]]


def perform(id_: str, mode: str = "queue", after: int | None = None) -> Callable[[Service], Any]:
    return lambda s: s.gateway.submit(Perform(id=id_, mode=mode, after=after))  # type: ignore[arg-type]


def session(steps: list[Step], seconds: float) -> tuple[list[Any], list[Event], RecorderModule]:
    """Run ``steps`` (at their times) on a fresh service; replies, events and the recorder."""

    async def go() -> tuple[list[Any], list[Event], RecorderModule]:
        recorder = RecorderModule(avatar())
        service = Service(
            avatar(), None, clock=VirtualClock(RATE), extra=[recorder], bus="inproc://live-test"
        )
        replies: list[Any] = []
        events: list[Event] = []
        service.gateway.listeners.append(
            lambda m: events.append(m) if isinstance(m, Event) else None
        )
        async with service:
            service.gateway.submit(Load(text=THANKS.read_text(), name="thanks.qsl"))
            pending = sorted(steps, key=lambda s: s[0])
            for tick in range(round(seconds * RATE)):
                while pending and pending[0][0] <= tick / RATE:
                    replies.append(pending.pop(0)[1](service))
                await service.engine.run(1)
        return replies, events, recorder

    return asyncio.run(go())


def root_event(events: list[Event], reply: Accepted, kind: str) -> Event:
    return next(
        e
        for e in events
        if e.request_id == reply.request_id and e.key == reply.root and e.kind == kind
    )


def largest_step(recorder: RecorderModule) -> float:
    q = np.array(recorder.poses)
    return float(np.abs(np.diff(q, axis=0)).max())


@cache
def natural_step() -> float:
    """The largest joint step per tick of the same signs played through, uncut."""
    _, _, recorder = session([(0.0, perform("Thank you")), (0.0, perform("Me"))], 5.0)
    return largest_step(recorder)


def test_queued_requests_play_one_after_the_other_as_estimated() -> None:
    (a, b), events, _ = session([(0.0, perform("You")), (0.0, perform("Me"))], 6.0)
    assert isinstance(a, Accepted) and isinstance(b, Accepted)
    assert b.estimates[0].start == pytest.approx(
        a.estimates[0].start + a.estimates[0].duration, abs=0.011
    )
    a_end, b_start = root_event(events, a, "ended").t, root_event(events, b, "started").t
    assert b_start == pytest.approx(a_end, abs=1 / RATE + 1e-9)
    assert events[-1].kind == "rest"


def test_now_cuts_what_plays_and_starts_from_the_current_posture_without_a_jump() -> None:
    (a, b), events, recorder = session(
        [(0.0, perform("Thank you")), (0.5, perform("Me", "now"))], 4.0
    )
    cut = root_event(events, a, "ended")
    assert cut.detail == "interrupted" and cut.t == pytest.approx(0.5, abs=0.02)
    assert root_event(events, b, "started").t == pytest.approx(cut.t, abs=1 / RATE + 1e-9)
    assert b.estimates[0].start == pytest.approx(0.5, abs=0.02)
    assert largest_step(recorder) <= 1.2 * natural_step()


def test_now_drops_what_was_queued() -> None:
    (_, b, c), events, _ = session(
        [(0.0, perform("You")), (0.0, perform("Listen to")), (0.3, perform("Me", "now"))], 4.0
    )
    assert root_event(events, b, "ended").detail == "cancelled"
    assert not any(e.kind == "started" and e.request_id == b.request_id for e in events)
    assert root_event(events, c, "ended").detail == ""


def test_after_id_goes_right_behind_that_request_ahead_of_the_queue() -> None:
    steps = [(0.0, perform("You")), (0.0, perform("Me")), (0.1, perform("Listen to", "after", 1))]
    (a, b, c), events, _ = session(steps, 8.0)
    order = [
        e.request_id for e in events if e.kind == "started" and e.key in (a.root, b.root, c.root)
    ]
    order = [r for i, r in enumerate(order) if r not in order[:i]]
    assert order == [a.request_id, c.request_id, b.request_id]
    assert c.estimates[0].start == pytest.approx(
        a.estimates[0].start + a.estimates[0].duration, abs=0.011
    )


def test_interrupt_ends_everything_and_goes_smoothly_back_to_rest() -> None:
    steps: list[Step] = [(0.0, perform("Thank you")), (0.0, perform("Me"))]
    steps.append((0.6, lambda s: s.gateway.submit(Interrupt())))
    (a, b, ok), events, recorder = session(steps, 4.0)
    assert isinstance(ok, Accepted)
    assert root_event(events, a, "ended").detail == "interrupted"
    assert root_event(events, b, "ended").detail == "cancelled"
    assert events[-1].kind == "rest"
    assert largest_step(recorder) <= 1.2 * natural_step()
    a, rest = avatar(), np.asarray(avatar().rest_q)
    arm, idx = a.arm("right"), list(a.arm_indices("right"))
    home = arm.fk(rest[idx]).position

    def gap(q: Any) -> float:
        return float(np.linalg.norm(arm.fk(np.asarray(q)[idx]).position - home))

    at_cut = gap(recorder.poses[round(0.6 * RATE)])
    assert gap(recorder.poses[-1]) < 0.25 * at_cut


def test_a_busy_queue_refuses_more_with_busy() -> None:
    steps = [(0.0, perform("You")) for _ in range(70)]
    replies, _, _ = session(steps, 0.05)
    reasons = [r.reason for r in replies if isinstance(r, ErrorReply)]
    assert reasons and set(reasons) == {"busy"}
    assert sum(isinstance(r, Accepted) for r in replies) == 65
