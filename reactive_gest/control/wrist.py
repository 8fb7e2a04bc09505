"""The wrist SMS: the hand's orientation through the forearm rotation and the wrist.

It drives joints 4-6 of the arm chain; the arm SMS drives 0-3. Each `step(dt, arm_q)`
takes the arm's current 7 angles (only 0-3 are read), so the hand frame is the one the
whole arm gives now. Two ways to hold an orientation (paper section 4.1):

- `absolute`: eq. (1) on the hand frame: the rotation error between the hand and the
  target frame, through the angular-velocity Jacobian, every step; when the arm moves,
  the wrist compensates and the hand keeps its orientation in the body frame.
- `relative`: the directions are read in the forearm's frame: the wrist angles that give
  the orientation when the forearm is in its reference pose (pointing forward, level, the
  upper arm hanging: `WristParams.reference_posture`) are found once (a short damped
  Gauss-Newton solve), and the loop drives those angles directly; the hand then turns
  with the forearm wherever the arm goes.

Reached: absolute when palm and metacarpus are each within `accuracy` rad of the
target's; relative when every wrist angle is within `accuracy` of its goal.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .bell import Bell
from .chain import ORIENTATION_JOINTS, POSITION_JOINTS, ArmLike, Rows, arm_kinematics_floats
from .errors import ControlError
from .filter import FloatFilter
from .limits import constraint_weights, damped_inverse_apply
from .params import WristParams
from .rotation import DirectionOf, hand_axes, rotation_error, target_rotation
from .sequence import Sequencer
from .settle import came_to_rest
from .targets import OrientationTarget, SmsEvent
from .wrist_command import (
    Mat,
    absolute_command,
    frame_error,
    hand_frame,
    permuted_frame,
    relative_command,
    signed_permutation,
    target_frame,
)

Array = npt.NDArray[np.float64]
_SOLVE_ITERATIONS = 30
#: Solved goal frames kept per wrist (a lexicon's signs come back to the same ones).
_SOLVED_KEPT = 1024


def _unit(v: Array) -> Array:
    out: Array = v / max(math.sqrt(float(v @ v)), 1e-12)
    return out


class WristSms:
    """Drives one hand's orientation (palm and metacarpus directions).

    The state is held in plain floats, as in `ArmSms`; the `*_floats` methods take the
    kinematics as floats."""

    def __init__(
        self,
        chain: ArmLike,
        palm_normal: DirectionOf,
        metacarpus: DirectionOf,
        params: WristParams | None = None,
        q0: Array | None = None,
    ) -> None:
        self._chain = chain
        self._p = params or WristParams()
        self._axes = hand_axes(palm_normal, metacarpus)
        lower = np.array(chain.lower, dtype=np.float64)
        upper = np.array(chain.upper, dtype=np.float64)
        self._lo, self._hi = lower[ORIENTATION_JOINTS], upper[ORIENTATION_JOINTS]
        full = np.array(chain.rest if q0 is None else q0, dtype=np.float64)
        if full.shape != (7,) or not np.all(np.isfinite(full)):
            raise ControlError(f"wrist start posture must be 7 finite arm angles, got {full}")
        full = np.clip(full, lower, upper)
        self._arm: list[float] = full[POSITION_JOINTS].tolist()  # the arm's joints 0-3
        self._filter = FloatFilter(full[ORIENTATION_JOINTS].tolist(), self._p.loop.omega)
        self._bell = Bell(self._p.loop.bell)
        self._seq = Sequencer(self._bell, self._p.loop.sequence)
        self._frames: list[bool] = []
        self._arm_prev: list[float] = self._arm
        self._axes_list: list[list[float]] = self._axes.tolist()
        self._lo_list: list[float] = self._lo.tolist()
        self._hi_list: list[float] = self._hi.tolist()
        self._arm_seen = False
        self._t = 0.0
        self._picks = signed_permutation(self._axes_list)
        self._rot: Rows = np.asarray(chain.fk(full).rotation, dtype=np.float64).tolist()
        self._hand = self._frame(self._rot)
        self._seq.load(np.zeros((0, 10)), [], [], False, self._goal_now(), self._dist, 0.0)
        self._still = False
        self._solved: dict[bytes, Array] = {}

    @property
    def q(self) -> Array:
        """The forearm rotation and the two wrist angles (3,), rad."""
        return np.array(self._filter.q)

    @property
    def q_view(self) -> Array:
        """`q` (the state is held in floats: every read builds a new array)."""
        return np.array(self._filter.q)

    @property
    def q_floats(self) -> list[float]:
        """`q` as 3 floats (the state's own list: replaced at each step, never changed)."""
        return self._filter.q

    @property
    def idle(self) -> bool:
        return self._seq.done

    @property
    def t(self) -> float:
        return self._t

    @property
    def rotation(self) -> Array:
        """The hand frame at the start of the last step (3, 3)."""
        return np.array(self._rot, dtype=np.float64)

    @property
    def settled(self) -> bool:
        """Idle, and the last step ended at rest (`settle`): with the arm settled too,
        further steps would move it by next to nothing, until new targets come."""
        return self._still and self._seq.done

    def rest(self, dt: float) -> None:
        """Advance the clock by dt without stepping (while `settled` and the arm is too:
        a step would move nothing that matters)."""
        self._t += dt

    def set_targets(
        self, targets: Sequence[OrientationTarget], coarticulated: bool, arm_q: Array | None = None
    ) -> None:
        """Take a new sequence now; `arm_q` (7,) is the arm's posture (default: last seen;
        it is where absolute targets start from)."""
        for k, target in enumerate(targets):
            if not isinstance(target, OrientationTarget):
                kind = type(target).__name__
                raise ControlError(f"wrist target {k} is a {kind}, not an orientation")
        if arm_q is not None:
            self.set_arm(arm_q)
        rot = self._chain.fk(self._full()).rotation
        self._rot = np.asarray(rot, dtype=np.float64).tolist()
        self._hand = self._frame(self._rot)
        goals = [self._goal_of(t) for t in targets]
        self._frames = [t.frame == "absolute" for t in targets]
        self._seq.load(
            np.array(goals).reshape(-1, 10),
            [t.accuracy for t in targets],
            [t.window for t in targets],
            coarticulated,
            self._goal_now(),
            self._dist,
            self._t,
        )
        self._still = False

    def set_arm(self, arm_q: Array) -> None:
        """The arm's current posture (7,; joints 0-3 are read), as the arm SMS has it."""
        self._arm = np.asarray(arm_q, dtype=np.float64)[POSITION_JOINTS].tolist()

    def set_arm_floats(self, arm_q: Sequence[float]) -> None:
        """`set_arm` with the arm's angles as floats (at least joints 0-3)."""
        self._arm = list(arm_q[0:4])

    def step(self, dt: float, arm_q: Array) -> list[SmsEvent]:
        """Advance by dt with the arm at `arm_q` (7,; joints 0-3 are used)."""
        self.set_arm(arm_q)
        _, rot, _, jw = arm_kinematics_floats(self._chain, self._arm + self._filter.q)
        return self.step_floats(dt, rot, jw)

    def step_with(self, dt: float, rotation: Array, jw: Array) -> list[SmsEvent]:
        """`step` with the hand rotation and angular Jacobian (3, 7) of the current arm."""
        rot = np.asarray(rotation, dtype=np.float64).tolist()
        return self.step_floats(dt, rot, np.asarray(jw, dtype=np.float64).tolist())

    def step_floats(self, dt: float, rotation: Rows, jw: Rows) -> list[SmsEvent]:
        """`step_with` in plain floats: the rows of the hand rotation and of the angular
        Jacobian (7 columns); both are kept, not copied (do not change them)."""
        self._rot = rotation
        self._hand = self._frame(rotation)
        f = self._filter
        before = f.state if self._seq.done else None
        events = self._seq.update(self._t, self._dist)
        leg = self._seq.leg(self._t)
        loop = self._p.loop
        arm_now = self._arm
        if self._arm_seen:
            n0, n1, n2, n3 = arm_now
            p0, p1, p2, p3 = self._arm_prev
            arm_rate = [(n0 - p0) / dt, (n1 - p1) / dt, (n2 - p2) / dt, (n3 - p3) / dt]
        else:
            arm_rate = [0.0, 0.0, 0.0, 0.0]
        self._arm_prev, self._arm_seen = arm_now, True
        goal = leg.goal.tolist()
        q, v = f.q, f.v
        if goal[9] > 0.5:
            # feedback on the hand frame's error, plus feedforward cancelling the turn the
            # arm gives the hand (the arm's rate estimated from its last two postures)
            e = frame_error(goal, self._hand)
            if e is None:  # half a turn: the array form finds the axis
                aim = np.array(target_frame(goal, self._axes_list))
                e = rotation_error(np.array(rotation), aim).tolist()
            cmd = absolute_command(
                e, jw, q, v, arm_rate, leg.movement, self._bell, self._p,
                self._lo_list, self._hi_list,
            )  # fmt: skip
        else:
            cmd = relative_command(goal, q, v, leg.movement, self._bell, self._p)
        f.step_clamped(cmd, dt, self._lo_list, self._hi_list, loop.max_speed)
        self._still = before is not None and came_to_rest(before, f.state)
        self._t += dt
        return events

    # -- internals ------------------------------------------------------------------
    def _frame(self, rotation: Rows) -> Mat:
        """The hand's axes in the world, for `_dist` and the frame error."""
        if self._picks is not None:
            return permuted_frame(rotation, self._picks)
        return hand_frame(rotation, self._axes_list)

    def _full(self) -> Array:
        """The arm's 7 angles as this SMS has them: the arm's 0-3 as last set, its own 4-6."""
        return np.array(self._arm + self._filter.q, dtype=np.float64)

    @staticmethod
    def _absolute(goal: Array) -> bool:
        return bool(goal[9] > 0.5)

    def _target_frame(self, goal: Array) -> Array:
        palm = _unit(goal[0:3])
        meta = _unit(goal[3:6] - (goal[3:6] @ palm) * palm)
        return target_rotation(palm, meta, self._axes)

    def _dist(self, g: list[float]) -> float:
        if not g[9] > 0.5:
            q = self._filter.q
            far: float = max(abs(g[6] - q[0]), abs(g[7] - q[1]), abs(g[8] - q[2]))
            return far
        (h00, h01, _), (h10, h11, _), (h20, h21, _) = self._hand
        p0, p1, p2, m0, m1, m2 = g[0:6]
        n1 = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2) or 1.0
        n2 = math.sqrt(m0 * m0 + m1 * m1 + m2 * m2) or 1.0
        # the hand's palm and metacarpus against the goal's; the smaller cosine, within
        # [-1, 1] (conditionals: cheaper than min and max here)
        c1 = (h00 * p0 + h10 * p1 + h20 * p2) / n1
        c2 = (h01 * m0 + h11 * m1 + h21 * m2) / n2
        cos = c1 if c1 < c2 else c2
        return math.acos(-1.0 if cos < -1.0 else (1.0 if cos > 1.0 else cos))

    def _goal_now(self) -> Array:
        r = np.array(self._rot, dtype=np.float64) @ self._axes
        return np.concatenate((r[:, 0], r[:, 1], self._filter.q, [0.0]))

    def _goal_of(self, target: OrientationTarget) -> Array:
        palm = np.array(target.palm, dtype=np.float64)
        meta = np.array(target.metacarpus, dtype=np.float64)
        joints = self._solve(target_rotation(palm, meta, self._axes))
        return np.concatenate((palm, meta, joints, [1.0 if target.frame == "absolute" else 0.0]))

    def _solve(self, goal: Array) -> Array:
        """Wrist angles nearest to the frame `goal` at the reference forearm, in limits.

        A function of the goal alone (the iteration starts from the reference posture
        every time), so each goal is solved once: a millisecond of work per target."""
        key = goal.tobytes()
        known = self._solved.get(key)
        if known is None:
            known = self._iterate(goal)
            if len(self._solved) < _SOLVED_KEPT:
                self._solved[key] = known
        return known.copy()

    def _iterate(self, goal: Array) -> Array:
        full = self._full()
        full[POSITION_JOINTS] = self._p.reference_posture
        q = np.zeros(3)
        for _ in range(_SOLVE_ITERATIONS):
            full[ORIENTATION_JOINTS] = q
            e = rotation_error(np.asarray(self._chain.fk(full).rotation), goal)
            if float(e @ e) < 1e-10:
                break
            j = self._chain.jacobians(full)[1][:, ORIENTATION_JOINTS]
            c = constraint_weights(q, j.T @ e, self._lo, self._hi, 1e-3)
            q = np.clip(q + damped_inverse_apply(j * c, j, self._p.damping, e), self._lo, self._hi)
        return q
