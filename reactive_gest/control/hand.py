"""The finger SMS of one hand: configuration targets under direct control.

The paper's five finger chains, stepped together as one array of 20 angles (finger-major:
thumb, index, middle, ring, little; 4 joints each). There is no Jacobian (section 5.2:
"a direct control"): the error is in joint space. Each finger is its own loop with its
own bell movement, planned from its own largest angle change, so a finger that barely
moves does so slowly and all of them arrive together only if their changes match. The
coupling theta3 = 2/3 theta2 is held at every step: the mimic joints are not driven but
set from their source joint.

A configuration target is reached when every angle is within `accuracy` of its goal.
`HandPair` steps two hands as one (3, 40) filter state, with the same result.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .bell import Bell, Movement
from .chain import HandChain
from .errors import ControlError
from .filter import JointFilter, TrackStep
from .params import HandParams
from .sequence import BlendPair, Leg, Sequencer
from .settle import came_to_rest
from .targets import ConfigurationTarget, SmsEvent

Array = npt.NDArray[np.float64]
FINGERS = 5


class HandSms:
    """Drives the 20 finger angles of one hand through configuration targets."""

    def __init__(
        self, chain: HandChain, params: HandParams | None = None, q0: Array | None = None
    ) -> None:
        self._chain = chain
        self._p = params or HandParams()
        q = np.array(chain.rest if q0 is None else q0, dtype=np.float64)
        if q.shape != (20,) or not np.all(np.isfinite(q)):
            raise ControlError(f"hand start angles must be 20 finite numbers, got {q}")
        q = np.clip(q, chain.lower, chain.upper)
        chain.couple(q)
        self._filter = JointFilter(q, self._p.loop.omega)
        self._driven = np.ones(20, dtype=bool)
        for m in chain.mimic:
            self._driven[m.joint] = False
        self._dst = np.array([m.joint for m in chain.mimic], dtype=np.intp)
        self._src = np.array([m.source for m in chain.mimic], dtype=np.intp)
        self._mult = np.array([m.multiplier for m in chain.mimic], dtype=np.float64)
        self._off = np.array([m.offset for m in chain.mimic], dtype=np.float64)
        self._has_off = bool(np.any(self._off != 0.0))
        # the coupling as one product x @ P: identity on the driven joints, a mimic joint's
        # column picks its source times the multiplier (exact: the other terms are zeros)
        self._couple_matrix = np.eye(20)
        for m in chain.mimic:
            self._couple_matrix[:, m.joint] = 0.0
            self._couple_matrix[m.source, m.joint] = m.multiplier
        loop = self._p.loop
        limits = free_limits(chain.lower, chain.upper, self._driven)
        self._tracker = TrackStep(
            loop.omega, loop.lead, loop.track_gain, loop.max_speed, self._couple_matrix, limits
        )
        self._bell = Bell(loop.bell)
        self._seq = Sequencer(self._bell, loop.sequence)
        self._serial = -1
        self._fingers: list[Movement] = []
        self._t = 0.0
        self._seq.load(np.zeros((0, 20)), [], [], False, q, self._dist, 0.0)
        self._still = False

    @property
    def q(self) -> Array:
        """The 20 finger angles (rad)."""
        return self._filter.q.copy()

    @property
    def idle(self) -> bool:
        return self._seq.done

    @property
    def settled(self) -> bool:
        """Idle, and the last step ended at rest (`settle`): further steps would move
        it by next to nothing, until new targets come."""
        return self._still and self._seq.done

    def rest(self, dt: float) -> None:
        """Advance the clock by dt without stepping (while `settled`: a step would move
        nothing that matters)."""
        self._t += dt

    @property
    def t(self) -> float:
        return self._t

    def set_targets(self, targets: Sequence[ConfigurationTarget], coarticulated: bool) -> None:
        """Take a new sequence of hand configurations now, from the current angles."""
        goals = []
        for k, target in enumerate(targets):
            if not isinstance(target, ConfigurationTarget):
                kind = type(target).__name__
                raise ControlError(f"hand target {k} is a {kind}, not a configuration")
            g = np.array(target.angles, dtype=np.float64)
            g = np.clip(g, self._chain.lower, self._chain.upper)
            self._chain.couple(g)
            goals.append(g)
        self._seq.load(
            np.array(goals).reshape(-1, 20),
            [t.accuracy for t in targets],
            [t.window for t in targets],
            coarticulated,
            self._filter.q,
            self._dist,
            self._t,
        )
        self._still = False

    def step(self, dt: float) -> list[SmsEvent]:
        """Advance every finger by dt; report what happened at the state it started from."""
        before = self._filter.x.tolist() if self._seq.done else None
        events, leg = self._leg(self._tracker.goal_parts[0])
        if leg.movement is not None or not self._track(leg.goal, dt):
            self._step_general(leg, dt)
        self._still = before is not None and came_to_rest(before, self._filter.x.tolist())
        self._t += dt
        return events

    # -- internals ------------------------------------------------------------------
    def _track(self, goal: Array, dt: float) -> bool:
        """The step towards a coarticulated blend in one product (`TrackStep`); False, the
        state untouched, when a bound or a limit acts there."""
        x = self._tracker.step(self._filter.x, (goal,), dt)
        if x is None:
            return False
        self._filter.x = x
        if self._has_off:
            self._couple_offsets()
        return True

    def _step_general(self, leg: Leg, dt: float) -> None:
        """Command, filter, limits and coupling, one operation each."""
        loop = self._p.loop
        x = self._filter.x
        qd = self._velocity(leg, (leg.goal - x[0]) - loop.lead * x[1])
        # the mimic joints' commands do not matter: each joint's filter is its own, and
        # `_couple` overwrites the mimic joints' whole state after the step
        np.maximum(qd, -loop.max_speed, out=qd)
        np.minimum(qd, loop.max_speed, out=qd)
        f = self._filter
        f.step(qd, dt)
        f.clamp(self._chain.lower, self._chain.upper)
        self._couple()

    def _leg(self, out: Array) -> tuple[list[SmsEvent], Leg]:
        """This step's events and leg; a blend is written into `out` (the tracking step's
        goal buffer)."""
        events = self._seq.update(self._t, self._dist)
        return events, self._seq.leg(self._t, out)

    def _velocity(self, leg: Leg, ep: Array) -> Array:
        """The command for the predicted error `ep` (goal - q - lead v)."""
        if leg.movement is None:
            out: Array = self._p.loop.track_gain * ep
            return out
        if leg.serial != self._serial:
            self._plan(leg.goal, leg.movement.accuracy, leg.serial)
        return self._bell_command(ep)

    def _plan(self, goal: Array, accuracy: float, serial: int) -> None:
        change = np.abs(goal - self._filter.q).reshape(FINGERS, 4).max(axis=1)
        self._fingers = [self._bell.plan(float(c), accuracy) for c in change]
        self._serial = serial

    def _bell_command(self, ep: Array) -> Array:
        per = ep.reshape(FINGERS, 4)
        speed = self._bell.speed
        scale = [
            speed(m, d) / d if d > 1e-12 else 0.0
            for m, d in zip(self._fingers, _row_max(np.abs(per)), strict=True)
        ]
        out: Array = (per * np.array(scale)[:, None]).reshape(20)
        return out

    def _couple(self) -> None:
        self._filter.x = self._filter.x.dot(self._couple_matrix)
        if self._has_off:
            self._couple_offsets()

    def _couple_offsets(self) -> None:
        self._filter.x[0, self._dst] += self._off

    def _dist(self, goal: list[float]) -> float:
        q: list[float] = self._filter.x[0].tolist()
        far: float = max(map(abs, map(operator.sub, goal, q)))
        return far


def _row_max(a: Array) -> list[float]:
    """Each row's largest value: the ufunc's own reduction, without the Python wrapper
    of ``ndarray.max`` (a third of the cost at this size)."""
    out: list[float] = np.maximum.reduce(a, axis=1).tolist()
    return out


def free_limits(lower: Array, upper: Array, driven: Array) -> tuple[list[float], list[float]]:
    """The joint limits as floats, infinite for the mimic joints: their state is set from
    their source's after the step, whatever a clamp did to it."""
    lo = np.where(driven, lower, -np.inf).tolist()
    hi = np.where(driven, upper, np.inf).tolist()
    return lo, hi


class HandPair:
    """Both hands stepped as one (3, 40) filter state: the same arithmetic as two `step`s
    (each hand's own sequence and command), with the filter, the bound on the command, the
    limits and the coupling run once on both, which halves numpy's per-call cost of it.

    Each hand's filter state is left as a view of the shared one, so the hands stay usable
    on their own (`q`, `set_targets`, even `step`: the pair then gathers them again)."""

    def __init__(self, left: HandSms, right: HandSms) -> None:
        self._hands = (left, right)
        loop = left._p.loop
        if loop != right._p.loop:
            raise ControlError("a hand pair needs the same loop parameters for both hands")
        self._top, self._lead, self._gain = loop.max_speed, loop.lead, loop.track_gain
        self._filter = JointFilter(np.concatenate((left._filter.q, right._filter.q)), loop.omega)
        chains = (left._chain, right._chain)
        self._lower = np.concatenate([c.lower for c in chains])
        self._upper = np.concatenate([c.upper for c in chains])
        self._couple = np.zeros((40, 40))
        self._couple[:20, :20] = left._couple_matrix
        self._couple[20:, 20:] = right._couple_matrix
        self._offsets = left._has_off or right._has_off
        self._views: tuple[Array, Array] | None = None
        limits = [free_limits(h._chain.lower, h._chain.upper, h._driven) for h in self._hands]
        self._tracker = TrackStep(
            loop.omega, loop.lead, loop.track_gain, loop.max_speed, self._couple,
            (limits[0][0] + limits[1][0], limits[0][1] + limits[1][1]), (20, 20),
        )  # fmt: skip
        left_part, right_part = self._tracker.goal_parts
        self._blends = BlendPair(
            left._seq, right._seq, self._tracker.goal_row, (left_part, right_part)
        )

    def step(self, dt: float) -> tuple[list[SmsEvent], list[SmsEvent]]:
        """Advance both hands by dt; each hand's events, as its own `step` gives them."""
        left, right = self._hands
        # written out, not a comprehension (a call per step)
        before = (
            left._filter.x.tolist() if left._seq.done else None,
            right._filter.x.tolist() if right._seq.done else None,
        )
        events_left = left._seq.update(left._t, left._dist)
        events_right = right._seq.update(right._t, right._dist)
        leg_left, leg_right = self._blends.legs(left._t, right._t)
        f = self._filter
        views = self._views
        if views is None or left._filter.x is not views[0] or right._filter.x is not views[1]:
            f.x = np.concatenate((left._filter.x, right._filter.x), axis=1)  # stepped alone
        tracked = None
        if leg_left.movement is None and leg_right.movement is None:
            tracked = self._tracker.step(f.x, (leg_left.goal, leg_right.goal), dt)
        if tracked is None:
            goal = np.concatenate((leg_left.goal, leg_right.goal))
            self._step_general(goal, leg_left, leg_right, dt)
        else:
            f.x = tracked
        x = f.x
        self._views = left._filter.x, right._filter.x = x[:, :20], x[:, 20:]
        if self._offsets:  # in place, on the shared state
            left._couple_offsets()
            right._couple_offsets()
        for hand, rows in zip(self._hands, before, strict=True):
            hand._still = rows is not None and came_to_rest(rows, hand._filter.x.tolist())
            hand._t += dt
        return events_left, events_right

    def _step_general(self, goal: Array, leg_left: Leg, leg_right: Leg, dt: float) -> None:
        """Each hand's command, then the filter, limits and coupling once on both."""
        left, right = self._hands
        f = self._filter
        x = f.x
        ep = (goal - x[0]) - self._lead * x[1]
        if leg_left.movement is None and leg_right.movement is None:
            qd = self._gain * ep
        else:
            qd = np.concatenate(
                (left._velocity(leg_left, ep[:20]), right._velocity(leg_right, ep[20:]))
            )
        np.maximum(qd, -self._top, out=qd)
        np.minimum(qd, self._top, out=qd)
        f.step(qd, dt)
        f.clamp(self._lower, self._upper)
        f.x = f.x.dot(self._couple)
