"""The sign space as text: every direction x distance and every body location with its
coordinates and reachability, as Markdown tables (docs/space.md is made from these)."""

from __future__ import annotations

from ..qsl.ast import BodyPoint, Direction, SpacePoint
from ..qsl.vocabulary import BODY_LOCATIONS, DISTANCES
from .arm_chain import Side
from .space import DISTANCE_FRACTIONS, SignSpace

#: The 26 directions, in the canonical lateral-sagittal-vertical spelling.
DIRECTIONS = tuple(
    Direction(lat, sag, ver)
    for lat in (None, "left", "right")
    for sag in (None, "forward", "backward")
    for ver in (None, "up", "down")
    if (lat, sag, ver) != (None, None, None)
)


def _xyz(v: object) -> str:
    x, y, z = (round(float(c), 3) + 0.0 for c in v)  # type: ignore[attr-defined]
    return f"{x:+.3f} {y:+.3f} {z:+.3f}"


def space_table(space: SignSpace, side: Side) -> list[str]:
    """Rows of ``point(direction, distance)`` for the arm on ``side``."""
    reach = space.avatar.arm(side).reach
    head = " | ".join(f"{d} ({DISTANCE_FRACTIONS[d]:.2f} = {DISTANCE_FRACTIONS[d] * reach:.3f} m)"
                      for d in DISTANCES)  # fmt: skip
    lines = [f"| direction | {head} |", "|---" * (len(DISTANCES) + 1) + "|"]
    for direction in DIRECTIONS:
        cells = []
        for distance in DISTANCES:
            r = space.resolve(SpacePoint(direction, distance), side)
            cells.append(_xyz(r.position) + ("" if r.reachable else " (out of reach)"))
        lines.append(f"| {direction.name} | " + " | ".join(cells) + " |")
    return lines


def body_table(space: SignSpace, side: Side) -> list[str]:
    """Rows of the body locations: frame, skin point, contact and near targets for ``side``."""
    avatar = space.avatar
    lines = [
        f"| location | frame ({side} arm acting) | skin point | contact target | near target |",
        "|---|---|---|---|---|",
    ]
    for name in BODY_LOCATIONS:
        frame = space.body_frame(BodyPoint("contact", name), side)
        skin = avatar.locations[avatar.location_names.index(frame)]
        cells = []
        for proximity in ("contact", "near"):
            r = space.resolve(BodyPoint(proximity, name), side)
            cells.append(_xyz(r.position) + ("" if r.reachable else " (out of reach at rest)"))
        lines.append(f"| {name} | `{frame}` | {_xyz(skin)} | " + " | ".join(cells) + " |")
    return lines
