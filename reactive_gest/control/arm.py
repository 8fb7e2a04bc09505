"""The arm SMS: the palm centre through C, N and L (Fig. 10).

Each step takes the time, the palm centre x and the position Jacobian J of the arm's
current posture (joints 0-3 are this loop's; the forearm and wrist joints belong to the
wrist SMS, and `Limb` steps the two on one forward kinematics). A coarticulated sequence
is eq. (1) on the palm: x predicted a `lead` ahead, the blend's pull turned into joint
velocities by C J^T (J C J^T + damping^2)^-1 (`arm_command`). A discrete movement goes in
joint space to the posture that puts the palm on the goal (`arm_posture`), its bell N read
on the way left along that line (docs/motion-model.md, "Discrete movements"). Both run
through L.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from .arm_command import ArmInputs, arm_command
from .arm_posture import PostureSolver
from .bell import Bell, Movement
from .chain import POSITION_JOINTS, ArmLike, Floats, Rows, kinematics_floats_of
from .errors import ControlError
from .filter import Filter
from .params import ArmParams
from .sequence import Sequencer
from .settle import came_to_rest
from .targets import PositionTarget, SmsEvent

Array = npt.NDArray[np.float64]

#: The natural posture the redundancy resolves towards (shoulder flexion, abduction,
#: rotation, elbow flexion; rad): upper arm forward and out, elbow bent, below the
#: shoulder-hand line.
NATURAL_POSTURE = (0.45, 0.45, 0.0, 1.4)
#: How long (s) the hold of a sequence's last target, entered, goes on at the movement's
#: own time scale before it settles at `Bell.hold_time`'s (a hold on the movement's time
#: scale has a gain of 0.25 /s: a held arm crept for seconds, and rest was not still).
#: Shorter holds are the steps between the segments of a track, left as they were.
HOLD_DELAY = 0.05
#: Distance (m) of a hand goal from the rest hand position over which the redundancy's
#: posture goes from the rest posture to the natural one.
_REST_BLEND = 0.25


def start_posture(chain: ArmLike, q0: Array | None, what: str) -> Array:
    """The 7 arm angles a loop starts from (the chain's rest by default), within limits."""
    q = np.array(chain.rest if q0 is None else q0, dtype=np.float64)
    if q.shape != (7,) or not np.all(np.isfinite(q)):
        raise ControlError(f"{what} start posture must be 7 finite arm angles, got {q}")
    out: Array = np.clip(q, chain.lower, chain.upper)
    return out


class ArmSms:
    """Drives one arm's palm centre (joints 0-3) through a sequence of spherical targets.

    `q`, `v`, `a` are the filter's state in plain floats (a step replaces the lists)."""

    def __init__(self, chain: ArmLike, params: ArmParams | None = None, q0: Array | None = None):
        self._p = params or ArmParams()
        loop = self._p.loop
        lower = np.array(chain.lower, dtype=np.float64)[POSITION_JOINTS]
        upper = np.array(chain.upper, dtype=np.float64)[POSITION_JOINTS]
        self._lower: list[float] = lower.tolist()
        self._upper: list[float] = upper.tolist()
        q = start_posture(chain, q0, "arm")
        self.q: list[float] = q[POSITION_JOINTS].tolist()
        self.v: list[float] = [0.0] * 4
        self.a: list[float] = [0.0] * 4
        self._filter = Filter(loop.omega)
        posture = np.array(self._p.posture or NATURAL_POSTURE, dtype=np.float64)
        self._posture: list[float] = np.clip(posture, lower, upper).tolist()
        rest = np.array(chain.rest, dtype=np.float64)
        self._rest: list[float] = np.clip(rest[POSITION_JOINTS], lower, upper).tolist()
        self._rest_palm: list[float] = np.asarray(chain.fk(rest).position).tolist()
        self._rest_wrist: list[float] = rest[4:7].tolist()
        self._bell = Bell(loop.bell)
        self._seq = Sequencer(self._bell, loop.sequence)
        reach = getattr(chain, "reach", None)
        self._reach: float | None = None if reach is None else float(reach)
        self._shoulder: list[float] = np.asarray(getattr(chain, "shoulder", np.zeros(3))).tolist()
        self._seq.plan_distance = self._plan_dist
        self._seq.plan_speed = self._speed_towards
        self._x: Floats = tuple(np.asarray(chain.fk(q).position, dtype=np.float64).tolist())
        self._jp: Rows = ((0.0,) * 7,) * 3
        self._carry: list[float] = [0.0, 0.0, 0.0]
        self._carry_t = -1e9
        self._solver = PostureSolver(
            kinematics_floats_of(chain), self._p, self._bell, self._lower, self._upper
        )
        # the joint-space movement under way (`_joint_command`): the task-space movement it
        # was planned for, the joint goal, its bell and the momentum it carries
        self._joint_for: Movement | None = None
        self._joint_goal: list[float] = list(self.q)
        self._joint_aim: list[float] = []  # the palm goal it was solved for
        self._joint_wrist: list[float] = []  # and the wrist angles
        self._joint_moving = False  # whether the goal has followed the wrist unconverged
        self._joint_move = Movement(1.0, 1.0, 1.0)
        self._joint_carry: list[float] = [0.0] * 4
        self._joint_carry_t = -1e9
        self._hold_from: float | None = None  # when a lasting hold of the last target began
        self._still = False
        self._settled = False
        self._seq.load(np.zeros((0, 3)), [], [], False, np.array(self._x), self._dist, 0.0)

    @property
    def params(self) -> ArmParams:
        return self._p

    @property
    def lower(self) -> list[float]:
        """The lower limits of joints 0-3."""
        return self._lower

    @property
    def upper(self) -> list[float]:
        """The upper limits of joints 0-3."""
        return self._upper

    @property
    def idle(self) -> bool:
        """True once every target of the sequence is reached or reported out of reach."""
        return self._seq.done

    @property
    def settled(self) -> bool:
        """Idle, with nothing carried left to fade, and the last step ended at rest
        (`settle`): further steps would move it by next to nothing, until new targets come
        (or the wrist moves the hand)."""
        return self._settled

    def set_targets(
        self,
        targets: Sequence[PositionTarget],
        coarticulated: bool,
        t: float,
        x: Floats,
        jp: Rows,
    ) -> None:
        """Take a new sequence at time t from the current state, whose palm is x and
        position Jacobian jp (the motion goes on smoothly)."""
        for k, target in enumerate(targets):
            if not isinstance(target, PositionTarget):
                raise ControlError(f"arm target {k} is a {type(target).__name__}, not a position")
        goals = np.array([t.position for t in targets], dtype=np.float64).reshape(-1, 3)
        self._x, self._jp = x, jp
        here = np.array(x, dtype=np.float64)
        self._carry_from(goals[0] if len(goals) else here, t)
        acc = [target.accuracy for target in targets]
        win = [target.window for target in targets]
        self._seq.load(goals, acc, win, coarticulated, here, self._dist, t)
        self._still = self._settled = False

    def step(
        self,
        t: float,
        dt: float,
        x: Floats,
        jp: Rows,
        wrist: Sequence[float],
        guard: Callable[[list[float]], list[float]] | None = None,
    ) -> list[SmsEvent]:
        """Advance the loop from time t to t + dt, from the posture whose palm centre is x
        (3) and whose position Jacobian's rows are jp (at least the 4 columns of joints
        0-3; both kept, not copied), the forearm and wrist at `wrist` (3); report what
        happened at the state it started from."""
        self._x, self._jp = x, jp
        seq = self._seq
        before = (self.q, self.v, self.a) if seq.done else None
        events = seq.update(t, self._dist, x)
        goal, movement = seq.leg_point(t)
        p = self._p
        if movement is not None:  # a discrete movement, or holding its end: joint space
            cmd = self._joint_command(goal, movement, wrist, t)
        else:  # the coarticulated blend: eq. (1) on the palm
            age = t - self._carry_t
            fade = math.exp(-age / p.carry_time) if age < 6.0 * p.carry_time else 0.0
            done = seq.done
            inputs = ArmInputs(
                x,
                goal,
                goal,
                jp,
                self.q,
                self.v,
                self._posture if done else self._posture_for(goal),
                [c * fade for c in self._carry] if fade > 0.0 else None,
                done,
            )
            cmd, _ = arm_command(inputs, None, self._bell, p, self._lower, self._upper)
        if guard is not None:  # the body felt by the hand (`guard`)
            cmd = guard(cmd)
        state = self._filter.step_floats(
            (self.q, self.v, self.a), cmd, dt, self._lower, self._upper, p.loop.max_speed
        )
        self.q, self.v, self.a = state
        self._still = before is not None and came_to_rest(before, state)
        momentum = max(self._carry_t, self._joint_carry_t)
        self._settled = self._still and seq.done and t + dt - momentum >= 6.0 * p.carry_time
        return events

    def _joint_command(
        self, goal: list[float], movement: Movement, wrist: Sequence[float], t: float
    ) -> list[float]:
        """The joint velocity command (4) of a discrete movement: a bell in joint space,
        along the straight line to the posture that puts the palm on the goal (following
        the wrist while it moves the palm), ending where the palm enters the target's
        sphere, over the time the palm's movement takes (`movement_time`). The momentum of
        a movement cut short fades as the palm's does in task space."""
        q, v = self.q, self.v
        aim = self._proxy(goal)
        comfortable = self._posture_for(goal)
        if movement is not self._joint_for:  # a new movement: plan it
            self._joint_for = movement
            if aim == self._joint_aim and list(wrist) == self._joint_wrist:
                target = self._joint_goal  # the same goal (holding it): solved already
            else:
                target = self._solver.solve(aim, wrist, comfortable)
            self._joint_aim = list(aim)
            self._joint_moving = False
            self._joint_move, carry, entered = self._joint_plan(q, target, wrist, aim, movement)
            self._hold_from = t if entered and self._seq.done else None
            self._joint_carry = carry
            if any(carry):  # a still arm carries nothing: nothing to wait for
                self._joint_carry_t = t
        elif list(wrist) != self._joint_wrist:  # the wrist moved the palm: follow it
            target = self._solver.solve(aim, wrist, comfortable, 1, self._joint_goal)
            self._joint_moving = True
        elif self._joint_moving:  # the wrist has stopped: converge once, from there
            target = self._solver.solve(aim, wrist, comfortable, start=self._joint_goal)
            self._joint_moving = False
        else:
            target = self._joint_goal
        if self._hold_from is not None and t - self._hold_from >= HOLD_DELAY:
            # a hold that lasts (nothing follows): at the settling gain from now on
            self._joint_move = dataclasses.replace(self._joint_move, duration=self._bell.hold_time)
            self._hold_from = None
        self._joint_goal = target
        self._joint_wrist = list(wrist)
        lead = self._p.loop.lead
        ep = [g - qk - lead * vk for g, qk, vk in zip(target, q, v, strict=True)]
        d = math.sqrt(sum(e * e for e in ep))
        if d > self._joint_move.distance and not self._seq.done:
            # carried further than the movement began (momentum of one cut short): it now
            # starts from there, at the same pace (as `Sequencer.stretch` in task space)
            self._joint_move = dataclasses.replace(self._joint_move, distance=d)
        k = self._bell.speed(self._joint_move, d) / d if d > 1e-12 else 0.0
        cmd = [k * e for e in ep]
        age = t - self._joint_carry_t
        carry_time = self._p.carry_time
        if age < 6.0 * carry_time:
            fade = math.exp(-age / carry_time)
            cmd = [c + fade * m for c, m in zip(cmd, self._joint_carry, strict=True)]
        return cmd

    def _joint_plan(
        self,
        q: list[float],
        target: list[float],
        wrist: Sequence[float],
        aim: list[float],
        movement: Movement,
    ) -> tuple[Movement, list[float], bool]:
        """The bell of a joint-space movement from q to `target` for the palm's
        `movement`: in radians along the line, its sphere the part of the line inside the
        palm's (so the bell ends where the palm enters it, as in task space), the speed the
        joints already have along the line carried on. A target already entered is held:
        the bell then starts from twice its sphere, as the palm's hold does. With it, the
        momentum to fade: the joints' velocity across the line; and whether the palm
        began inside the target's sphere."""
        gap = [g - qk for g, qk in zip(target, q, strict=True)]
        span = math.sqrt(sum(g * g for g in gap))
        duration, end = self._solver.movement_time(
            q, target, wrist, movement.distance, movement.accuracy
        )
        duration = max(duration, movement.duration)
        entry = self._solver.entry(q, target, wrist, aim, movement.accuracy)
        if entry < 1.0:
            accuracy = (1.0 - entry) * span
        else:  # the line's end is outside (the goal beyond reach, or the solve not yet
            # converged at a singular posture): the sphere as the palm's distances map to
            # the joints' there
            accuracy = movement.accuracy * span / end if end > 1e-9 else 0.0
        accuracy = max(accuracy, 1e-9)
        start = span if entry > 0.0 else 2.0 * accuracy
        v = self.v
        along = sum(vk * g for vk, g in zip(v, gap, strict=True)) / span if span > 1e-12 else 0.0
        across = (
            [vk - along * g / span for vk, g in zip(v, gap, strict=True)]
            if span > 1e-12
            else list(v)
        )
        bell = self._bell.plan_timed(start, accuracy, duration, max(along, 0.0))
        return bell, across, entry <= 0.0

    def planned_time(self, start: Floats, goal: Floats, accuracy: float) -> float:
        """The time scale (s) this loop plans for a discrete movement of the palm from
        `start` to `goal` (its sphere of radius `accuracy`), the wrist at rest: what the
        compiler's estimates read."""
        wrist = self._rest_wrist
        aim = self._proxy(list(goal))
        here = self._solver.solve(self._proxy(list(start)), wrist, self._posture_for(list(start)))
        there = self._solver.solve(aim, wrist, self._posture_for(list(goal)))
        distance = math.dist(start, aim)
        duration, _ = self._solver.movement_time(here, there, wrist, distance, accuracy)
        return duration

    def goal_posture(self, goal: Floats, wrist: Sequence[float] | None = None) -> list[float]:
        """The joint goal (joints 0-3) that a discrete movement of the palm to `goal` ends
        on, the forearm and wrist at `wrist` (3; their rest angles by default): the same
        whatever the arm did before."""
        held = self._rest_wrist if wrist is None else list(wrist)
        return self._solver.solve(self._proxy(list(goal)), held, self._posture_for(list(goal)))

    def _palm_velocity(self) -> Array:
        """The palm's velocity from joints 0-3 (J v)."""
        j4 = np.array([row[:4] for row in self._jp], dtype=np.float64)
        out: Array = j4 @ np.array(self.v)
        return out

    def _dist(self, goal: list[float]) -> float:
        x0, x1, x2 = self._x
        g0, g1, g2 = goal
        return math.sqrt((x0 - g0) ** 2 + (x1 - g1) ** 2 + (x2 - g2) ** 2)

    def _carry_from(self, goal: Array, t: float) -> None:
        """Momentum kept from the movement under way: the part of the palm's velocity that
        does not already head for the new goal fades over `carry_time` instead of being
        dropped at once (the new bell takes over the part that does)."""
        v = self._palm_velocity()
        to = goal - np.array(self._x, dtype=np.float64)
        n = float(np.sqrt(to @ to))
        along = max(float(v @ to) / n, 0.0) if n > 1e-12 else 0.0
        carry = v - (along / n) * to if n > 1e-12 else v
        self._carry = carry.tolist()
        self._carry_t = t

    def _posture_for(self, goal: list[float]) -> list[float]:
        """The posture the redundancy resolves towards for a hand goal: the natural signing
        posture in the sign space, the rest posture (arm hanging) for a goal at the hand's
        rest position, blended over the `_REST_BLEND` metres between."""
        gx, gy, gz = goal
        rx, ry, rz = self._rest_palm
        w = min(math.sqrt((rx - gx) ** 2 + (ry - gy) ** 2 + (rz - gz) ** 2) / _REST_BLEND, 1.0)
        r0, r1, r2, r3 = self._rest
        n0, n1, n2, n3 = self._posture
        return [r0 + w * (n0 - r0), r1 + w * (n1 - r1), r2 + w * (n2 - r2), r3 + w * (n3 - r3)]

    def _speed_towards(self, goal: list[float]) -> float:
        """The palm's current speed along the direction to `goal` (m/s)."""
        x0, x1, x2 = self._x
        t0, t1, t2 = goal[0] - x0, goal[1] - x1, goal[2] - x2
        n = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        if n < 1e-12:
            return 0.0
        v0, v1, v2, v3 = self.v
        j0, j1, j2 = (row[0] * v0 + row[1] * v1 + row[2] * v2 + row[3] * v3 for row in self._jp)
        return (j0 * t0 + j1 * t1 + j2 * t2) / n

    def _plan_dist(self, goal: list[float]) -> float:
        """The distance to the goal's reachable proxy, which the movement is planned over."""
        x0, x1, x2 = self._x
        r0, r1, r2 = self._proxy(goal)
        return math.sqrt((x0 - r0) ** 2 + (x1 - r1) ** 2 + (x2 - r2) ** 2)

    def _proxy(self, g: list[float]) -> list[float]:
        """The goal, or the point of the reach sphere towards it if it lies beyond."""
        if self._reach is None:
            return g
        sx, sy, sz = self._shoulder
        rx, ry, rz = g[0] - sx, g[1] - sy, g[2] - sz
        n = math.sqrt(rx * rx + ry * ry + rz * rz)
        if n <= self._reach:
            return g
        k = self._reach / n
        return [sx + k * rx, sy + k * ry, sz + k * rz]
