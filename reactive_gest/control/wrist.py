"""The wrist SMS: the hand's orientation through the forearm rotation and the wrist.

It drives joints 4-6 of the arm chain; the arm SMS drives 0-3. Each step takes the time,
the arm's joints 0-3 as they are now, and the hand frame and angular Jacobian of the
whole arm's posture (`Limb` computes them once for both loops). Two ways to hold an
orientation (paper section 4.1):

- `absolute`: eq. (1) on the hand frame: the rotation error between the hand and the
  target frame, through the angular-velocity Jacobian, every step; when the arm moves,
  the wrist compensates and the hand keeps its orientation in the body frame.
- `relative`: the directions are read in the forearm's frame: the wrist angles that give
  the orientation when the forearm is in its reference pose (pointing forward, level, the
  upper arm hanging: `WristParams.reference_posture`) are found once (a short damped
  Gauss-Newton solve), and the loop drives those angles directly; the hand then turns
  with the forearm wherever the arm goes.

Reached: absolute when palm and metacarpus are each within `accuracy` rad of the
target's; relative when every wrist angle is within `accuracy` of its goal, and reported
out of reach instead where the limits stop those angles short of the orientation asked
for by more than `accuracy` (the sequence goes on as when reached).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .arm import start_posture
from .bell import Bell
from .chain import ORIENTATION_JOINTS, POSITION_JOINTS, ArmLike, Floats, Rows
from .errors import ControlError
from .filter import Filter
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
#: Forearm rotations the solve starts from, in order of preference (rad): neutral first.
_FOREARM_STARTS = (0.0, -0.5 * math.pi, 0.5 * math.pi, -math.pi)
#: Solutions whose errors differ by less than this (rad) are taken as equally good.
_SAME_ERROR = 1e-4
#: Solved goal frames kept per wrist (a lexicon's signs come back to the same ones).
_SOLVED_KEPT = 1024


class WristSms:
    """Drives one hand's orientation (palm and metacarpus directions).

    `q`, `v`, `a` are the filter's state (forearm rotation, wrist flexion and deviation) in
    plain floats (a step replaces the lists)."""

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
        self._lower = np.array(chain.lower, dtype=np.float64)[ORIENTATION_JOINTS]
        self._upper = np.array(chain.upper, dtype=np.float64)[ORIENTATION_JOINTS]
        self._lower_floats: list[float] = self._lower.tolist()
        self._upper_floats: list[float] = self._upper.tolist()
        full = start_posture(chain, q0, "wrist")
        self.q: list[float] = full[ORIENTATION_JOINTS].tolist()
        self.v: list[float] = [0.0] * 3
        self.a: list[float] = [0.0] * 3
        self._filter = Filter(self._p.loop.omega)
        self._bell = Bell(self._p.loop.bell)
        self._seq = Sequencer(self._bell, self._p.loop.sequence)
        self._arm_before: Floats | None = None  # the arm's joints 0-3 at the last step
        self._axes_list: list[list[float]] = self._axes.tolist()
        self._picks = signed_permutation(self._axes_list)
        self._rot: Rows = np.asarray(chain.fk(full).rotation, dtype=np.float64).tolist()
        self._hand = self._frame(self._rot)
        self._seq.load(np.zeros((0, 11)), [], [], False, self._goal_now(), self._dist, 0.0)
        self._still = False
        self._solved: dict[bytes, tuple[Array, float]] = {}
        self._short: dict[int, float] = {}
        #: the angles the loop drives to, while it drives to angles (a relative frame)
        self.heading: list[float] | None = list(self.q)

    @property
    def idle(self) -> bool:
        return self._seq.done

    @property
    def settled(self) -> bool:
        """Idle, and the last step ended at rest (`settle`): with the arm settled too,
        further steps would move it by next to nothing, until new targets come."""
        return self._still and self._seq.done

    def set_targets(
        self,
        targets: Sequence[OrientationTarget],
        coarticulated: bool,
        t: float,
        arm: Floats,
    ) -> None:
        """Take a new sequence at time t, the arm's joints 0-3 at `arm` (absolute targets
        start from the hand frame they give with this loop's angles)."""
        for k, target in enumerate(targets):
            if not isinstance(target, OrientationTarget):
                kind = type(target).__name__
                raise ControlError(f"wrist target {k} is a {kind}, not an orientation")
        full = np.array([*arm[0:4], *self.q], dtype=np.float64)
        self._rot = np.asarray(self._chain.fk(full).rotation, dtype=np.float64).tolist()
        self._hand = self._frame(self._rot)
        goals = [self._goal_of(target) for target in targets]
        #: per target, the rotation its angles leave short of the orientation when that is
        #: more than its accuracy (a relative target the limits stop short): reported out
        #: of reach when its angles are reached
        self._short = {
            k: float(g[10])
            for k, (g, target) in enumerate(zip(goals, targets, strict=True))
            if g[10] > target.accuracy
        }
        self._seq.load(
            np.array(goals).reshape(-1, 11),
            [target.accuracy for target in targets],
            [target.window for target in targets],
            coarticulated,
            self._goal_now(),
            self._dist,
            t,
        )
        self._still = False

    def step(self, t: float, dt: float, arm: Floats, rotation: Rows, jw: Rows) -> list[SmsEvent]:
        """Advance the loop from time t to t + dt, with the arm's joints 0-3 at `arm` (4)
        and the rows of the hand rotation and of the angular Jacobian (7 columns) of the
        whole posture (all kept, not copied); report what happened at the state it
        started from."""
        self._rot = rotation
        self._hand = self._frame(rotation)
        before = (self.q, self.v, self.a) if self._seq.done else None
        events = self._seq.update(t, self._dist)
        if events and self._short:
            events = [self._honest(e) for e in events]
        leg = self._seq.leg(t)
        loop = self._p.loop
        n0, n1, n2, n3 = arm
        if self._arm_before is None:
            arm_rate = [0.0, 0.0, 0.0, 0.0]
        else:  # the arm's rate estimated from its last two postures (the feedforward)
            p0, p1, p2, p3 = self._arm_before
            arm_rate = [(n0 - p0) / dt, (n1 - p1) / dt, (n2 - p2) / dt, (n3 - p3) / dt]
        self._arm_before = arm
        goal = leg.goal.tolist()
        self.heading = None if goal[9] > 0.5 else goal[6:9]
        if goal[9] > 0.5:
            # feedback on the hand frame's error, plus feedforward cancelling the turn the
            # arm gives the hand
            e = frame_error(goal, self._hand)
            if e is None:  # half a turn: the array form finds the axis
                aim = np.array(target_frame(goal, self._axes_list))
                e = rotation_error(np.array(rotation), aim).tolist()
            cmd = absolute_command(
                e, jw, self.q, self.v, arm_rate, leg.movement, self._bell, self._p,
                self._lower_floats, self._upper_floats,
            )  # fmt: skip
        else:
            cmd = relative_command(goal, self.q, self.v, leg.movement, self._bell, self._p)
        state = self._filter.step_floats(
            (self.q, self.v, self.a), cmd, dt, self._lower_floats, self._upper_floats,
            loop.max_speed,
        )  # fmt: skip
        self.q, self.v, self.a = state
        self._still = before is not None and came_to_rest(before, state)
        return events

    # -- internals ------------------------------------------------------------------
    def _honest(self, event: SmsEvent) -> SmsEvent:
        """A relative target whose angles are reached but leave the hand short of the
        orientation: out of reach, by that much."""
        short = self._short.get(event.index)
        if event.kind != "reached" or short is None:
            return event
        return SmsEvent("unreachable", event.index, event.t, short)

    def _frame(self, rotation: Rows) -> Mat:
        """The hand's axes in the world, for `_dist` and the frame error."""
        if self._picks is not None:
            return permuted_frame(rotation, self._picks)
        return hand_frame(rotation, self._axes_list)

    def _dist(self, g: list[float]) -> float:
        if not g[9] > 0.5:
            q = self.q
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
        """The goal that holds the hand as it is: its directions and this loop's angles."""
        r = np.array(self._rot, dtype=np.float64) @ self._axes
        return np.concatenate((r[:, 0], r[:, 1], self.q, [0.0, 0.0]))

    def _goal_of(self, target: OrientationTarget) -> Array:
        """Goal vector of a target: palm (3), metacarpus (3), the relative frame's wrist
        angles (3), 1 for an absolute frame (0: relative), and how far (rad) those angles
        leave the hand from the orientation asked for (the limits can stop them short)."""
        palm = np.array(target.palm, dtype=np.float64)
        meta = np.array(target.metacarpus, dtype=np.float64)
        joints, short = self._solve(target_rotation(palm, meta, self._axes))
        absolute = target.frame == "absolute"
        return np.concatenate(
            (palm, meta, joints, [1.0 if absolute else 0.0, 0.0 if absolute else short])
        )

    def _solve(self, goal: Array) -> tuple[Array, float]:
        """Wrist angles nearest to the frame `goal` at the reference forearm, in limits,
        and the rotation (rad) they leave between the hand and the goal.

        A function of the goal alone (the iteration starts from the reference posture
        every time), so each goal is solved once: a millisecond of work per target."""
        key = goal.tobytes()
        known = self._solved.get(key)
        if known is None:
            known = self._iterate(goal)
            if len(self._solved) < _SOLVED_KEPT:
                self._solved[key] = known
        return known[0].copy(), known[1]

    def _iterate(self, goal: Array) -> tuple[Array, float]:
        """The best of damped Gauss-Newton solves from a few forearm rotations: one start
        can stall on a limit (a goal half a turn of the forearm away, its nearer way
        blocked by the stop), and which start wins must not depend on rounding (the two
        arms' mirrored goals then give mirrored angles)."""
        best, best_error = np.zeros(3), math.inf
        for forearm in _FOREARM_STARTS:
            start = np.clip(np.array([forearm, 0.0, 0.0]), self._lower, self._upper)
            q, error = self._descend(goal, start)
            if error < best_error - _SAME_ERROR:
                best, best_error = q, error
        return best, best_error

    def _descend(self, goal: Array, q: Array) -> tuple[Array, float]:
        """Damped Gauss-Newton from q towards the frame `goal` at the reference forearm;
        the angles and their remaining rotation error (rad)."""
        full = np.zeros(7)
        full[POSITION_JOINTS] = self._p.reference_posture
        error = math.inf
        for _ in range(_SOLVE_ITERATIONS):
            full[ORIENTATION_JOINTS] = q
            e = rotation_error(np.asarray(self._chain.fk(full).rotation), goal)
            error = math.sqrt(float(e @ e))
            if error * error < 1e-10:
                break
            j = self._chain.jacobians(full)[1][:, ORIENTATION_JOINTS]
            c = constraint_weights(q, j.T @ e, self._lower, self._upper, 1e-3)
            step = damped_inverse_apply(j * c, j, self._p.damping, e)
            q = np.clip(q + step, self._lower, self._upper)
        full[ORIENTATION_JOINTS] = q
        e = rotation_error(np.asarray(self._chain.fk(full).rotation), goal)
        return q, math.sqrt(float(e @ e))
