"""Driving one arm's SMS under a virtual clock and sampling it."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .arm import ArmSms
from .chain import ArmLike
from .params import ArmParams
from .targets import PositionTarget, SmsEvent

Array = npt.NDArray[np.float64]

#: Where pointing starts: the right hand held in front of the lower chest, elbow bent
#: (shoulder flexion, abduction, rotation, elbow flexion, forearm, wrist 2; rad).
HOME = (0.3, 0.35, 0.0, 1.5, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Run:
    """Samples of one run from the moment the targets were given: t (N,), palm (N, 3)."""

    t: Array
    x: Array
    q: Array
    events: tuple[SmsEvent, ...]

    def first(self, kind: str, index: int) -> float | None:
        """Time (from the start of the run) of the first event of this kind and index."""
        for e in self.events:
            if e.kind == kind and e.index == index:
                return e.t
        return None


def settled_arm(
    chain: ArmLike, params: ArmParams | None = None, q0: Sequence[float] = HOME
) -> ArmSms:
    """An arm SMS at rest at posture q0 (no targets, stepped until still)."""
    sms = ArmSms(chain, params, np.array(q0, dtype=np.float64))
    for _ in range(100):
        sms.step(0.01)
    return sms


def run_arm(
    sms: ArmSms,
    targets: Sequence[PositionTarget],
    coarticulated: bool,
    dt: float,
    duration: float,
    until_idle: float | None = None,
) -> Run:
    """Give the targets, step for `duration` s (or until idle plus `until_idle` s)."""
    sms.set_targets(targets, coarticulated)
    t0 = sms.t
    ts, xs, qs = [0.0], [sms.state.palm], [sms.q]
    events: list[SmsEvent] = []
    steps = round(duration / dt)
    idle_at: float | None = None
    for _ in range(steps):
        for e in sms.step(dt):
            events.append(SmsEvent(e.kind, e.index, e.t - t0, e.error))
        ts.append(sms.t - t0)
        xs.append(sms.state.palm)
        qs.append(sms.q)
        if until_idle is not None and sms.idle:
            idle_at = sms.t if idle_at is None else idle_at
            if sms.t - idle_at >= until_idle:
                break
    return Run(np.array(ts), np.array(xs), np.array(qs), tuple(events))
