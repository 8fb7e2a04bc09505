"""The sigmoid-shaped gain N of Fig. 10, as a speed law on the normalised error.

The gain is a function of the error normalised by the movement's initial distance
u = (d - r) / (D - r) (d the distance to the target's centre, r its accuracy radius,
D the distance when the movement began), so the speed profile has the same shape at every
distance. Its shape is the minimum-jerk speed read as a function of the remaining
fraction u, so the loop, fed back on its own state, traces a bell:

    speed(d) = (D - r) / T * phi(u)

`phi` starts `start_time` seconds into the minimum-jerk course (about the lag of the
filter L, which smooths that start into an S and would otherwise make every movement
late by its lag) and keeps a small floor near u = 0 so that the hand crosses the
sphere's surface instead of creeping up to it; inside the sphere the speed falls in
proportion to d, settling on the centre. Divided by d, this is the gain of eq. (1): it
rises as the error shrinks (the paper's "sigmoid"), bounded by the floor's slope inside.

The time scale T comes from the target's accuracy (paper 5.2: the sphere parameterises
"accuracy at the end of the motion and velocity endpoint"): T = t0 + log2(2D/W) / C,
a motor channel of C bits per second (Fitts 1954), W the accuracy radius.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

from .errors import ControlError

_N = 4001
_TAU = np.linspace(0.0, 1.0, _N)
#: Remaining fraction 1 - s(tau) of the minimum-jerk path, increasing, and its speed.
_U = (1.0 - (10 * _TAU**3 - 15 * _TAU**4 + 6 * _TAU**5))[::-1].copy()
_PHI = (30 * _TAU**2 - 60 * _TAU**3 + 30 * _TAU**4)[::-1].copy()
_U_LIST: list[float] = [float(v) for v in _U]
_PHI_LIST: list[float] = [float(v) for v in _PHI]


def min_jerk_position(tau: float) -> float:
    """Fraction of the way covered by a minimum-jerk movement at phase tau in [0, 1]."""
    t = min(max(tau, 0.0), 1.0)
    return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)


def phi_of_remaining(u: float) -> float:
    """Minimum-jerk speed (distance / duration units) when a fraction u of the way is left."""
    if u <= 0.0:
        return 0.0
    if u >= 1.0:
        return 0.0
    # uniform grid in tau, not in u: bisect on the table (the C bisect: the last entry
    # <= u, as a loop in Python would find it, at a tenth of its cost)
    hi = bisect_right(_U_LIST, u)
    lo = hi - 1
    u0, u1 = _U_LIST[lo], _U_LIST[hi]
    w = (u - u0) / (u1 - u0) if u1 > u0 else 0.0
    return _PHI_LIST[lo] + w * (_PHI_LIST[hi] - _PHI_LIST[lo])


def _rising_phase(phi: float) -> float:
    """The phase in [0, 0.5] where the minimum-jerk speed (peak 1.875) equals phi."""
    if phi >= 1.875:
        return 0.5
    lo, hi = 0.0, 0.5
    for _ in range(30):  # the speed 30 t^2 (1 - t)^2 at mid, in [0, 0.5]
        mid = 0.5 * (lo + hi)
        if 30.0 * mid * mid * (1.0 - mid) * (1.0 - mid) < phi:
            lo = mid
        else:
            hi = mid
    return lo


@dataclass(frozen=True)
class BellParams:
    """Shape and time scale of the gain N (dimensionless except where a unit is given).

    `t0` (s) and `capacity` (bits/s) set the time scale T = t0 + log2(2D/W) / capacity;
    `start_time` (s) is how far into the minimum-jerk course the command starts (at most
    `max_start_phase` of T); `floor` the lowest
    speed (in units of (D - r) / T) near and inside the sphere; `min_time` (s) a lower
    bound on T for tiny movements. `settle_gain` (1/s) bounds the gain inside the sphere,
    where the speed falls in proportion to the distance: a small sphere at the end of a
    long movement would otherwise give a gain the filter L cannot follow at its bandwidth,
    and the chain would chatter about the centre.
    """

    t0: float = 0.1
    capacity: float = 9.0
    start_time: float = 0.06
    max_start_phase: float = 0.3
    floor: float = 0.08
    min_time: float = 0.15
    settle_gain: float = 12.0
    hold_gain: float = 4.0

    def __post_init__(self) -> None:
        names = ("t0", "capacity", "floor", "min_time", "start_time", "settle_gain", "hold_gain")
        for name in names:
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ControlError(f"bell parameter {name} must be finite and >= 0, got {value}")
        if self.capacity <= 0.0:
            raise ControlError("bell parameter capacity must be > 0 bits/s")
        if not 0.0 <= self.max_start_phase < 0.5:
            raise ControlError(
                f"bell parameter max_start_phase must be in [0, 0.5), got {self.max_start_phase}"
            )


@dataclass(frozen=True)
class Movement:
    """One planned movement: initial distance D, accuracy radius r, time scale T (s), and
    the remaining fraction u at which the command starts."""

    distance: float
    accuracy: float
    duration: float
    start: float = 1.0


class Bell:
    """The speed law of one SMS: plan a movement, then read its speed from the error."""

    __slots__ = ("_floor", "_params", "_settle")

    def __init__(self, params: BellParams) -> None:
        self._params = params
        self._floor = params.floor
        self._settle = params.settle_gain

    @property
    def params(self) -> BellParams:
        return self._params

    def time_scale(self, distance: float, accuracy: float) -> float:
        """T (s) for a movement of `distance` to a target of radius `accuracy` (same units)."""
        p = self._params
        bits = math.log2(max(2.0 * distance / accuracy, 1.0))
        return max(p.t0 + bits / p.capacity, p.min_time)

    def plan(self, distance: float, accuracy: float, speed: float = 0.0) -> Movement:
        """The movement from `distance` to a sphere of radius `accuracy` (> 0).

        `speed` is how fast the chain already moves towards the target (units of D per
        second): the command then starts at the phase of the bell that has that speed, so
        a target given mid-movement carries the motion on instead of braking it.
        """
        d = max(distance, accuracy * (1.0 + 1e-9))
        return self.plan_timed(d, accuracy, self.time_scale(d, accuracy), speed)

    @property
    def hold_time(self) -> float:
        """The time scale of a lasting hold of a target already entered: the one whose
        gain inside the sphere is `hold_gain` (on the movement's own time scale it is
        `floor` over the shortest time, 0.25 /s, and a held arm crept for seconds)."""
        return self._floor / self._params.hold_gain

    def plan_timed(
        self, distance: float, accuracy: float, duration: float, speed: float = 0.0
    ) -> Movement:
        """`plan` with the time scale given: a movement measured in other units (the arm's
        joint angles) than the ones its time is planned in (the palm's metres)."""
        d = max(distance, accuracy * (1.0 + 1e-9))
        p = self._params
        phase = min(p.start_time / duration, p.max_start_phase)
        if speed > 0.0:
            phase = max(phase, _rising_phase(speed * duration / (d - accuracy)))
        return Movement(d, accuracy, duration, 1.0 - min_jerk_position(phase))

    def speed(self, m: Movement, d: float) -> float:
        """Commanded speed towards the centre at distance `d` (units of D per second)."""
        span = m.distance - m.accuracy
        scale = span / m.duration
        if d > m.accuracy:
            u = min((d - m.accuracy) / span, m.start)
            return scale * max(phi_of_remaining(u), self._floor)
        gain = scale * self._floor / m.accuracy
        return (gain if gain < self._settle else self._settle) * max(d, 0.0)
