"""What the control loops take (targets) and give back (events).

Targets are small frozen dataclasses in the project's frame (metres, radians, seconds,
z up, the signer faces +y); the score's targets convert into them field by field.
`window` is the coarticulation time constant tau (s) of eq. (2): the target's weight is
exp(-((t - t_j) / tau)^2), so the paper's tau_j is window squared.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, TypeAlias

from .errors import ControlError

Vec3: TypeAlias = tuple[float, float, float]
EventKind: TypeAlias = Literal["reached", "unreachable"]
Frame: TypeAlias = Literal["relative", "absolute"]

#: Bounds on what a client can ask for: a sequence length and a coarticulation window.
MAX_TARGETS = 10_000
MAX_WINDOW = 5.0


def _finite(values: tuple[float, ...], what: str) -> None:
    if not all(math.isfinite(v) for v in values):
        raise ControlError(f"{what} must be finite numbers, got {values}")


def _accuracy_window(kind: str, accuracy: float, window: float, unit: str) -> None:
    if not (math.isfinite(accuracy) and accuracy > 0.0):
        raise ControlError(f"{kind} accuracy must be > 0 {unit}, got {accuracy}")
    if not (math.isfinite(window) and 0.0 <= window <= MAX_WINDOW):
        raise ControlError(f"{kind} window must be in [0, {MAX_WINDOW}] s, got {window}")


def _unit(v: Vec3, what: str) -> Vec3:
    _finite(v, what)
    n = math.sqrt(sum(c * c for c in v))
    if not n > 1e-9:
        raise ControlError(f"{what} must be a non-zero direction, got {v}")
    return (v[0] / n, v[1] / n, v[2] / n)


@dataclass(frozen=True)
class PositionTarget:
    """A sphere for the palm centre: reached when the palm enters it (metres)."""

    position: Vec3
    accuracy: float = 0.02
    window: float = 0.0

    def __post_init__(self) -> None:
        if len(self.position) != 3:
            raise ControlError(f"position target needs 3 coordinates, got {len(self.position)}")
        _finite(tuple(self.position), "position target coordinates")
        _accuracy_window("position target", self.accuracy, self.window, "m")


@dataclass(frozen=True)
class OrientationTarget:
    """Palm normal and metacarpus direction of the hand (unit vectors, body frame).

    `relative`: the wrist angles that give this orientation at the arm's posture when the
    target is taken are then held, so the hand turns with the forearm. `absolute`: the
    hand keeps this orientation in the body frame, the wrist compensating the arm's
    motion. Reached when both directions are within `accuracy` radians.
    """

    palm: Vec3
    metacarpus: Vec3
    frame: Frame = "relative"
    accuracy: float = 0.1
    window: float = 0.0

    def __post_init__(self) -> None:
        palm = _unit(self.palm, "orientation palm")
        meta = _unit(self.metacarpus, "orientation metacarpus")
        dot = sum(a * b for a, b in zip(palm, meta, strict=True))
        if abs(dot) > 0.999:
            raise ControlError("orientation palm and metacarpus directions are parallel")
        if self.frame not in ("relative", "absolute"):
            raise ControlError(
                f"orientation frame must be relative or absolute, got {self.frame!r}"
            )
        _accuracy_window("orientation target", self.accuracy, self.window, "rad")
        # orthonormalise: the metacarpus made perpendicular to the palm
        m = tuple(b - dot * a for a, b in zip(palm, meta, strict=True))
        object.__setattr__(self, "palm", palm)
        object.__setattr__(self, "metacarpus", _unit((m[0], m[1], m[2]), "metacarpus"))


@dataclass(frozen=True)
class ConfigurationTarget:
    """The 20 finger angles of one hand (radians, finger-major, mimic joints included)."""

    angles: tuple[float, ...]
    accuracy: float = 0.05
    window: float = 0.0

    def __post_init__(self) -> None:
        if len(self.angles) != 20:
            raise ControlError(f"configuration target needs 20 angles, got {len(self.angles)}")
        _finite(tuple(self.angles), "configuration angles")
        _accuracy_window("configuration target", self.accuracy, self.window, "rad")


@dataclass(frozen=True)
class SmsEvent:
    """Something one SMS reports: target `index` of its sequence reached or out of reach.

    `t` is the SMS's own clock (s, from its creation); `error` the distance to the
    target when reported (m, or rad for orientation and configuration targets).
    """

    kind: EventKind
    index: int
    t: float
    error: float = 0.0
