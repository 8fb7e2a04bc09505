"""What the compiler needs from the avatar and from the motion model, as Protocols.

The compiler turns QSL words into numbers (`Geometry`) and estimates how long the SMS
take to reach them (`TimingModel`); the real implementations wrap the avatar model and
the calibrated Fitts fit of the control loops (see `defaults.py`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

from ..qsl import ast
from ..score.model import Side, Vec3


@dataclass(frozen=True)
class Located:
    """A QSL location as a hand target: where, whether the arm reaches it, and the
    reachable point nearest to it (equal to `position` when reachable)."""

    position: Vec3
    reachable: bool
    nearest: Vec3
    label: str


class Geometry(Protocol):
    """QSL words to numbers, for one avatar."""

    def locate(
        self,
        location: ast.Location,
        side: Side,
        here: Vec3 | None = None,
        other_arm: Sequence[float] | None = None,
    ) -> Located:
        """Where `location` is for arm `side`; a relative one (`point(here, ...)`) is a
        step from `here`, where the hand is when its movement starts; one on the other
        arm (`on_other_arm`) is found with that arm in posture `other_arm` (its 7 angles;
        at rest by default)."""
        ...

    def on_other_arm(self, location: ast.Location) -> bool:
        """Whether `location` lies on the other arm (its hand, wrist, forearm, ...)."""
        ...

    def hand(self, configuration: ast.Configuration, side: Side) -> tuple[float, ...]: ...

    def orient(self, orientation: ast.Orientation) -> tuple[Vec3, Vec3]: ...

    def rest_hand_position(self, side: Side) -> Vec3: ...

    def rest_hand(self) -> tuple[float, ...]: ...

    def rest_orientation(self, side: Side) -> tuple[Vec3, Vec3]: ...


class TimingModel(Protocol):
    """Durations (s) of the SMS's movements, as fitted on the SMS themselves."""

    def movement_time(self, side: Side, start: Vec3, goal: Vec3, accuracy: float) -> float:
        """A discrete movement of the palm of arm `side` from `start` into the sphere of
        radius `accuracy` around `goal`."""
        ...

    def goal_posture(
        self, side: Side, goal: Vec3, orientation: tuple[Vec3, Vec3] | None = None
    ) -> tuple[float, ...]:
        """The 7 arm angles a discrete movement of the palm of arm `side` to `goal` ends
        on, the hand turned to `orientation` (palm, metacarpus) if given."""
        ...

    def via_time(self, distance: float, accuracy: float) -> float: ...

    def orientation_time(self, angle: float, accuracy: float) -> float: ...

    def configuration_time(self, max_angle_change: float, accuracy: float) -> float: ...
