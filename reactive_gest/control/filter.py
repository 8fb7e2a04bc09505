"""L of Fig. 10: a critically damped second-order filter on the commanded joint velocity,
then the integrator, stepped exactly for a command held over the step.

Continuous time, per joint: v'' + 2 w v' + w^2 v = w^2 u, q' = v. The step is the exact
solution for u held constant over dt (zero-order hold), so the filter itself adds no
discretisation error at any rate; only the command's sampling changes with dt.

The update is linear in the state [q; v; a] and the command: x(t + dt) = M x(t) + b u.
`Filter` holds M and b for the last dt; the state is the loop's own, in the form its
arithmetic works on: a few plain floats for the arm and the wrist (`step_floats`), a
(3, n) array for the fingers (`step_array`, `clamp_array`).
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .errors import ControlError

Array = npt.NDArray[np.float64]
Floats = Sequence[float]
#: A loop's filter state in plain floats: the rows q, v, a.
FloatState = tuple[list[float], list[float], list[float]]


@dataclass(frozen=True)
class StepCoefficients:
    """The exact update of one step of length dt for the filter of bandwidth omega."""

    dt: float
    e: float  # exp(-w dt)
    w_w: float  # w(dt) per unit w0
    w_a: float  # w(dt) per unit a0
    a_w: float  # a(dt) per unit w0
    a_a: float  # a(dt) per unit a0
    q_w: float  # integral of w over the step per unit w0
    q_a: float  # integral of w over the step per unit a0


def coefficients(omega: float, dt: float) -> StepCoefficients:
    """Closed-form step of the error w = v - u, which obeys w'' + 2 w w' + w^2 w = 0."""
    if not (math.isfinite(dt) and dt > 0.0):
        raise ControlError(f"step dt must be a finite number of seconds > 0, got {dt}")
    if dt > 0.1:
        raise ControlError(f"step dt = {dt} s is too long for the control loops (at most 0.1 s)")
    w = omega
    e = math.exp(-w * dt)
    # w(t) = (w0 + (a0 + w w0) t) e^{-wt};  a(t) = (a0 - w (a0 + w w0) t) e^{-wt}
    w_w = (1.0 + w * dt) * e
    w_a = dt * e
    a_w = -w * w * dt * e
    a_a = (1.0 - w * dt) * e
    # integral of (w0 + c s) e^{-ws} ds, c = a0 + w w0
    i0 = (1.0 - e) / w
    i1 = (1.0 - e * (1.0 + w * dt)) / (w * w)
    q_w = i0 + w * i1
    q_a = i1
    return StepCoefficients(dt, e, w_w, w_a, a_w, a_a, q_w, q_a)


class Filter:
    """L of one bandwidth omega (rad/s): x(t + dt) = M x(t) + b u, for any dt."""

    __slots__ = ("_b", "_coef", "_dt", "_m", "omega")

    def __init__(self, omega: float) -> None:
        if not (math.isfinite(omega) and omega > 0.0):
            raise ControlError(f"filter bandwidth must be > 0 rad/s, got {omega}")
        self.omega = omega
        self._dt = -1.0
        self._m: Array = np.eye(3)
        self._b: Array = np.zeros((3, 1))
        self._coef = (0.0,) * 9

    def update(self, dt: float) -> tuple[Array, Array]:
        """M (3, 3) and b (3, 1) of a step of dt seconds."""
        if dt != self._dt:
            c = coefficients(self.omega, dt)
            self._m = np.array(((1.0, c.q_w, c.q_a), (0.0, c.w_w, c.w_a), (0.0, c.a_w, c.a_a)))
            self._b = np.array(((dt - c.q_w,), (1.0 - c.w_w,), (-c.a_w,)))
            self._coef = (c.q_w, c.q_a, c.w_w, c.w_a, c.a_w, c.a_a, dt - c.q_w, 1.0 - c.w_w, -c.a_w)
            self._dt = dt
        return self._m, self._b

    def step_array(self, x: Array, command: Array, dt: float) -> Array:
        """The state (3, n) after dt with the joint-velocity command (n) held."""
        m, b = self.update(dt)
        out: Array = m.dot(x) + b * command  # `.dot`: half the call cost of `@`
        return out

    def step_floats(
        self,
        state: FloatState,
        command: Floats,
        dt: float,
        lower: Floats,
        upper: Floats,
        top: float = math.inf,
    ) -> FloatState:
        """`step_array` for a few joints in plain floats (numpy's per-call cost would be
        most of the time), the command bounded to +-top, then the joint limits held: a
        joint on a limit keeps no velocity into it. New lists: the state is not changed."""
        self.update(dt)
        qw, qa, ww, wa, aw, aa, bq, bw, ba = self._coef
        q, v, a = [], [], []
        rows = zip(*state, command, lower, upper, strict=True)
        bottom = -top
        for qk, vk, ak, command_k, lo, hi in rows:
            u = bottom if command_k < bottom else (top if command_k > top else command_k)
            qn = qk + qw * vk + qa * ak + bq * u
            vn = ww * vk + wa * ak + bw * u
            an = aw * vk + aa * ak + ba * u
            if qn < lo:
                qn = lo
                if vn < 0.0:
                    vn = an = 0.0
            elif qn > hi:
                qn = hi
                if vn > 0.0:
                    vn = an = 0.0
            q.append(qn)
            v.append(vn)
            a.append(an)
        return q, v, a


class JointLimits:
    """A chain's joint limits, as arrays and as floats (the test that every joint is inside
    runs on floats: cheaper than numpy's comparisons at 20 to 40 joints)."""

    __slots__ = ("lower", "lower_floats", "upper", "upper_floats")

    def __init__(self, lower: Array, upper: Array) -> None:
        self.lower, self.upper = lower, upper
        self.lower_floats: list[float] = lower.tolist()
        self.upper_floats: list[float] = upper.tolist()

    def inside(self, q: list[float]) -> bool:
        return all(map(operator.le, self.lower_floats, q)) and all(
            map(operator.le, q, self.upper_floats)
        )

    def clamp(self, x: Array) -> None:
        """Hold the limits on the state (3, n), in place: a joint on a limit keeps no
        velocity into it (as `Filter.step_floats` does)."""
        if self.inside(x[0].tolist()):
            return
        low = x[0] < self.lower
        high = x[0] > self.upper
        np.clip(x[0], self.lower, self.upper, out=x[0])
        into = (low & (x[1] < 0.0)) | (high & (x[1] > 0.0))
        x[1][into] = 0.0
        x[2][into] = 0.0
