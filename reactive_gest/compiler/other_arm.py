"""Places on the other arm, found where that arm will be (issue: a hand aimed at the other
hand missed it by 20-35 cm when the other arm was taken at rest).

A movement to the other hand, wrist, forearm, elbow or upper arm is aimed at that arm's
posture when the movement is expected to end: the posture that the other arm's latest
position target begun before then ends on (the arm loop's own joint goal, the same
whatever came before), its hand turned as its latest orientation target begun before
then asks. The expected times come from the estimate, which itself depends on where the
places are, so the compiler plans in passes until the postures stop changing (a few at
most: two hands that aim at each other are settled after the second).
"""

from __future__ import annotations

from collections.abc import Mapping

from ..score.model import OrientationTarget, Side, SpatialTarget, Vec3
from .assemble import Node
from .estimate import TimedTarget, latest
from .models import Geometry, TimingModel
from .targets import ItemKey, TrackBuilder


def other_arm_postures(
    nodes: Mapping[str, Node],
    runs: list[TimedTarget],
    tracks: TrackBuilder,
    timing: TimingModel,
    geometry: Geometry,
) -> dict[ItemKey, tuple[float, ...]]:
    """For each movement aimed at the other arm, that arm's 7 angles when it ends (none
    when the other arm is then still at rest), to a ten-thousandth of a radian."""
    out: dict[ItemKey, tuple[float, ...]] = {}
    for key, item in sorted(tracks.on_other_arm):
        node = nodes[key]
        mine = [i for i, of in enumerate(tracks.items[key]) if of == item]
        end = next((r.end for r in runs if r.key == key and r.index == mine[-1]), None)
        if end is None:
            continue
        other: Side = "left" if node.arm == "right" else "right"
        place = latest(runs, f"{other}-arm", end)
        turn = latest(runs, f"{other}-wrist", end)
        if place is None and turn is None:
            continue
        goal: Vec3 = geometry.rest_hand_position(other)
        if place is not None and isinstance(place.target, SpatialTarget):
            goal = place.target.position
        orientation, frame = None, "absolute"
        if turn is not None and isinstance(turn.target, OrientationTarget):
            orientation, frame = (turn.target.palm, turn.target.metacarpus), turn.target.frame
        posture = timing.goal_posture(other, goal, orientation, frame)
        out[(key, item)] = tuple(round(a, 4) + 0.0 for a in posture)
    return out
