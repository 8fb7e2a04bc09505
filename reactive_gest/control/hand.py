"""The finger SMS: configuration targets under direct control.

The paper's five finger chains of a hand, as one vector of 20 angles (finger-major:
thumb, index, middle, ring, little; 4 joints each). There is no Jacobian (section 5.2:
"a direct control"): the error is in joint space. Each finger is its own loop with its
own bell movement, planned from its own largest angle change, so a finger that barely
moves does so slowly and all of them arrive together only if their changes match. The
coupling theta3 = 2/3 theta2 is held at every step: the mimic joints are not driven but
set from their source joint.

`HandSms` is one hand's loop: its targets, its fingers' movements and its command.
`Hands` steps one or more of them as one (3, 20 k) filter state: the filter, the bound
on the command, the limits and the coupling run once on all of them (numpy's per-call
cost is most of a step's time at this size), each hand's state a view of the shared one.

A configuration target is reached when every angle is within `accuracy` of its goal.
"""

from __future__ import annotations

import itertools
import operator
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .bell import Bell, Movement
from .chain import HandChain
from .errors import ControlError
from .filter import Filter, JointLimits
from .params import HandParams
from .sequence import Blends, Leg, Sequencer
from .settle import came_to_rest
from .targets import ConfigurationTarget, SmsEvent

Array = npt.NDArray[np.float64]
FINGERS = 5
JOINTS = 20


class HandSms:
    """The loop of one hand's 20 finger angles; stepped by a `Hands`."""

    def __init__(
        self, chain: HandChain, params: HandParams | None = None, q0: Array | None = None
    ) -> None:
        self.chain = chain
        self.params = params or HandParams()
        q = np.array(chain.rest if q0 is None else q0, dtype=np.float64)
        if q.shape != (JOINTS,) or not np.all(np.isfinite(q)):
            raise ControlError(f"hand start angles must be 20 finite numbers, got {q}")
        q = np.clip(q, chain.lower, chain.upper)
        chain.couple(q)
        #: the filter state [q; v; a] (3, 20): a view of its `Hands`' shared state
        self.x: Array = np.zeros((3, JOINTS))
        self.x[0] = q
        driven = np.ones(JOINTS, dtype=bool)
        for m in chain.mimic:
            driven[m.joint] = False
        #: the limits a step holds: the mimic joints' are infinite (their state is set
        #: from their source's after the step, whatever a clamp did to it)
        self.free_lower: list[float] = np.where(driven, chain.lower, -np.inf).tolist()
        self.free_upper: list[float] = np.where(driven, chain.upper, np.inf).tolist()
        self._dst = np.array([m.joint for m in chain.mimic], dtype=np.intp)
        self._off = np.array([m.offset for m in chain.mimic], dtype=np.float64)
        self.has_offsets = bool(np.any(self._off != 0.0))
        #: the coupling as one product x @ P: identity on the driven joints, a mimic
        #: joint's column picks its source times the multiplier (exact: the other terms
        #: are zeros); the offsets are added after it
        self.coupling = np.eye(JOINTS)
        for m in chain.mimic:
            self.coupling[:, m.joint] = 0.0
            self.coupling[m.source, m.joint] = m.multiplier
        self._bell = Bell(self.params.loop.bell)
        self.sequencer = Sequencer(self._bell, self.params.loop.sequence)
        self._serial = -1
        self._fingers: list[Movement] = []
        self.sequencer.load(np.zeros((0, JOINTS)), [], [], False, q, self._dist, 0.0)
        self.still = False

    @property
    def q(self) -> Array:
        """The 20 finger angles (rad), a copy."""
        out: Array = self.x[0].copy()
        return out

    @property
    def idle(self) -> bool:
        return self.sequencer.done

    @property
    def settled(self) -> bool:
        """Idle, and the last step ended at rest (`settle`): further steps would move
        it by next to nothing, until new targets come."""
        return self.still and self.sequencer.done

    def set_targets(
        self, targets: Sequence[ConfigurationTarget], coarticulated: bool, t: float
    ) -> None:
        """Take a new sequence of hand configurations at time t, from the current angles."""
        goals = []
        for k, target in enumerate(targets):
            if not isinstance(target, ConfigurationTarget):
                kind = type(target).__name__
                raise ControlError(f"hand target {k} is a {kind}, not a configuration")
            g = np.array(target.angles, dtype=np.float64)
            g = np.clip(g, self.chain.lower, self.chain.upper)
            self.chain.couple(g)
            goals.append(g)
        self.sequencer.load(
            np.array(goals).reshape(-1, JOINTS),
            [target.accuracy for target in targets],
            [target.window for target in targets],
            coarticulated,
            self.x[0],
            self._dist,
            t,
        )
        self.still = False

    def update(self, t: float) -> list[SmsEvent]:
        """The events of the state at time t (the sequence moves on)."""
        return self.sequencer.update(t, self._dist)

    def command(self, leg: Leg, ep: Array) -> Array:
        """The joint-velocity command (20) for the predicted error `ep` (goal - q - lead v):
        each finger's bell on its largest error, or tracking the coarticulated blend."""
        if leg.movement is None:
            out: Array = self.params.loop.track_gain * ep
            return out
        if leg.serial != self._serial:
            change = np.abs(leg.goal - self.x[0]).reshape(FINGERS, 4).max(axis=1)
            self._fingers = [self._bell.plan(float(c), leg.movement.accuracy) for c in change]
            self._serial = leg.serial
        per = ep.reshape(FINGERS, 4)
        speed = self._bell.speed
        scale = [
            speed(m, d) / d if d > 1e-12 else 0.0
            for m, d in zip(self._fingers, _row_max(np.abs(per)), strict=True)
        ]
        bell: Array = (per * np.array(scale)[:, None]).reshape(JOINTS)
        return bell

    def add_offsets(self) -> None:
        """The mimic joints' offsets, in place on the state (after the coupling product)."""
        self.x[0, self._dst] += self._off

    def _dist(self, goal: list[float]) -> float:
        q: list[float] = self.x[0].tolist()
        far: float = max(map(abs, map(operator.sub, goal, q)))
        return far


def _row_max(a: Array) -> list[float]:
    """Each row's largest value: the ufunc's own reduction, without the Python wrapper
    of ``ndarray.max`` (a third of the cost at this size)."""
    out: list[float] = np.maximum.reduce(a, axis=1).tolist()
    return out


class Hands:
    """One or more `HandSms` stepped as one filter state (3, 20 k)."""

    def __init__(self, hands: Sequence[HandSms]) -> None:
        if not hands:
            raise ControlError("a group of hands needs at least one hand")
        loop = hands[0].params.loop
        if any(h.params.loop != loop for h in hands):
            raise ControlError("hands stepped together need the same loop parameters")
        self.hands = tuple(hands)
        self._top, self._lead, self._gain = loop.max_speed, loop.lead, loop.track_gain
        self._filter = Filter(loop.omega)
        self._x: Array = np.concatenate([h.x for h in hands], axis=1)
        self._limits = JointLimits(
            np.concatenate([h.chain.lower for h in hands]),
            np.concatenate([h.chain.upper for h in hands]),
        )
        n = JOINTS * len(hands)
        self._coupling = np.zeros((n, n))
        for k, h in enumerate(hands):
            self._coupling[JOINTS * k : JOINTS * (k + 1), JOINTS * k : JOINTS * (k + 1)] = (
                h.coupling
            )
        self._offsets = any(h.has_offsets for h in hands)
        self._columns = [slice(JOINTS * k, JOINTS * (k + 1)) for k in range(len(hands))]
        self._tracker = TrackStep(
            self._filter, loop.lead, loop.track_gain, loop.max_speed, self._coupling,
            JointLimits(
                np.array([v for h in hands for v in h.free_lower]),
                np.array([v for h in hands for v in h.free_upper]),
            ),
            [JOINTS] * len(hands),
        )  # fmt: skip
        self._blends = Blends(
            [h.sequencer for h in hands], self._tracker.goal_row, self._tracker.goal_parts
        )
        self._share()

    def step(self, t: float, dt: float) -> list[list[SmsEvent]]:
        """Advance every hand from t to t + dt; each hand's events, in order."""
        hands = self.hands
        before, events = [], []
        for hand in hands:  # loops, not comprehensions: this runs every step
            before.append(hand.x.tolist() if hand.sequencer.done else None)
            events.append(hand.update(t))
        legs = self._blends.legs(t)
        tracking, goals = True, []
        for leg in legs:
            tracking = tracking and leg.movement is None
            goals.append(leg.goal)
        tracked = self._tracker.step(self._x, goals, dt) if tracking else None
        self._x = self._general_step(legs, tracking, dt) if tracked is None else tracked
        self._share()
        for hand, rows in zip(hands, before, strict=True):
            if self._offsets:
                hand.add_offsets()
            hand.still = rows is not None and came_to_rest(rows, hand.x.tolist())
        return events

    def _share(self) -> None:
        """Each hand's state, a view of the shared one."""
        x = self._x
        for hand, columns in zip(self.hands, self._columns, strict=True):
            hand.x = x[:, columns]

    def _general_step(self, legs: Sequence[Leg], tracking: bool, dt: float) -> Array:
        """Each hand's command (`tracking`: every leg tracks its blend), then the filter,
        limits and coupling once on all."""
        x = self._x
        goal = legs[0].goal if len(legs) == 1 else np.concatenate([leg.goal for leg in legs])
        ep = (goal - x[0]) - self._lead * x[1]
        if tracking:
            qd = self._gain * ep
        else:
            qd = np.concatenate(
                [
                    h.command(leg, ep[JOINTS * k : JOINTS * (k + 1)])
                    for k, (h, leg) in enumerate(zip(self.hands, legs, strict=True))
                ]
            )
        # the mimic joints' commands do not matter: each joint's filter is its own, and
        # the coupling overwrites the mimic joints' whole state after the step
        np.maximum(qd, -self._top, out=qd)
        np.minimum(qd, self._top, out=qd)
        x = self._filter.step_array(x, qd, dt)
        self._limits.clamp(x)
        out: Array = x.dot(self._coupling)
        return out


class TrackStep:
    """The step towards a tracked goal in two small products: `Hands`' usual step.

    The tracking command u = gain ((goal - q) - lead v) and L's update x' = M x + b u are
    linear in each joint's state and goal with the same coefficients for every joint, so
    the next state and u are y = K [q; v; a; goal], K = [[M + b c, g b]; [c, g]] (4 x 4,
    c = (-g, -g lead, 0)) acting on (4, n) columns; the coupling is then the product by P
    (n, n). It only holds while neither the bound on the command nor a joint limit acts:
    `step` then gives None and the caller takes the general step (command, filter, clamp,
    coupling), whose result it is.
    """

    __slots__ = (
        "_dt", "_filter", "_gain", "_k", "_lead", "_limits", "_p", "_top", "_z", "goal_parts",
        "goal_row",
    )  # fmt: skip

    def __init__(
        self,
        filter_: Filter,
        lead: float,
        gain: float,
        top: float,
        couple: Array,
        limits: JointLimits,
        parts: Sequence[int],
    ) -> None:
        """`couple`: the (n, n) coupling P; `limits`: the joints' bounds, the mimic joints'
        infinite (their state is set from their source's, never clamped); `parts`: the
        sizes of the consecutive parts of the goal."""
        self._filter, self._lead, self._gain, self._top = filter_, lead, gain, top
        self._p = couple
        self._limits = limits
        self._dt = -1.0
        self._k: Array = np.zeros((4, 4))
        n = couple.shape[0]
        self._z: Array = np.zeros((4, n))  # [x; goal], filled at each step
        bounds = np.cumsum([0, *parts]).tolist()
        if bounds[-1] != n:
            raise ControlError(f"a tracking step's goal parts must sum to {n} joints")
        #: the goal row of the product's input, and views of it, one per part: a goal
        #: computed into its part is not copied
        self.goal_row: Array = self._z[3]
        self.goal_parts: tuple[Array, ...] = tuple(
            self.goal_row[a:b] for a, b in itertools.pairwise(bounds)
        )

    def _for(self, dt: float) -> None:
        m, b = self._filter.update(dt)
        g = self._gain
        command = np.array(((-g, -g * self._lead, 0.0, g),))
        state = np.hstack((m, np.zeros((3, 1)))) + b @ command
        self._k = np.vstack((state, command))
        self._dt = dt

    def step(self, x: Array, goals: Sequence[Array], dt: float) -> Array | None:
        """The coupled next state (3, n) from state x (3, n) pulled to the goal (n) whose
        consecutive parts are `goals` (a part that is its `goal_parts` view is already in
        place), or None if the command's bound or a joint limit would act."""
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
        if not self._limits.inside(y[0].tolist()):
            return None
        out: Array = y[:3].dot(self._p)
        return out
