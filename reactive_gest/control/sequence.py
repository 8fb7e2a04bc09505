"""Taking a sequence of targets in order: which goal the loop pulls to, and the events.

Shared by every SMS; the chain supplies goals as vectors (a position, a joint vector or
a pair of directions) and the distance from its state to any goal (given the goal as
plain floats: the chains' own checks work on floats).

Without coarticulation each target is one bell-shaped movement (see `bell`), planned from
wherever the chain is when the target is taken; the next one is taken when the chain
enters this one's accuracy sphere. With coarticulation (eq. 2) each target j gets a time
t_j (the start point at t = 0, then one time scale per segment) and the loop pulls
towards sum_j lambda_j(t) a_j / sum_j lambda_j(t) over the previous, current and next
targets, lambda_j = exp(-((t - t_j) / tau_j)^2): the path flows through the via points.

A target that cannot be entered (out of reach, blocked by the joint limits) is reported
`unreachable` once the distance has stopped shrinking for `stall_time` after the planned
time, or at the latest after `timeout_factor` planned times; the sequence then moves on.
"""

from __future__ import annotations

import bisect
import dataclasses
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .bell import Bell, Movement
from .errors import ControlError
from .targets import MAX_TARGETS, SmsEvent

Array = npt.NDArray[np.float64]
Distance = Callable[[list[float]], float]
#: Neighbours on each side summed in the coarticulated blend.
_REACH = 4


@dataclass(frozen=True)
class SequenceParams:
    """How targets are taken and given up (seconds, dimensionless ratios).

    `window_floor`: a coarticulation window is widened to at least this fraction of the
    time between its target and the neighbours, below which the blend would jump from
    target to target and the hand stop at each; `default_window` (s) for targets of a
    coarticulated sequence given with window 0; `segment_factor` scales each segment's
    time scale in a coarticulated sequence.
    """

    stall_time: float = 0.3
    stall_fraction: float = 0.02
    timeout_factor: float = 3.0
    window_floor: float = 0.75
    default_window: float = 0.12
    segment_factor: float = 0.8

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (math.isfinite(value) and value > 0.0):
                raise ControlError(f"sequence parameter {name} must be finite and > 0, got {value}")


class Leg:
    """What the loop pulls to now: a goal vector and how (a bell movement or tracking).

    A plain slotted class: one is made per step and chain, a frozen dataclass costs more."""

    __slots__ = ("goal", "index", "movement", "serial")

    def __init__(self, goal: Array, index: int, movement: Movement | None, serial: int) -> None:
        self.goal = goal
        self.index = index
        self.movement = movement  # None: track the coarticulated blend
        self.serial = serial


class Sequencer:
    """Target bookkeeping for one SMS (no kinematics here)."""

    def __init__(self, bell: Bell, params: SequenceParams) -> None:
        self._bell = bell
        self._p = params
        self._goals: Array = np.zeros((0, 1))
        self._rows: list[Array] = []
        self._floats: list[list[float]] = []  # the goals as floats, for the distances
        self._acc: list[float] = []
        self._times: list[float] = []
        self._windows: list[float] = []
        self._co = False
        self._index = 0
        #: every target taken (`index` == the number of targets): an attribute kept by
        #: `_begin`, which runs whenever the index moves, as the loops read it every step
        self.done = True
        self._t0 = 0.0
        self._start: Array = np.zeros(1)
        self._serial = 0
        self._leg_start = 0.0
        self._movement: Movement | None = None
        self._best = math.inf
        self._t_best = 0.0
        self._hold: Array = np.zeros(1)
        self._hold_floats: list[float] = [0.0]
        self._offset: Array = np.zeros(1)
        self._offset_floats: list[float] = [0.0]
        #: the distance a movement is planned over, if not the distance to the goal
        self.plan_distance: Distance | None = None
        #: how fast the chain already moves towards a goal (units of the goal per second)
        self.plan_speed: Distance | None = None
        self._points: Array = np.zeros((1, 1))
        self._point_floats: list[list[float]] = []
        self._ptimes: Array = np.zeros(1)
        self._pwin: Array = np.ones(1)
        self._pairs: list[tuple[float, float]] = []  # (t_j, tau_j) of the table's rows
        self._half: list[float] = []  # when each via point is passed: halfway to the next
        self._near_k = -1  # the rows the blend sums, for the current time: [lo, hi)
        self._near_pairs: list[tuple[float, float]] = []
        self._near_points: Array = np.zeros((0, 1))
        self._near_floats: list[list[float]] = []
        self._fade_until = 0.0  # past this time of the sequence the start offset is gone
        # the current target's numbers `update` reads at every step (set by `_begin`)
        self._goal_now: list[float] = []
        self._acc_now = 0.0
        self._pass_after = math.inf
        self._margin = 0.0
        self._stall_from = 0.0
        self._planned = 0.0
        self._give_up = 0.0

    @property
    def index(self) -> int:
        """The target being taken (== number of targets once all are done)."""
        return self._index

    def load(
        self,
        goals: Array,
        accuracies: list[float],
        windows: list[float],
        coarticulated: bool,
        start: Array,
        distance: Distance,
        t: float,
    ) -> None:
        """Take a new sequence from the chain's state `start` at time `t`."""
        if len(accuracies) > MAX_TARGETS:
            n = len(accuracies)
            raise ControlError(f"a sequence holds at most {MAX_TARGETS} targets, got {n}")
        self._goals = np.asarray(goals, dtype=np.float64).reshape(len(accuracies), len(start))
        self._rows = list(self._goals)  # a list's item is cheaper to take than an array's row
        self._floats = self._goals.tolist()
        self._acc = list(accuracies)
        self._co = coarticulated and len(accuracies) > 0
        self._index = 0
        self._t0 = t
        self._start = np.array(start, dtype=np.float64)
        self._hold = self._start if not accuracies else self._goals[-1]
        self._hold_floats = self._hold.tolist()
        self._times, self._windows = self._schedule(windows)
        # tables for the blend: the start point (t = 0, the first window) then the targets
        self._points = np.vstack((self._start[None, :], self._goals))
        self._point_floats = self._points.tolist()
        self._ptimes = np.array([0.0, *self._times])
        self._pwin = np.array([self._windows[0] if self._windows else 1.0, *self._windows])
        self._pairs = list(zip(self._ptimes.tolist(), self._pwin.tolist(), strict=True))
        self._half = [0.5 * (a + b) for a, b in zip(self._times, self._times[1:], strict=False)]
        self._near_k = -1
        self._fade_until = 4.56 * self._windows[0] if self._windows else 0.0
        self._offset = self._blend(0.0, 0) - self._start if self._co else self._start * 0.0
        self._offset_floats = self._offset.tolist()
        self._begin(distance, t)

    def _schedule(self, windows: list[float]) -> tuple[list[float], list[float]]:
        """Times t_j: the first segment (from where the chain is) takes its own time scale;
        the segments between targets share their summed time scales evenly (isochrony:
        a figure's via points come at a steady beat, its size sets the speed)."""
        spans, prev = [], self._start
        for goal, acc in zip(self._goals, self._acc, strict=True):
            gap = float(np.linalg.norm(goal - prev))
            spans.append(self._p.segment_factor * self._bell.time_scale(gap, acc))
            prev = goal
        if len(spans) > 1:
            beat = sum(spans[1:]) / (len(spans) - 1)
            spans[1:] = [beat] * (len(spans) - 1)
        times = [float(v) for v in np.cumsum(spans)]
        wins = []
        for j, w in enumerate(windows):
            before = times[j] - (times[j - 1] if j > 0 else 0.0)
            after = times[j + 1] - times[j] if j + 1 < len(times) else before
            base = w if w > 0.0 else self._p.default_window
            wins.append(max(base, self._p.window_floor * max(before, after)))
        return times, wins

    def _begin(self, distance: Distance, t: float) -> None:
        self._serial += 1
        self._leg_start = t
        self._best = math.inf
        self._t_best = t
        self.done = self._index >= len(self._acc)
        if self.done:
            if self._movement is None or not self._acc:
                self._movement = Movement(1.0, 1.0, 1.0)
            else:  # hold: the last target's speed law, now ending at the hold point
                acc = self._acc[-1]
                d = distance(self._hold.tolist())
                self._movement = self._bell.plan(max(d, 2.0 * acc), acc)
            return
        i = self._index
        planned = self.plan_distance or distance
        goal = self._floats[i]
        speed = self.plan_speed(goal) if self.plan_speed is not None else 0.0
        self._movement = self._bell.plan(planned(goal), self._acc[i], speed)
        self._take_checks(i, self._movement.duration)

    def _take_checks(self, i: int, planned: float) -> None:
        """What `update` compares target i's distance and time with, worked out once per
        target rather than at every step (the same numbers)."""
        p = self._p
        self._goal_now = self._floats[i]
        self._acc_now = self._acc[i]
        co = self._co
        self._pass_after = self._half[i] if co and i + 1 < len(self._acc) else math.inf
        self._margin = p.stall_fraction * self._acc[i]
        start = self._leg_start
        self._stall_from = max(start, self._t0 + self._times[i]) if co else start
        self._planned = planned
        self._give_up = p.timeout_factor * planned + p.stall_time

    def leg(self, t: float, out: Array | None = None) -> Leg:
        """The goal the loop pulls to at time t; a coarticulated blend is written into
        `out` when given (a buffer of the caller's next product: no copy into it)."""
        if self._index >= len(self._acc):  # done: hold the last goal, in the same mode
            mode = None if self._co else self._movement
            return Leg(self._hold, self._index, mode, self._serial)
        i = self._index
        if not self._co:
            return Leg(self._rows[i], i, self._movement, self._serial)
        s = t - self._t0
        fade = self._fade(s) if s < self._fade_until else 0.0
        return Leg(self._blend(s, i, fade, out), i, None, self._serial)

    def leg_point(self, t: float) -> tuple[list[float], Movement | None]:
        """`leg`'s goal and movement for a chain whose goals are points (3 floats: the
        arm's palm), summed in plain floats: cheaper than numpy's calls at that size, and
        what the arm's loop works on. The lists are the sequencer's own: do not change
        them."""
        i = self._index
        if i >= len(self._acc):
            return self._hold_floats, None if self._co else self._movement
        if not self._co:
            return self._floats[i], self._movement
        s = t - self._t0
        return self._blend_point(s, i, self._fade(s) if s < self._fade_until else 0.0), None

    def _fade(self, s: float) -> float:
        """The part of the start offset left at time s < `_fade_until` of the sequence: the
        pull starts where the chain is, the blend's offset at s = 0 fading out with the
        start point's own weight, so the target of the loop does not jump (past 4.56
        windows, `_fade_until`, the weight is below 1e-9: the callers take it as 0 there)."""
        fade = math.exp(-((s / self._windows[0]) ** 2))
        return fade if fade > 1e-9 else 0.0

    def _near(self, s: float) -> None:
        """Take the rows of the tables the blend sums at time s (they change once per
        target)."""
        k = bisect.bisect_left(self._times, s) + 1  # rows of the tables: start first
        if k != self._near_k:
            lo = k - _REACH if k > _REACH else 0
            self._near_pairs = self._pairs[lo : k + _REACH]
            self._near_points = self._points[lo : k + _REACH]
            self._near_floats = self._point_floats[lo : k + _REACH]
            self._near_k = k

    def _blend(self, s: float, i: int, fade: float = 0.0, out: Array | None = None) -> Array:
        """Eq. (2)'s weighted sum over the targets whose times are near s, less `fade`
        times the start offset.

        The paper sums over the previous, current and next targets, assuming they are far
        apart; here every target within `_REACH` of s (in its own windows) is summed, which
        is the same for distant targets and keeps the pull continuous when windows
        overlap (a sum over three indices would jump when the current index moves on).
        The weights in plain floats, the sum as one product (numpy's per-call cost rules),
        into `out` if given.
        """
        lam = self._weights(s)
        if lam is None:  # far past the last time: the last target alone
            last: Array = self._goals[min(i, len(self._acc) - 1)]
            return last if fade == 0.0 else last - self._offset * fade
        # the method `dot` costs less than the function
        weights = np.array(lam)
        goal: Array = (
            weights.dot(self._near_points) if out is None else weights.dot(self._near_points, out)
        )
        if fade != 0.0:
            goal -= self._offset * fade
        return goal

    def _weights(self, s: float) -> list[float] | None:
        """The blend's weights at time s over `near_points`, normalised (as floats: a product
        on the array costs more than 8 of them); None if they all but vanish."""
        self._near(s)
        exp = math.exp
        lam = []
        for tj, wj in self._near_pairs:
            x = (s - tj) / wj
            lam.append(exp(-x * x))
        total = sum(lam)
        if total < 1e-12:
            return None
        scale = 1.0 / total
        return [v * scale for v in lam]

    def plain_blend(self, t: float) -> list[float] | None:
        """The weights of `leg`'s goal at time t over the rows of `near_points`, when that
        goal is just their weighted sum (the coarticulated sequence under way, its start
        offset faded out); else None. `blended_leg` then gives the leg for the sum."""
        if self._index >= len(self._acc) or not self._co:
            return None
        s = t - self._t0
        if s < self._fade_until and self._fade(s) != 0.0:
            return None
        return self._weights(s)

    @property
    def near_points(self) -> Array:
        """The goal rows the last blend weighed (the array changes once per target)."""
        return self._near_points

    def blended_leg(self, goal: Array) -> Leg:
        """`leg`'s result for the sum of `plain_blend`, computed by the caller into `goal`."""
        return Leg(goal, self._index, None, self._serial)

    def _blend_point(self, s: float, i: int, fade: float) -> list[float]:
        """`_blend` for 3-float goals, the weights and the sums in one pass."""
        self._near(s)
        exp = math.exp
        total = a0 = a1 = a2 = 0.0
        for (tj, wj), (p0, p1, p2) in zip(self._near_pairs, self._near_floats, strict=True):
            x = (s - tj) / wj
            w = exp(-x * x)
            total += w
            a0, a1, a2 = a0 + w * p0, a1 + w * p1, a2 + w * p2
        if total < 1e-12:
            g0, g1, g2 = self._floats[min(i, len(self._acc) - 1)]
        else:
            g0, g1, g2 = a0 / total, a1 / total, a2 / total
        if fade == 0.0:
            return [g0, g1, g2]
        o0, o1, o2 = self._offset_floats
        return [g0 - o0 * fade, g1 - o1 * fade, g2 - o2 * fade]

    def stretch(self, distance: float) -> None:
        """The chain has been carried further than the movement's start distance (momentum
        of a movement cut short): the movement now starts from there, at the same pace."""
        m = self._movement
        if m is not None and distance > m.distance and not self.done:
            self._movement = dataclasses.replace(m, distance=distance)

    def update(
        self, t: float, distance: Distance, here: npt.ArrayLike | None = None
    ) -> list[SmsEvent]:
        """Check the state at time t against the current target; advance and report.

        `here` is the chain's state as a goal vector: once the last target is found out
        of reach, the chain holds where it got to instead of straining towards it.
        """
        events: list[SmsEvent] = []
        while self._index < len(self._acc):  # not done
            i = self._index
            d = distance(self._goal_now)
            # a coarticulated via point is behind once the next target outweighs it
            if d <= self._acc_now or t - self._t0 > self._pass_after:
                events.append(SmsEvent("reached", i, t, d))
            elif self._stalled(t, d):
                events.append(SmsEvent("unreachable", i, t, d))
                if here is not None and i + 1 == len(self._acc):
                    self._hold = np.array(here, dtype=np.float64)
                    self._hold_floats = self._hold.tolist()
                    self._co = False
            else:
                return events
            self._index += 1
            self._begin(distance, t)
        return events

    def _stalled(self, t: float, d: float) -> bool:
        if d < self._best - self._margin:
            self._best, self._t_best = d, t
        elapsed = t - self._stall_from
        if elapsed < self._planned:
            return False
        return t - self._t_best > self._p.stall_time or elapsed > self._give_up


class Blends:
    """Several sequencers' blends summed in one product into `row`, whose consecutive
    parts `parts` (views of it) are their goals.

    Stacked, each sequencer's near rows in its own columns (zeros in the others'), the
    weighted sums are one product by the joined weights: one array and one `dot` per step
    instead of one of each per sequencer (numpy's per-call cost rules at this size). The
    zeros add nothing but may change the order of the sums: the same goals to rounding.
    Where a goal is not a plain blend (or there is one sequencer), each sequencer's own
    `leg` writes it into its part."""

    def __init__(self, sequencers: Sequence[Sequencer], row: Array, parts: Sequence[Array]):
        self._seqs = tuple(sequencers)
        self._row = row
        self._parts = tuple(parts)
        bounds = [0, *itertools.accumulate(len(part) for part in parts)]
        self._cols = [slice(a, b) for a, b in itertools.pairwise(bounds)]
        self._block: Array = np.zeros((2 * _REACH * len(parts), len(row)))
        self._rows: list[Array | None] = [None] * len(parts)

    def legs(self, t: float) -> list[Leg]:
        """Every sequencer's leg at time t (their `update` already run)."""
        seqs, parts = self._seqs, self._parts
        if len(seqs) > 1:
            pad = 2 * _REACH
            joined: list[float] = []
            for k, seq in enumerate(seqs):
                weights = seq.plain_blend(t)
                if weights is None:
                    break
                self._fill(k, seq.near_points)
                joined += weights
                joined += [0.0] * (pad - len(weights))
            else:
                np.array(joined).dot(self._block, self._row)
                return [seq.blended_leg(part) for seq, part in zip(seqs, parts, strict=True)]
        return [seq.leg(t, part) for seq, part in zip(seqs, parts, strict=True)]

    def _fill(self, k: int, rows: Array) -> None:
        """Sequencer k's near rows into its block (once per target: they change then)."""
        if rows is self._rows[k]:
            return
        pad = 2 * _REACH
        block = self._block[k * pad : (k + 1) * pad]
        block[:] = 0.0
        block[: len(rows), self._cols[k]] = rows
        self._rows[k] = rows
