"""HamNoSys locations as QSL places (docs/sigml.md, "Locations").

A location touched (``contact="touch"``) is ``point(contact, ...)``, one the hand is
close to is ``point(near, ...)``. A location with no contact is the place in the sign
space in front of it, at its height: HamNoSys puts the hand there, about a forearm's
length out. Locations QSL has no word for take the nearest one it has, and say so.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..qsl import ast

#: SiGML location -> (QSL body location, approach direction, exact).
BODY: dict[str, tuple[str, str | None, bool]] = {
    "head": ("head", None, True),
    "headtop": ("top-head", None, True),
    "forehead": ("forehead", None, True),
    "eyebrows": ("forehead", "down", False),
    "eyes": ("eye", None, True),
    "nose": ("nose", None, True),
    "nostrils": ("nose", "down", False),
    "ear": ("ear", None, True),
    "earlobe": ("ear", "down", False),
    "cheek": ("cheek", None, True),
    "lips": ("mouth", None, True),
    "tongue": ("mouth", None, False),
    "teeth": ("mouth", None, False),
    "chin": ("chin", None, True),
    "underchin": ("chin", "down", True),
    "neck": ("chin", "down", False),
    "shouldertop": ("shoulder", "up", True),
    "shoulders": ("shoulder", None, True),
    "chest": ("chest", None, True),
    "stomach": ("chest", "down", False),
    "belowstomach": ("chest", "down", False),
    "upperarm": ("arm", None, True),
    "elbow": ("elbow", None, True),
    "elbowinside": ("elbow", "forward", False),
    "lowerarm": ("forearm", None, True),
}
#: Body locations that exist on each side (the side picks one).
PAIRED = frozenset({"ear", "eye", "cheek", "shoulder"})

#: With no contact: the sign-space place in front of the location, by height.
SPACE: dict[str, tuple[str | None, str]] = {
    "headtop": ("up", "extended"),
    "head": ("up", "distal"),
    "forehead": ("up", "distal"),
    "eyebrows": ("up", "distal"),
    "eyes": ("up", "distal"),
    "nose": ("up", "distal"),
    "nostrils": ("up", "distal"),
    "ear": ("up", "distal"),
    "earlobe": ("up", "distal"),
    "cheek": ("up", "distal"),
    "lips": ("up", "distal"),
    "tongue": ("up", "distal"),
    "teeth": ("up", "distal"),
    "chin": ("up", "distal"),
    "underchin": ("up", "medial"),
    "neck": ("up", "medial"),
    "shouldertop": ("up", "medial"),
    "shoulders": ("up", "medial"),
    "chest": (None, "proximal"),
    "stomach": ("down", "proximal"),
    "belowstomach": ("down", "medial"),
    "upperarm": (None, "proximal"),
    "elbow": ("down", "proximal"),
    "elbowinside": ("down", "proximal"),
    "lowerarm": ("down", "proximal"),
}

ARM_EXTENDED = ast.SpacePoint(ast.Direction(sagittal="forward"), "extended")
NEUTRAL = ast.SpacePoint(ast.Direction(sagittal="forward"), "proximal")


@dataclass(frozen=True)
class Place:
    """A QSL location for the dominant hand, and what it could not say."""

    location: ast.Location
    lost: tuple[str, ...]


def _lateral(side: str | None) -> str | None:
    if side is None:
        return None
    if side.startswith("right"):
        return "right"
    if side.startswith("left"):
        return "left"
    return None


def body_place(attrs: dict[str, str], span: ast.Span) -> Place:
    """A ``location_bodyarm`` as a QSL location (left and right as the signer's)."""
    lost: list[str] = []
    name = attrs.get("location", "")
    contact = attrs.get("contact")
    side = attrs.get("side")
    lateral = _lateral(side)
    if side is not None and lateral is None:
        lost.append(f"side={side}")
    if side is not None and side.endswith("_beside"):
        lost.append(f"side={side} (drawn at the side, not beside it)")
    if "second_location" in attrs or "second_side" in attrs:
        lost.append("second_location (drawn at the first place, not between the two)")
    if "approx_location" in attrs:
        lost.append("approx_location")
    if contact == "armextended":
        out = ast.Direction(lateral, "forward")  # type: ignore[arg-type]
        return Place(ast.SpacePoint(out, "extended", span), tuple(lost))
    if contact not in (None, "touch", "close"):
        lost.append(f"contact={contact}")
    if name not in BODY:
        lost.append(f"location={name} (drawn in front of the chest)")
        return Place(ast.SpacePoint(NEUTRAL.direction, NEUTRAL.distance, span), tuple(lost))
    if contact in ("touch", "close"):
        body, approach, exact = BODY[name]
        if not exact:
            lost.append(f"location={name} (drawn at {body})")
        if body == "shoulder" and lateral is None:
            body, approach = "chest", "up"  # the shoulder line at the middle
        words = (lateral if body in PAIRED else None, None, approach)
        direction: ast.Direction | None = None
        if any(words):
            direction = ast.Direction(*words)  # type: ignore[arg-type]
        if lateral is not None and body not in PAIRED:
            lost.append(f"side={side} on {name} (drawn at the middle)")
        proximity = "contact" if contact == "touch" else "near"
        return Place(ast.BodyPoint(proximity, body, direction, span), tuple(lost))  # type: ignore[arg-type]
    vertical, distance = SPACE[name]
    if vertical is None and lateral is None:
        direction = ast.Direction(sagittal="forward")
    else:
        direction = ast.Direction(lateral, None, vertical)  # type: ignore[arg-type]
    return Place(ast.SpacePoint(direction, distance, span), tuple(lost))  # type: ignore[arg-type]
