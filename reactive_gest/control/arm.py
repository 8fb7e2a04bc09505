"""The arm SMS: eq. (1) on the palm centre, through C, N and L (Fig. 10).

Each step: read the palm centre x and the position Jacobian J (shoulder and elbow
flexion columns; the forearm and wrist joints belong to the wrist SMS), predict x a
`lead` ahead, take the speed N gives for that predicted error (or the coarticulated
pull), turn it into joint velocities with C J^T (J C J^T + damping^2)^-1 (the gradient
J^T (x - a) in the metric of the task, so the gain is in 1/s whatever the posture), add
a pull towards a natural posture projected on the task's null space (the redundant
swivel of the elbow), and run the result through L.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .arm_command import ArmInputs, arm_command
from .bell import Bell
from .chain import (
    ORIENTATION_JOINTS,
    POSITION_JOINTS,
    ArmLike,
    Floats,
    Rows,
    arm_kinematics_floats,
)
from .errors import ControlError
from .filter import FloatFilter
from .params import ArmParams
from .sequence import Sequencer
from .settle import came_to_rest
from .targets import PositionTarget, SmsEvent

Array = npt.NDArray[np.float64]

#: The natural posture the redundancy resolves towards (shoulder flexion, abduction,
#: rotation, elbow flexion; rad): upper arm forward and out, elbow bent, below the
#: shoulder-hand line.
NATURAL_POSTURE = (0.45, 0.45, 0.0, 1.4)
#: Distance (m) of a hand goal from the rest hand position over which the redundancy's
#: posture goes from the rest posture to the natural one.
_REST_BLEND = 0.25


@dataclass(frozen=True)
class ArmState:
    """A snapshot of the arm SMS: time (s), joints (7,), joint velocities (7,), palm (3,),
    the target being taken and whether the sequence is done (all at time t)."""

    t: float
    q: Array
    dq: Array
    palm: Array
    index: int
    idle: bool


class ArmSms:
    """Drives one arm's palm centre through a sequence of spherical targets.

    The state is held in plain floats (`FloatFilter`): each step works on floats, and the
    `*_floats` methods let a caller that has the kinematics as floats skip the arrays."""

    def __init__(self, chain: ArmLike, params: ArmParams | None = None, q0: Array | None = None):
        self._chain = chain
        self._p = params or ArmParams()
        loop = self._p.loop
        self._lower = np.array(chain.lower, dtype=np.float64)
        self._upper = np.array(chain.upper, dtype=np.float64)
        q = np.array(chain.rest if q0 is None else q0, dtype=np.float64)
        if q.shape != (7,) or not np.all(np.isfinite(q)):
            raise ControlError(f"arm start posture must be 7 finite angles, got {q}")
        q = np.clip(q, self._lower, self._upper)
        self._filter = FloatFilter(q[POSITION_JOINTS].tolist(), loop.omega)
        self._wrist: list[float] = q[ORIENTATION_JOINTS].tolist()
        self._lo4 = self._lower[POSITION_JOINTS]
        self._hi4 = self._upper[POSITION_JOINTS]
        self._lo4_list: list[float] = self._lo4.tolist()
        self._hi4_list: list[float] = self._hi4.tolist()
        posture = self._p.posture or NATURAL_POSTURE
        self._posture = np.clip(np.array(posture, dtype=np.float64), self._lo4, self._hi4)
        rest = np.array(chain.rest, dtype=np.float64)
        self._rest4 = np.clip(rest[POSITION_JOINTS], self._lo4, self._hi4)
        self._rest_palm = np.asarray(chain.fk(rest).position, dtype=np.float64)
        self._rest_palm_list: list[float] = self._rest_palm.tolist()
        self._rest4_list: list[float] = self._rest4.tolist()
        self._posture_list: list[float] = self._posture.tolist()
        self._bell = Bell(loop.bell)
        self._seq = Sequencer(self._bell, loop.sequence)
        reach = getattr(chain, "reach", None)
        self._reach: float | None = None if reach is None else float(reach)
        self._shoulder = np.asarray(getattr(chain, "shoulder", np.zeros(3)), dtype=np.float64)
        self._shoulder_list: list[float] = self._shoulder.tolist()
        self._seq.plan_distance = self._plan_dist
        self._seq.plan_speed = self._speed_towards
        self._jp: Rows = ((0.0,) * 7,) * 3
        self._carry: list[float] = [0.0, 0.0, 0.0]
        self._carry_t = -1e9
        self._still = False
        self._t = 0.0
        self._x_list: Floats = tuple(np.asarray(chain.fk(q).position, dtype=np.float64).tolist())
        self._seq.load(np.zeros((0, 3)), [], [], False, self._x(), self._dist, 0.0)

    # -- public face ---------------------------------------------------------------
    @property
    def q(self) -> Array:
        """The arm's 7 joint angles (rad); the last three are the wrist SMS's, as last set."""
        return np.array(self._filter.q + self._wrist)

    @property
    def q_view(self) -> Array:
        """`q` (the state is held in floats: every read builds a new array)."""
        return np.array(self._filter.q + self._wrist)

    @property
    def q_floats(self) -> list[float]:
        """`q` as 7 floats (a new list)."""
        return self._filter.q + self._wrist

    @property
    def idle(self) -> bool:
        """True once every target of the sequence is reached or reported out of reach."""
        return self._seq.done

    @property
    def t(self) -> float:
        return self._t

    @property
    def state(self) -> ArmState:
        dq = np.zeros(7)
        dq[POSITION_JOINTS] = self._filter.v
        q = self.q
        palm = np.array(self._chain.fk(q).position, dtype=np.float64)
        return ArmState(self._t, q, dq, palm, self._seq.index, self.idle)

    @property
    def settled(self) -> bool:
        """Idle, with nothing carried left to fade, and the last step ended at rest
        (`settle`): further steps would move it by next to nothing, until new targets come
        (or the wrist moves the hand)."""
        return (
            self._still and self._seq.done and self._t - self._carry_t >= 6.0 * self._p.carry_time
        )

    def rest(self, dt: float) -> None:
        """Advance the clock by dt without stepping (while `settled`: a step would move
        nothing that matters)."""
        self._t += dt

    def set_wrist(self, q_wrist: Array) -> None:
        """The forearm rotation and wrist angles (3,), as the wrist SMS has them."""
        self._wrist = np.broadcast_to(np.asarray(q_wrist, dtype=np.float64), (3,)).tolist()

    def set_wrist_floats(self, q_wrist: list[float]) -> None:
        """`set_wrist` with 3 floats; the list is kept, not copied (do not change it)."""
        self._wrist = q_wrist

    def set_targets(self, targets: Sequence[PositionTarget], coarticulated: bool) -> None:
        """Take a new sequence now, from the current state (the motion goes on smoothly)."""
        for k, target in enumerate(targets):
            if not isinstance(target, PositionTarget):
                raise ControlError(f"arm target {k} is a {type(target).__name__}, not a position")
        goals = np.array([t.position for t in targets], dtype=np.float64).reshape(-1, 3)
        acc = [t.accuracy for t in targets]
        win = [t.window for t in targets]
        x, _, self._jp, _ = arm_kinematics_floats(self._chain, self.q_floats)
        self._x_list = x
        here = self._x()
        self._carry_from(goals[0] if len(goals) else here)
        self._seq.load(goals, acc, win, coarticulated, here, self._dist, self._t)
        self._still = False

    def step(self, dt: float) -> list[SmsEvent]:
        """Advance the loop by dt seconds; report what happened at the state it started from."""
        x, _, jp, _ = arm_kinematics_floats(self._chain, self.q_floats)
        return self.step_floats(dt, x, jp)

    def step_with(self, dt: float, x: Array, jp: Array) -> list[SmsEvent]:
        """`step` with the palm position and position Jacobian (3, 7) already computed."""
        return self.step_floats(
            dt, np.asarray(x, dtype=np.float64).tolist(), np.asarray(jp, dtype=np.float64).tolist()
        )

    def step_floats(self, dt: float, x: Floats, jp: Rows) -> list[SmsEvent]:
        """`step_with` in plain floats: the palm position (3) and the Jacobian's 3 rows (at
        least the 4 columns of joints 0-3); both are kept, not copied (do not change them)."""
        self._x_list = x
        self._jp = jp
        f = self._filter
        before = f.state if self._seq.done else None
        events = self._seq.update(self._t, self._dist, x)
        goal, movement = self._seq.leg_point(self._t)
        p = self._p
        age = self._t - self._carry_t
        fade = math.exp(-age / p.carry_time) if age < 6.0 * p.carry_time else 0.0
        done = self._seq.done
        inputs = ArmInputs(
            x,
            goal,
            self._proxy(goal) if movement is not None else goal,
            jp,
            f.q,
            f.v,
            self._posture_list if done else self._posture_for(goal),
            [c * fade for c in self._carry] if fade > 0.0 else None,
            done,
        )
        cmd, dp = arm_command(inputs, movement, self._bell, p, self._lo4_list, self._hi4_list)
        if movement is not None and dp > movement.distance:
            self._seq.stretch(dp)
        f.step_clamped(cmd, dt, self._lo4_list, self._hi4_list, p.loop.max_speed)
        self._still = before is not None and came_to_rest(before, f.state)
        self._t += dt
        return events

    # -- internals ------------------------------------------------------------------
    def _x(self) -> Array:
        """The palm position of the last step, as an array."""
        return np.array(self._x_list, dtype=np.float64)

    def _palm_velocity(self) -> Array:
        """The palm's velocity from joints 0-3 (J v), as an array."""
        j4 = np.array([row[:4] for row in self._jp], dtype=np.float64)
        out: Array = j4 @ np.array(self._filter.v)
        return out

    def _dist(self, goal: list[float]) -> float:
        x0, x1, x2 = self._x_list
        g0, g1, g2 = goal
        return math.sqrt((x0 - g0) ** 2 + (x1 - g1) ** 2 + (x2 - g2) ** 2)

    def _carry_from(self, goal: Array) -> None:
        """Momentum kept from the movement under way: the part of the palm's velocity that
        does not already head for the new goal fades over `carry_time` instead of being
        dropped at once (the new bell takes over the part that does)."""
        v = self._palm_velocity()
        to = goal - self._x()
        n = float(np.sqrt(to @ to))
        along = max(float(v @ to) / n, 0.0) if n > 1e-12 else 0.0
        carry = v - (along / n) * to if n > 1e-12 else v
        self._carry = carry.tolist()
        self._carry_t = self._t

    def _posture_for(self, goal: list[float]) -> list[float]:
        """The posture the redundancy resolves towards for a hand goal: the natural signing
        posture in the sign space, the rest posture (arm hanging) for a goal at the hand's
        rest position, blended over the `_REST_BLEND` metres between."""
        gx, gy, gz = goal
        rx, ry, rz = self._rest_palm_list
        w = min(math.sqrt((rx - gx) ** 2 + (ry - gy) ** 2 + (rz - gz) ** 2) / _REST_BLEND, 1.0)
        r0, r1, r2, r3 = self._rest4_list
        n0, n1, n2, n3 = self._posture_list
        return [r0 + w * (n0 - r0), r1 + w * (n1 - r1), r2 + w * (n2 - r2), r3 + w * (n3 - r3)]

    def _speed_towards(self, goal: list[float]) -> float:
        """The palm's current speed along the direction to `goal` (m/s)."""
        x0, x1, x2 = self._x_list
        t0, t1, t2 = goal[0] - x0, goal[1] - x1, goal[2] - x2
        n = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        if n < 1e-12:
            return 0.0
        v0, v1, v2, v3 = self._filter.v
        j0, j1, j2 = (row[0] * v0 + row[1] * v1 + row[2] * v2 + row[3] * v3 for row in self._jp)
        return (j0 * t0 + j1 * t1 + j2 * t2) / n

    def _plan_dist(self, goal: list[float]) -> float:
        """The distance to the goal's reachable proxy, which the movement is planned over."""
        x0, x1, x2 = self._x_list
        r0, r1, r2 = self._proxy(goal)
        return math.sqrt((x0 - r0) ** 2 + (x1 - r1) ** 2 + (x2 - r2) ** 2)

    def _proxy(self, g: list[float]) -> list[float]:
        """The goal, or the point of the reach sphere towards it if it lies beyond."""
        if self._reach is None:
            return g
        sx, sy, sz = self._shoulder_list
        rx, ry, rz = g[0] - sx, g[1] - sy, g[2] - sz
        n = math.sqrt(rx * rx + ry * ry + rz * rz)
        if n <= self._reach:
            return g
        k = self._reach / n
        return [sx + k * rx, sy + k * ry, sz + k * rz]
