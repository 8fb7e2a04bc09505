"""L of Fig. 10: a critically damped second-order filter on the commanded joint velocity,
then the integrator, stepped exactly for a command held over the step.

Continuous time, per joint: v'' + 2 w v' + w^2 v = w^2 u, q' = v. The step is the exact
solution for u held constant over dt (zero-order hold), so the filter itself adds no
discretisation error at any rate; only the command's sampling changes with dt.
"""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .errors import ControlError

Array = npt.NDArray[np.float64]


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


class JointFilter:
    """Joint angles, velocities and accelerations of one chain, driven by a velocity command.

    The state is one (3, n) array [q; v; a], so a step is one 3x3 product: the exact
    update is linear in (q, v, a) and the held command u.
    """

    __slots__ = ("_b", "_c", "_dt", "_limits", "_m", "_omega", "x")

    def __init__(self, q: Array, omega: float) -> None:
        if not (math.isfinite(omega) and omega > 0.0):
            raise ControlError(f"filter bandwidth must be > 0 rad/s, got {omega}")
        self._omega = omega
        q = np.asarray(q, dtype=np.float64)
        self.x: Array = np.zeros((3, q.shape[0]))
        self.x[0] = q
        self._dt = -1.0
        self._m: Array = np.eye(3)
        self._b: Array = np.zeros((3, 1))
        self._c = coefficients(omega, 0.01)
        self._limits: tuple[Array, Array, list[float], list[float]] | None = None

    @property
    def omega(self) -> float:
        return self._omega

    @property
    def q(self) -> Array:
        """Joint angles (a view: writing to it changes the state)."""
        out: Array = self.x[0]
        return out

    @property
    def v(self) -> Array:
        out: Array = self.x[1]
        return out

    @property
    def a(self) -> Array:
        out: Array = self.x[2]
        return out

    def _for(self, dt: float) -> None:
        c = coefficients(self._omega, dt)
        self._m = np.array(((1.0, c.q_w, c.q_a), (0.0, c.w_w, c.w_a), (0.0, c.a_w, c.a_a)))
        self._b = np.array(((dt - c.q_w,), (1.0 - c.w_w,), (-c.a_w,)))
        self._c = c
        self._dt = dt

    def step(self, command: Array, dt: float) -> None:
        """Advance by dt with the joint-velocity command held constant."""
        if dt != self._dt:
            self._for(dt)
        self.x = self._m.dot(self.x) + self._b * command  # `.dot`: half the call cost of `@`

    def clamp(self, lower: Array, upper: Array) -> None:
        """Hold the joint limits: a joint on a limit keeps no velocity into it."""
        x = self.x
        cached = self._limits
        if cached is None or cached[0] is not lower or cached[1] is not upper:
            cached = self._limits = (lower, upper, lower.tolist(), upper.tolist())
        # the usual case, every joint inside: checked in plain floats (cheaper than numpy's
        # comparisons and reductions at 3 to 20 joints)
        q = x[0].tolist()
        if all(map(operator.le, cached[2], q)) and all(map(operator.le, q, cached[3])):
            return
        low = x[0] < lower
        high = x[0] > upper
        if low.any() or high.any():
            np.clip(x[0], lower, upper, out=x[0])
            into = (low & (x[1] < 0.0)) | (high & (x[1] > 0.0))
            x[1][into] = 0.0
            x[2][into] = 0.0

    def predicted(self, horizon: float) -> Array:
        """Joint angles `horizon` seconds ahead at the current velocity (the forward model)."""
        out: Array = self.x[0] + horizon * self.x[1]
        return out


class FloatFilter:
    """L for a chain of a few joints (the arm's 4, the wrist's 3), the state in plain floats.

    At that size numpy's per-call cost is most of a step's time, and the loops read and
    write the state as floats anyway: `q`, `v`, `a` are lists, replaced (not changed in
    place) at every step. `JointFilter`'s exact update written per joint, then the clamp.
    """

    __slots__ = ("_coef", "_dt", "_omega", "a", "q", "v")

    def __init__(self, q: list[float], omega: float) -> None:
        if not (math.isfinite(omega) and omega > 0.0):
            raise ControlError(f"filter bandwidth must be > 0 rad/s, got {omega}")
        self._omega = omega
        self.q: list[float] = [float(x) for x in q]
        self.v: list[float] = [0.0] * len(self.q)
        self.a: list[float] = [0.0] * len(self.q)
        self._dt = -1.0
        self._coef = (0.0,) * 9

    @property
    def state(self) -> tuple[list[float], list[float], list[float]]:
        """The rows q, v, a (the lists themselves: a step replaces them, never changes them)."""
        return self.q, self.v, self.a

    def _for(self, dt: float) -> None:
        c = coefficients(self._omega, dt)
        qw, ww, aw = c.q_w, c.w_w, c.a_w
        self._coef = (qw, c.q_a, ww, c.w_a, aw, c.a_a, dt - qw, 1.0 - ww, -aw)
        self._dt = dt

    def step_clamped(
        self,
        command: list[float],
        dt: float,
        lower: list[float],
        upper: list[float],
        top: float = math.inf,
    ) -> None:
        """Advance by dt with the command held (bounded to +-top), then hold the limits: a
        joint on a limit keeps no velocity into it."""
        if dt != self._dt:
            self._for(dt)
        qw, qa, ww, wa, aw, aa, bq, bw, ba = self._coef
        q, v, a = [], [], []
        rows = zip(self.q, self.v, self.a, command, lower, upper, strict=True)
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
        self.q, self.v, self.a = q, v, a


class TrackStep:
    """One step of a joint-space loop that tracks its goal, in two small products.

    The tracking command u = gain ((goal - q) - lead v) and L's exact update are linear in
    each joint's state and goal with the same coefficients for every joint, so the next
    state and u are y = K [q; v; a; goal], K a 4x4 matrix acting on (4, n) columns; the
    mimic coupling is then the product by P (n, n). At 20 to 40 joints numpy's per-call
    cost is most of the time: two products replace a dozen small operations (and the one
    (4 n, 4 n) product they could be folded into reads a matrix too big for the cache).
    It only holds while neither the bound on the command nor a joint limit acts; `step`
    then gives None and the caller takes the general step (filter, clamp, coupling), whose
    result it is.
    """

    __slots__ = (
        "_dt", "_gain", "_hi", "_k", "_lead", "_lo", "_omega", "_p", "_top", "_z", "goal_parts",
        "goal_row",
    )  # fmt: skip

    def __init__(
        self,
        omega: float,
        lead: float,
        gain: float,
        top: float,
        couple: Array,
        limits: tuple[list[float], list[float]],
        parts: Sequence[int] = (),
    ) -> None:
        """`couple`: the (n, n) coupling P; `limits`: the joints' bounds as floats, the
        mimic joints' infinite (their state is set from their source's, never clamped);
        `parts`: the sizes of the consecutive parts of the goal (default: one part)."""
        self._omega, self._lead, self._gain, self._top = omega, lead, gain, top
        self._p = couple
        self._lo, self._hi = limits
        self._dt = -1.0
        self._k: Array = np.zeros((4, 4))
        n = couple.shape[0]
        self._z: Array = np.zeros((4, n))  # [x; goal], filled at each step
        bounds = np.cumsum([0, *(parts or (n,))]).tolist()
        if bounds[-1] != n:
            raise ControlError(f"a tracking step's goal parts must sum to {n} joints")
        #: the goal row of the product's input, and views of it, one per part: a goal
        #: computed into its part is not copied
        self.goal_row: Array = self._z[3]
        self.goal_parts: tuple[Array, ...] = tuple(
            self.goal_row[a:b] for a, b in itertools.pairwise(bounds)
        )

    def _for(self, dt: float) -> None:
        c = coefficients(self._omega, dt)
        m = np.array(((1.0, c.q_w, c.q_a), (0.0, c.w_w, c.w_a), (0.0, c.a_w, c.a_a)))
        b = np.array(((dt - c.q_w,), (1.0 - c.w_w,), (-c.a_w,)))
        g = self._gain
        command = np.array(((-g, -g * self._lead, 0.0, g),))
        state = np.hstack((m, np.zeros((3, 1)))) + b @ command
        self._k = np.vstack((state, command))
        self._dt = dt

    def step(self, x: Array, goals: Sequence[Array], dt: float) -> Array | None:
        """The coupled next state (3, n) from state x (3, n) pulled to the goal (n) whose
        consecutive parts are `goals` (a pair of hands: no joined vector built; a part
        that is its `goal_parts` view is already in place), or None if the command's
        bound or a joint limit would act."""
        if dt != self._dt:
            self._for(dt)
        z = self._z
        z[:3] = x
        for goal, part in zip(goals, self.goal_parts, strict=True):
            if goal is not part:
                part[:] = goal
        y = self._k.dot(z)  # the method: less per-call cost than the operator
        u = y[3].tolist()
        if max(u) > self._top or min(u) < -self._top:
            return None
        # the driven joints' angles are the same before and after the coupling, and the
        # mimic joints' bounds are infinite: the uncoupled angles tell
        q = y[0].tolist()
        if not (all(map(operator.le, self._lo, q)) and all(map(operator.le, q, self._hi))):
            return None
        out: Array = y[:3].dot(self._p)
        return out
