"""Running the control loops in tests: the real avatar, a virtual clock, sampled paths."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import load_avatar
from reactive_gest.control.targets import PositionTarget, SmsEvent
from reactive_gest.laws.runs import HOME, ArmAlone

Array = NDArray[np.float64]


def right_arm():  # type: ignore[no-untyped-def]
    return load_avatar().arm("right")


def home_arm() -> ArmAlone:
    """The right arm SMS at rest at HOME."""
    sms = ArmAlone(right_arm(), q0=np.array(HOME))
    for _ in range(30):
        sms.step(0.01)
    return sms


def target_at(
    offset: Sequence[float], accuracy: float = 0.02, window: float = 0.0
) -> PositionTarget:
    """A target `offset` (m) from the HOME palm position."""
    arm = right_arm()
    p = np.asarray(arm.fk(np.array(HOME)).position) + np.asarray(offset, dtype=np.float64)
    return PositionTarget((float(p[0]), float(p[1]), float(p[2])), accuracy, window)


@dataclass
class Trace:
    t: Array
    palm: Array
    q: Array
    events: list[SmsEvent]

    def first(self, kind: str, index: int = 0) -> float | None:
        return next((e.t for e in self.events if e.kind == kind and e.index == index), None)

    def speed(self) -> Array:
        return np.asarray(np.linalg.norm(np.gradient(self.palm, self.t, axis=0), axis=1))


def trace(sms: ArmAlone, seconds: float, dt: float = 0.01) -> Trace:
    """Step the arm SMS for `seconds`, sampling after every step."""
    ts, xs, qs, ev = [sms.t], [sms.palm], [sms.q], []
    for _ in range(round(seconds / dt)):
        ev.extend(sms.step(dt))
        ts.append(sms.t)
        xs.append(sms.palm)
        qs.append(sms.q)
    return Trace(np.array(ts), np.array(xs), np.array(qs), ev)


def peaks(v: Array, floor: float = 0.1) -> int:
    """Local maxima of v above `floor` times its largest value."""
    top = float(v.max())
    inner = (v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:]) & (v[1:-1] > floor * top)
    return int(inner.sum())
