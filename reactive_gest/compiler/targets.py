"""A seq-gestem's items to one chain's track of numeric targets."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..qsl import ast
from ..qsl.diagnostics import Diagnostic, warning
from ..score.model import (
    Chain,
    ConfigurationTarget,
    OrientationTarget,
    Origin,
    Side,
    SpatialTarget,
    Target,
    Track,
    Vec3,
)
from . import primitives
from .defaults import TargetDefaults
from .models import Geometry

#: Numbers in the Score are rounded so that it reads well by hand: positions to 10
#: micrometres, angles and directions to a microradian. The loops never see the difference.
POSITION_DIGITS = 5
ANGLE_DIGITS = 6


def _mm(x: float) -> float:
    return round(float(x), POSITION_DIGITS) + 0.0  # + 0.0 turns -0.0 into 0.0


def _unit(v: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, z = (round(float(c), ANGLE_DIGITS) + 0.0 for c in v)
    return (x, y, z)


def _vec3(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def origin_of(span: ast.Span) -> Origin | None:
    if span is ast.NO_SPAN:
        return None
    return Origin(span.source, span.start.line, span.start.column)


def chain_of(items: Sequence[ast.Item], side: Side) -> Chain:
    first = items[0]
    if isinstance(first, ast.Configuration):
        return "left-hand" if side == "left" else "right-hand"
    if isinstance(first, ast.Orientation):
        return "left-wrist" if side == "left" else "right-wrist"
    return "left-arm" if side == "left" else "right-arm"


@dataclass(frozen=True)
class BodyPlace:
    """A place at the body as the hand reaches it: the skin there, the direction the
    hand comes from (outwards), and whether it touches or stays near."""

    surface: Vec3
    approach: Vec3
    proximity: str
    on_other_arm: bool = False


@dataclass(frozen=True)
class Settled:
    """A target the hand settles on, as the QSL gives it: its place (before any offset),
    its accuracy, and the place at the body it is for (the last place of a movement)."""

    position: Vec3
    accuracy: float
    body: BodyPlace | None


#: A movement of a leaf: its key and the item's index in the seq-gestem.
ItemKey = tuple[str, int]
#: A target of a leaf: its key and the target's index in the track.
TargetKey = tuple[str, int]


def _ends_in_contact(m: ast.Movement) -> bool:
    """Whether the movement's path ends at a contact with the body (its last place, for
    the primitives whose path ends there)."""
    end = m.locations[-1]
    touches = isinstance(end, ast.BodyPoint) and end.proximity == "contact"
    return touches and m.primitive in ("pointing", "straight-line", "curve", "spiral")


class TrackBuilder:
    """Turns items into targets, collecting out-of-reach warnings.

    A place on the other arm is found with that arm where the plan has it when the
    movement ends (`other_arm`, by item; at rest when not given), and a target the hand
    settles on is moved by the plan's `clear` offset (by target) that keeps the hand out
    of the body. The builder records what the plan is made from (`plan.py`): the items
    aimed at the other arm (`on_other_arm`), the item each target comes from (`items`),
    and the settled targets' places before any offset (`settled`)."""

    def __init__(
        self,
        geometry: Geometry,
        defaults: TargetDefaults,
        other_arm: Mapping[ItemKey, Sequence[float]] | None = None,
        clear: Mapping[TargetKey, tuple[float, float, float]] | None = None,
    ) -> None:
        self.geometry, self.defaults = geometry, defaults
        self.other_arm = other_arm or {}
        self.clear = clear or {}
        self.diagnostics: list[Diagnostic] = []
        self.on_other_arm: set[ItemKey] = set()
        self.items: dict[str, list[int]] = {}
        #: every target the hand settles on, before any offset (`Settled`)
        self.settled: dict[TargetKey, Settled] = {}
        self._at_body: BodyPlace | None = None  # that of the last place located

    def track(self, items: Sequence[ast.Item], side: Side, key: str = "") -> Track:
        targets: list[Target] = []
        coarticulated = False
        here: np.ndarray | None = None  # where the previous movement left the hand
        item_of: list[int] = []
        for i, item in enumerate(items):
            if isinstance(item, ast.Movement):
                if any(self.geometry.on_other_arm(loc) for loc in item.locations):
                    self.on_other_arm.add((key, i))
                other = self.other_arm.get((key, i))
                path, origin = self._path(item, side, here, other), origin_of(item.span)
                made = self._spatial(path, origin, _ends_in_contact(item), key, len(targets))
                last = self.clear.get((key, len(targets) + len(made) - 1), (0.0, 0.0, 0.0))
                here = path.points[-1] + np.asarray(last)  # where the hand is left
                coarticulated |= path.coarticulated
            elif isinstance(item, ast.Configuration):
                made = [self._configuration(item, side)]
            else:
                made = [self._orientation(item)]
            targets += made
            item_of += [i] * len(made)
        self.items[key] = item_of
        return Track(chain_of(items, side), tuple(targets), coarticulated)

    def _point(
        self,
        location: ast.Location,
        side: Side,
        here: np.ndarray | None,
        other: Sequence[float] | None,
    ) -> np.ndarray:
        start = None if here is None else _vec3(here)
        found = self.geometry.locate(location, side, start, other)
        self._at_body = None
        if found.approach is not None and found.surface is not None:
            assert isinstance(location, ast.BodyPoint)
            moving = self.geometry.on_other_arm(location)
            self._at_body = BodyPlace(found.surface, found.approach, location.proximity, moving)
        if not found.reachable:
            self.diagnostics.append(
                warning(
                    f"{found.label} is out of reach of {side}-arm",
                    location.span,
                    hint="the hand goes to the nearest point it reaches",
                )
            )
        return np.asarray(found.nearest, dtype=np.float64)

    def _path(
        self,
        m: ast.Movement,
        side: Side,
        here: np.ndarray | None,
        other: Sequence[float] | None,
    ) -> primitives.Path:
        p = [self._point(loc, side, here, other) for loc in m.locations]
        count = m.count if m.count is not None else 1
        match m.primitive:
            case "pointing":
                return primitives.pointing(p[0])
            case "straight-line":
                return primitives.straight_line(p[0], p[1])
            case "curve":
                return primitives.curve(p[0], p[1], p[2])
            case "ellipse":
                return primitives.ellipse(p)
            case "wave":
                return primitives.wave(p[0], p[1], p[2], count)
            case "zigzag":
                return primitives.zigzag(p[0], p[1], p[2], count)
            case _:
                return primitives.spiral(p[0], p[1], p[2], count, side)

    def _spatial(
        self, path: primitives.Path, origin: Origin | None, contact: bool, key: str, first: int
    ) -> list[Target]:
        """The path's targets (the first is target `first` of leaf `key`'s track); its last
        one held to the contact accuracy when the movement ends on the skin (`contact`)."""
        d = self.defaults
        points = path.points
        out: list[Target] = []
        for i, point in enumerate(points):
            last = i == len(points) - 1
            if path.coarticulated and i > 0 and not last:
                accuracy, window = d.via_accuracy, d.via_window
            elif path.coarticulated or last or len(points) == 1:
                accuracy, window = d.end_accuracy, 0.0
            else:
                accuracy, window = d.sharp_accuracy, 0.0
            if last and contact:
                accuracy = d.contact_accuracy
            at = (key, first + i)
            if window == 0.0:
                self.settled[at] = Settled(_vec3(point), accuracy, self._at_body if last else None)
                if at in self.clear:
                    point = point + np.asarray(self.clear[at])
            xyz = (_mm(point[0]), _mm(point[1]), _mm(point[2]))
            out.append(SpatialTarget(xyz, accuracy, window, origin))
        return out

    def _configuration(self, c: ast.Configuration, side: Side) -> ConfigurationTarget:
        angles = tuple(round(a, ANGLE_DIGITS) for a in self.geometry.hand(c, side))
        accuracy = self.defaults.configuration_accuracy
        return ConfigurationTarget(angles, accuracy, 0.0, origin_of(c.span))

    def _orientation(self, o: ast.Orientation) -> OrientationTarget:
        palm, metacarpus = (_unit(v) for v in self.geometry.orient(o))
        frame = o.kind or "relative"
        accuracy = self.defaults.orientation_accuracy
        return OrientationTarget(palm, metacarpus, frame, accuracy, 0.0, origin_of(o.span))
