"""What the compiler needs from the avatar and from the motion model, as Protocols.

The compiler turns QSL words into numbers (`Geometry`) and estimates how long the SMS
take to reach them (`TimingModel`); the real implementations wrap the avatar model and
the calibrated Fitts fit of the control loops (see `defaults.py`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from ..qsl import ast
from ..score.model import Side, Vec3


@dataclass(frozen=True)
class Located:
    """A QSL location as a hand target: where, whether the arm reaches it, and the
    reachable point nearest to it (equal to `position` when reachable); at the body, the
    direction the hand comes from (outwards)."""

    position: Vec3
    reachable: bool
    nearest: Vec3
    label: str
    approach: Vec3 | None = None
    surface: Vec3 | None = None  # the body location itself (where the skin is)


@dataclass(frozen=True)
class HandInBody:
    """A hand against the body: the palm centre (3), the hand's solid points (H, 3; the
    palm's two faces first, then the finger joints and tips: `avatar.body.hand_surface`),
    how deep
    each is inside the torso or the head (H; m, <= 0 outside) and its way out (H, 3)."""

    palm: NDArray[np.float64]
    points: NDArray[np.float64]
    depth: NDArray[np.float64]
    way_out: NDArray[np.float64]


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

    def reaches(self, side: Side, position: Vec3) -> bool:
        """Whether arm `side` can put its palm centre at `position`."""
        ...

    def on_other_arm(self, location: ast.Location) -> bool:
        """Whether `location` lies on the other arm (its hand, wrist, forearm, ...)."""
        ...

    def hand(self, configuration: ast.Configuration, side: Side) -> tuple[float, ...]: ...

    def far_from_body(self, side: Side, palm: Vec3) -> bool:
        """Whether the hand of arm `side`, its palm centre at `palm`, is too far from the
        body for any shape or turn of it to reach inside."""
        ...

    def hand_in_body(self, side: Side, arm: Sequence[float], hand: Sequence[float]) -> HandInBody:
        """The hand of arm `side` in posture `arm` (7 angles), shaped `hand` (20), against
        the body."""
        ...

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
        self,
        side: Side,
        goal: Vec3,
        orientation: tuple[Vec3, Vec3] | None = None,
        frame: str = "absolute",
    ) -> tuple[float, ...]:
        """The 7 arm angles a discrete movement of the palm of arm `side` to `goal` ends
        on, the hand turned to `orientation` (palm, metacarpus) if given, in the body
        (`absolute`) or in the forearm's frame (`relative`)."""
        ...

    def via_time(self, distance: float, accuracy: float) -> float: ...

    def orientation_time(self, angle: float, accuracy: float) -> float: ...

    def configuration_time(self, max_angle_change: float, accuracy: float) -> float: ...
