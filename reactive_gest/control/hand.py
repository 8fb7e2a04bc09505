"""The finger SMS of one hand: configuration targets under direct control.

The paper's five finger chains, stepped together as one array of 20 angles (finger-major:
thumb, index, middle, ring, little; 4 joints each). There is no Jacobian (section 5.2:
"a direct control"): the error is in joint space. Each finger is its own loop with its
own bell movement, planned from its own largest angle change, so a finger that barely
moves does so slowly and all of them arrive together only if their changes match. The
coupling theta3 = 2/3 theta2 is held at every step: the mimic joints are not driven but
set from their source joint.

A configuration target is reached when every angle is within `accuracy` of its goal.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .bell import Bell, Movement
from .chain import HandChain
from .errors import ControlError
from .filter import JointFilter
from .params import HandParams
from .sequence import Sequencer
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
        self._bell = Bell(self._p.loop.bell)
        self._seq = Sequencer(self._bell, self._p.loop.sequence)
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
        events = self._seq.update(self._t, self._dist)
        leg = self._seq.leg(self._t)
        loop = self._p.loop
        f = self._filter
        ep = (leg.goal - f.q) - loop.lead * f.v
        if leg.movement is None:
            qd = loop.track_gain * ep
        else:
            if leg.serial != self._serial:
                self._plan(leg.goal, leg.movement.accuracy, leg.serial)
            qd = self._bell_command(ep)
        # the mimic joints' commands do not matter: each joint's filter is its own, and
        # `_couple` overwrites the mimic joints' whole state after the step
        np.maximum(qd, -loop.max_speed, out=qd)
        np.minimum(qd, loop.max_speed, out=qd)
        f.step(qd, dt)
        f.clamp(self._chain.lower, self._chain.upper)
        self._couple()
        self._still = before is not None and came_to_rest(before, self._filter.x.tolist())
        self._t += dt
        return events

    # -- internals ------------------------------------------------------------------
    def _plan(self, goal: Array, accuracy: float, serial: int) -> None:
        change = np.abs(goal - self._filter.q).reshape(FINGERS, 4).max(axis=1)
        self._fingers = [self._bell.plan(float(c), accuracy) for c in change]
        self._serial = serial

    def _bell_command(self, ep: Array) -> Array:
        per = ep.reshape(FINGERS, 4)
        speed = self._bell.speed
        scale = [
            speed(m, d) / d if d > 1e-12 else 0.0
            for m, d in zip(self._fingers, np.abs(per).max(axis=1).tolist(), strict=True)
        ]
        out: Array = (per * np.array(scale)[:, None]).reshape(20)
        return out

    def _couple(self) -> None:
        x = self._filter.x
        x = self._filter.x = x @ self._couple_matrix
        if self._has_off:
            x[0, self._dst] += self._off

    def _dist(self, goal: Array) -> float:
        return float(np.abs(goal - self._filter.q).max())
