"""The hand kept out of the body where it settles (issue: fingertips 5-6 cm inside the head
at the forehead, the fist in the chest, fingers into the torso by the chest).

A place is a target for the palm centre, but the fingers reach beyond it: at the forehead,
with the fingers pointing back, they go into the skull. For every target the hand settles
on, the compiler predicts the hand there (the arm's joint goal for it, the hand turned as
the wrist's latest target begun before then asks, shaped as the hand's latest
configuration asks). Where no point of it is inside the torso or the head, the target is
left as the QSL gives it. Where one is, at a place at the body, the hand's leading part
(the one furthest towards the skin along the approach) is brought onto the place and the
target then moves back along the approach until the hand only touches; of that and the
place only moved back, the one the arm reaches with the hand nearest the place is kept.
A contact is then made by the part of the hand nearest the body, as a signer's is: the
fingertips or the knuckles where they point at the place. A place of the sign space is
only moved out (along the deepest point's way out); a place on the other arm is left
where the plan has that arm (which keeps its own hand out of the body).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import partial

import numpy as np

from ..score.model import ConfigurationTarget, OrientationTarget, Side, Vec3
from .assemble import Node
from .estimate import TimedTarget, latest
from .models import Geometry, HandInBody, TimingModel
from .targets import BodyPlace, Settled, TargetKey, TrackBuilder

#: How far outside the body the deepest point is put (m): touching, not inside.
MARGIN = 0.002
#: Moves of one target at most (the arm's posture changes a little with each).
_STEPS = 4
#: How far back along its approach a place at the body may move (m), and to what the
#: least move is found.
_REACH_BACK = 0.2
#: The least share of an approach that points out of the body for the hand to be moved
#: back along it (else it moves along the deepest point's way out).
_ALONG_OUT = 0.3
_RESOLUTION = 0.001  # 0.2 m halved 8 times: under a millimetre
#: Offsets are kept to a tenth of a millimetre, so that passes agree.
_DIGITS = 4
#: How far from the skin a near place leaves the hand's leading part (m): a palm's
#: thickness, as `avatar/space.py` leaves the palm.
NEAR_GAP = 0.028
HandAt = Callable[[np.ndarray], HandInBody]


#: A settled target's hand as the plan has it: the target, and the hand's turn, its
#: frame and its shape there.
HandPlan = tuple[Side, Settled, tuple[Vec3, Vec3] | None, str, tuple[float, ...]]


def clearances(
    nodes: Mapping[str, Node],
    runs: list[TimedTarget],
    tracks: TrackBuilder,
    timing: TimingModel,
    geometry: Geometry,
    known: dict[HandPlan, Vec3] | None = None,
) -> dict[TargetKey, Vec3]:
    """The offset of every settled target whose hand would be inside the body, or whose
    contact would be made by a part other than the palm; `known` keeps them between
    the passes of one compile (most targets and their hands do not change)."""
    memo = {} if known is None else known
    out: dict[TargetKey, Vec3] = {}
    ends = {(r.key, r.index): r.end for r in reversed(runs)}  # each target's first run
    for (key, index), settled in tracks.settled.items():
        end = ends.get((key, index))
        if end is None:
            continue
        side: Side = nodes[key].arm
        turn = latest(runs, f"{side}-wrist", end)
        shape = latest(runs, f"{side}-hand", end)
        orientation, frame = None, "absolute"
        if turn is not None and isinstance(turn.target, OrientationTarget):
            orientation, frame = (turn.target.palm, turn.target.metacarpus), turn.target.frame
        hand = geometry.rest_hand()
        if shape is not None and isinstance(shape.target, ConfigurationTarget):
            hand = shape.target.angles
        plan: HandPlan = (side, settled, orientation, frame, hand)
        if plan not in memo:
            memo[plan] = _offset(plan, timing, geometry)
        if any(memo[plan]):
            out[(key, index)] = memo[plan]
    return out


def _offset(plan: HandPlan, timing: TimingModel, geometry: Geometry) -> Vec3:
    """The move of one settled target that keeps its hand out of the body (zero when
    nothing needs moving)."""
    side, settled, orientation, frame, hand = plan
    at = partial(_hand_at, timing, geometry, side, orientation, frame, hand)
    start = np.asarray(settled.position, dtype=np.float64)
    place = settled.body
    if place is not None and place.on_other_arm:
        return (0.0, 0.0, 0.0)  # the other arm keeps its own hand out of the body
    if geometry.far_from_body(side, settled.position):
        return (0.0, 0.0, 0.0)  # no finger reaches the body from there
    if np.max(at(start).depth) + MARGIN <= 1e-4:
        return (0.0, 0.0, 0.0)  # the hand is out of the body where the QSL puts it
    if place is None:
        goal = _clear(start, None, at)
    else:  # the leading part onto the place, or the palm's place moved out: whichever
        # the arm reaches and leaves the hand nearest the place
        tries = [
            _clear(_onto(start, place, at), place, at),
            _clear(start, place, at),
        ]
        goal = min(tries, key=lambda g: _miss(g, place, at, settled.accuracy))
    offset = np.round(goal - start, _DIGITS) + 0.0
    return (float(offset[0]), float(offset[1]), float(offset[2]))


def _clear(goal: np.ndarray, place: BodyPlace | None, at: HandAt) -> np.ndarray:
    """The palm target moved out until no point of the hand is inside the body: the
    least way back along the approach of a place at the body (so the hand stays over
    it), else, or where that does not free it within `_REACH_BACK`, along the deepest
    point's own way out."""
    if place is not None:
        along = np.asarray(place.approach)

        def inside(s: float) -> bool:
            return bool(np.max(at(goal + along * s).depth) + MARGIN > 1e-4)

        found = at(goal)
        k = int(np.argmax(found.depth))
        if found.depth[k] + MARGIN <= 1e-4:
            return goal
        # back along the approach where it leads out of the body (not along its skin:
        # `point(near, chest, up)` comes from above, on the chest's own plane)
        if float(along @ found.way_out[k]) > _ALONG_OUT and not inside(_REACH_BACK):
            low, high = 0.0, _REACH_BACK
            while high - low > _RESOLUTION:
                mid = (low + high) / 2.0
                low, high = (mid, high) if inside(mid) else (low, mid)
            return np.asarray(goal + along * high)
    for _ in range(_STEPS):
        found = at(goal)
        k = int(np.argmax(found.depth))
        if found.depth[k] + MARGIN <= 1e-4:
            break
        goal = goal + found.way_out[k] * (found.depth[k] + MARGIN)
    return goal


def _miss(goal: np.ndarray, place: BodyPlace, at: HandAt, accuracy: float) -> tuple[bool, float]:
    """How a palm target does for a place at the body: whether the arm misses it (its
    joint goal leaves the palm outside the accuracy sphere), then how far the hand's
    nearest part is from the place (lower is better)."""
    found = at(goal)
    missed = bool(np.linalg.norm(found.palm - goal) > accuracy)
    gap = float(np.min(np.linalg.norm(found.points - np.asarray(place.surface), axis=1)))
    return missed, gap


def _hand_at(
    timing: TimingModel,
    geometry: Geometry,
    side: Side,
    orientation: tuple[Vec3, Vec3] | None,
    frame: str,
    hand: tuple[float, ...],
    goal: np.ndarray,
) -> HandInBody:
    """The hand against the body with the arm on its joint goal for `goal`."""
    g = (float(goal[0]), float(goal[1]), float(goal[2]))
    return geometry.hand_in_body(side, timing.goal_posture(side, g, orientation, frame), hand)


def _onto(goal: np.ndarray, place: BodyPlace, at: HandAt) -> np.ndarray:
    """The palm target that brings the hand's leading part (the one furthest along the
    approach, towards the skin) onto the place: the palm's surface where the palm faces
    it, a fingertip or a knuckle where the hand points at it; `near` leaves a palm's
    thickness more."""
    skin = np.asarray(place.surface)
    along = np.asarray(place.approach)
    for _ in range(_STEPS):
        points = at(goal).points
        lead = points[int(np.argmin((points - skin) @ along))]
        target = skin + along * (0.0 if place.proximity == "contact" else NEAR_GAP)
        step = target - lead
        goal = goal + step
        if float(np.linalg.norm(step)) < 1e-4:
            break
    return goal
