"""Driving one arm's SMS under a virtual clock and sampling it."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..control.arm import ArmSms, start_posture
from ..control.chain import ORIENTATION_JOINTS, ArmLike, kinematics_floats_of
from ..control.params import ArmParams
from ..control.targets import PositionTarget, SmsEvent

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


class ArmAlone:
    """The arm SMS stepped on its own clock, the forearm and wrist held at their start
    angles: the arm's experiments, where only the palm centre's loop is under test."""

    def __init__(self, chain: ArmLike, params: ArmParams | None = None, q0: Array | None = None):
        self.chain = chain
        self.sms = ArmSms(chain, params, q0)
        self.wrist: list[float] = start_posture(chain, q0, "arm")[ORIENTATION_JOINTS].tolist()
        self._kinematics = kinematics_floats_of(chain)
        self.t = 0.0

    @property
    def q(self) -> Array:
        """The seven arm angles."""
        return np.array(self.sms.q + self.wrist)

    @property
    def palm(self) -> Array:
        """The palm centre in the current posture."""
        return np.asarray(self.chain.fk(self.q).position, dtype=np.float64)

    @property
    def idle(self) -> bool:
        return self.sms.idle

    def set_targets(self, targets: Sequence[PositionTarget], coarticulated: bool) -> None:
        x, _, jp, _ = self._kinematics(self.sms.q + self.wrist)
        self.sms.set_targets(targets, coarticulated, self.t, x, jp)

    def step(self, dt: float) -> list[SmsEvent]:
        x, _, jp, _ = self._kinematics(self.sms.q + self.wrist)
        events = self.sms.step(self.t, dt, x, jp, self.wrist)
        self.t += dt
        return events


def settled_arm(
    chain: ArmLike, params: ArmParams | None = None, q0: Sequence[float] = HOME
) -> ArmAlone:
    """An arm SMS at rest at posture q0 (no targets, stepped until still)."""
    sms = ArmAlone(chain, params, np.array(q0, dtype=np.float64))
    for _ in range(100):
        sms.step(0.01)
    return sms


def run_arm(
    sms: ArmAlone,
    targets: Sequence[PositionTarget],
    coarticulated: bool,
    dt: float,
    duration: float,
    until_idle: float | None = None,
) -> Run:
    """Give the targets, step for `duration` s (or until idle plus `until_idle` s)."""
    sms.set_targets(targets, coarticulated)
    t0 = sms.t
    ts, xs, qs = [0.0], [sms.palm], [sms.q]
    events: list[SmsEvent] = []
    steps = round(duration / dt)
    idle_at: float | None = None
    for _ in range(steps):
        for e in sms.step(dt):
            events.append(SmsEvent(e.kind, e.index, e.t - t0, e.error))
        ts.append(sms.t - t0)
        xs.append(sms.palm)
        qs.append(sms.q)
        if until_idle is not None and sms.idle:
            idle_at = sms.t if idle_at is None else idle_at
            if sms.t - idle_at >= until_idle:
                break
    return Run(np.array(ts), np.array(xs), np.array(qs), tuple(events))
