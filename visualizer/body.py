"""Which avatar frames the character's parts hang on, read off the avatar's link tree.

Nothing here copies the skeleton: the arm and finger chains are the links on the tree's
path from a named frame to another, with links that share a position (several revolute
joints at one point) merged, so the drawing follows whatever the URDF says.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reactive_gest.avatar import Avatar

SIDES = ("left", "right")
FINGERS = ("thumb", "index", "middle", "ring", "little")
_SAME_POINT = 1e-6  # m: links closer than this in the rest pose are one joint


@dataclass(frozen=True)
class HandLayout:
    """Frame indices of one hand: the wrist and, per finger, its joints from base to tip."""

    side: str
    wrist: int
    fingers: tuple[tuple[int, ...], ...]  # thumb, index, middle, ring, little


@dataclass(frozen=True)
class BodyLayout:
    """Frame indices the character reads from a (P, 3) array of frame positions."""

    arms: tuple[tuple[int, ...], ...]  # per side: shoulder ... wrist, distinct points
    hands: tuple[HandLayout, ...]
    torso: int
    shoulders: tuple[int, int]  # left, right
    head: dict[str, int]  # cranium, top_head, chin, nose, eye_left, eye_right, ear_*
    scale: float  # the avatar's height over 1.75 m: the shapes' radii follow it
    torso_box: tuple[float, float, float]  # width, depth, height (m)


def _path(avatar: Avatar, start: str, end: str) -> list[int]:
    """Frame indices from ``start`` down the tree to ``end`` (``start`` an ancestor)."""
    links = avatar.tree.links
    i, out = avatar.frame_index(end), []
    first = avatar.frame_index(start)
    while i != first:
        if i < 0:
            raise ValueError(f"frame {start!r} is not an ancestor of {end!r} in {avatar.source}")
        out.append(i)
        i = links[i].parent
    return [first, *out[::-1]]


def _distinct(indices: list[int], rest: np.ndarray) -> tuple[int, ...]:  # type: ignore[type-arg]
    """Keep the last link of each run of links at one point (the one that moves last)."""
    out: list[int] = []
    for i in indices:
        if out and np.linalg.norm(rest[i] - rest[out[-1]]) < _SAME_POINT:
            out[-1] = i
        else:
            out.append(i)
    return tuple(out)


def body_layout(avatar: Avatar) -> BodyLayout:
    """The layout of ``avatar``; raises ValueError if a frame the drawing needs is missing."""
    rest = avatar.frame_positions(avatar.rest_q)
    arms, hands = [], []
    for side in SIDES:
        arm = _distinct(_path(avatar, f"{side}_shoulder", f"{side}_wrist"), rest)
        arms.append(arm)
        fingers = tuple(
            _distinct(_path(avatar, f"{side}_wrist", f"{side}_{f}_tip"), rest)[1:] for f in FINGERS
        )
        hands.append(HandLayout(side, arm[-1], fingers))
    names = ("cranium", "top_head", "chin", "nose", "eye_left", "eye_right")
    head = {n: avatar.frame_index(n) for n in (*names, "ear_left", "ear_right")}
    box = avatar.boxes.get("torso")
    scale = avatar.height / 1.75
    torso_box = tuple(float(x) for x in box) if box is not None else (0.30, 0.19, 0.5)
    return BodyLayout(
        arms=tuple(arms),
        hands=tuple(hands),
        torso=avatar.frame_index("torso"),
        shoulders=(avatar.frame_index("left_shoulder"), avatar.frame_index("right_shoulder")),
        head=head,
        scale=scale,
        torso_box=(torso_box[0], torso_box[1], torso_box[2]),
    )
