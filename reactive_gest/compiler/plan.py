"""What the compiler plans from the expected timeline, in passes: places on the other arm
where that arm will be (`other_arm.py`), and the offsets that keep the hand out of the body
where it settles (`clearance.py`).

Both depend on when each target is expected, which depends on where the targets are: the
compiler builds the tracks with the last plan, estimates, plans again, and stops when the
plan no longer changes (after `MAX_PASSES` at most; the first pass has no plan).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from ..score.model import Estimate, Vec3
from .assemble import Node
from .clearance import HandPlan, clearances
from .defaults import TargetDefaults
from .estimate import timeline
from .models import Geometry, TimingModel
from .other_arm import other_arm_postures
from .targets import ItemKey, TargetKey, TrackBuilder

MAX_PASSES = 4


@dataclass(frozen=True)
class Plan:
    """The other arm's posture per movement aimed at it; the offset per settled target."""

    other_arm: dict[ItemKey, tuple[float, ...]] = field(default_factory=dict)
    clear: dict[TargetKey, Vec3] = field(default_factory=dict)

    def builder(self, geometry: Geometry, defaults: TargetDefaults) -> TrackBuilder:
        """A track builder that applies this plan."""
        return TrackBuilder(geometry, defaults, self.other_arm, self.clear)


def make_plan(
    nodes: Mapping[str, Node],
    times: Mapping[str, Estimate],
    tracks: TrackBuilder,
    timing: TimingModel,
    geometry: Geometry,
    known: dict[HandPlan, Vec3] | None = None,
) -> Plan:
    """The plan from one pass's tracks and times (`known`: what earlier passes found)."""
    runs = timeline(nodes, times, timing, geometry)
    return Plan(
        other_arm_postures(nodes, runs, tracks, timing, geometry),
        clearances(nodes, runs, tracks, timing, geometry, known),
    )
