"""Hand configurations (paper 4.2.3) as the 20 finger-joint angles of one hand.

Angles per finger are (abduction, flexion1, flexion2, flexion3) with flexion3 = 2/3
flexion2 (the URDF mimic). Abduction is negative away from the middle finger (for the
middle finger itself: negative towards the index), positive towards it; flexion is
positive towards the palm. Both hands take the same angles: the left hand is the mirror
image of the right one. Everything but ``f-contact`` is a table (docs/avatar.md);
``f-contact`` is solved on the hand's geometry (see contact.py).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from ..qsl.ast import Configuration, Modifier
from .arm_chain import SIDES, Side
from .errors import AvatarError

Arr = NDArray[np.float64]
FINGERS = ("thumb", "index", "middle", "ring", "little")
Pose3 = tuple[float, float, float]  # abduction, flexion1, flexion2 in degrees

#: Basic configurations (Figure 5): (abduction, flexion1, flexion2) per finger, degrees.
BASIC: dict[str, dict[str, Pose3]] = {
    "stretched": {"thumb": (0, 0, 0), **{f: (0, 0, 0) for f in FINGERS[1:]}},
    "spread": {
        "thumb": (-50, 0, 0), "index": (-20, 0, 0), "middle": (0, 0, 0),
        "ring": (-15, 0, 0), "little": (-25, 0, 0),
    },
    "fist": {"thumb": (-25, 40, 50), **{f: (0, 90, 90) for f in FINGERS[1:]}},
    "angle": {"thumb": (-20, 0, 0), **{f: (0, 90, 0) for f in FINGERS[1:]}},
    "hook": {"thumb": (-30, 10, 70), **{f: (0, 0, 90) for f in FINGERS[1:]}},
}  # fmt: skip

#: Modifiers that set a named finger's angles outright (thumb, other fingers); None keeps.
_SPREAD_ABDUCTION = {"thumb": -50.0, "index": -20.0, "middle": 0.0, "ring": -15.0, "little": -25.0}
SHAPES: dict[str, tuple[tuple[float | None, float, float], tuple[float | None, float, float]]] = {
    "f-angle": ((-20, 0, 0), (0, 90, 0)),
    "f-hook": ((-30, 10, 70), (None, 0, 90)),
    "f-round": ((-40, 20, 40), (None, 45, 45)),
    "f-foldup": ((-15, 45, 70), (0, 90, 90)),
}

#: Relaxed hand: fingers lightly curled, thumb resting beside the index.
REST_DEGREES: dict[str, Pose3] = {
    "thumb": (-15, 10, 10), "index": (0, 15, 20), "middle": (0, 18, 22),
    "ring": (0, 20, 24), "little": (0, 22, 26),
}  # fmt: skip


def _radians(degrees: dict[str, Pose3]) -> Arr:
    """(20,) radians, finger-major, flexion3 = 2/3 flexion2."""
    return np.radians([v for f in FINGERS for v in (*degrees[f], degrees[f][2] * 2.0 / 3.0)])


#: Relaxed hand angles (within Table 3's limits; a test holds them to the URDF's).
REST_HAND: Arr = _radians(REST_DEGREES)
REST_HAND.setflags(write=False)


def hand_limits() -> tuple[Arr, Arr]:
    """Lower and upper limits (20,) of the hand joints, read from the avatar's URDF."""
    from .model import load_avatar

    avatar = load_avatar()
    idx = list(avatar.hand_indices("right"))
    return avatar.q_min[idx], avatar.q_max[idx]


def _angles(degrees: dict[str, Pose3]) -> Arr:
    """Radians (20,) within the limits, flexion3 coupled to flexion2 after clipping."""
    lo, hi = hand_limits()
    out = np.clip(_radians(degrees), lo, hi)
    out[3::4] = np.clip(out[2::4] * 2.0 / 3.0, lo[3::4], hi[3::4])
    return np.asarray(out)


def finger_slice(finger: str) -> slice:
    """Where one finger's 4 angles are in a hand's 20."""
    return slice(4 * FINGERS.index(finger), 4 * FINGERS.index(finger) + 4)


def _check_fingers(modifier: Modifier) -> None:
    for finger in modifier.fingers:
        if finger not in FINGERS:
            raise AvatarError(f"{modifier.span}: {finger!r} is not a finger")
    if not modifier.fingers:
        raise AvatarError(f"{modifier.span}: {modifier.kind} names no finger")


def _apply(pose: dict[str, Pose3], modifier: Modifier) -> None:
    kind = modifier.kind if modifier.kind.startswith("f-") else f"f-{modifier.kind}"
    _check_fingers(modifier)
    fingers = modifier.fingers
    if kind == "f-spread":
        for f in fingers:
            pose[f] = (_SPREAD_ABDUCTION[f], 0.0, 0.0)
    elif kind == "f-clenched":  # the named fingers laid against each other
        from .contact import together_abduction

        for f in fingers:
            pose[f] = (together_abduction(f), pose[f][1], pose[f][2])
    elif kind in SHAPES:
        for f in fingers:
            a, f1, f2 = SHAPES[kind][0 if f == "thumb" else 1]
            pose[f] = (pose[f][0] if a is None else a, f1, f2)
    elif kind == "f-crossing":
        _cross(pose, fingers)
    elif kind == "f-contact":
        from .contact import contact_pose

        pose.update(contact_pose(pose, fingers))
    else:
        raise AvatarError(f"{modifier.span}: {modifier.kind!r} is not a finger modifier")


def _cross(pose: dict[str, Pose3], fingers: Iterable[str]) -> None:
    """The first finger crosses over (dorsal to) the second: both lean towards each other,
    the second bends a little at its knuckle to pass under."""
    names = list(fingers)
    if len(names) != 2 or "thumb" in names:
        raise AvatarError(f"f-crossing takes two fingers other than the thumb, got {names}")
    top, under = names
    # +1 when moving from `top` towards `under` is the positive abduction of `top`
    toward = _toward_sign(top, under)
    pose[top] = (15.0 * toward, 0.0, 0.0)
    pose[under] = (15.0 * _toward_sign(under, top), 20.0, 10.0)


def _toward_sign(finger: str, other: str) -> float:
    """Sign of the abduction that moves ``finger`` towards ``other``.

    Index and middle abduct towards the thumb side with negative angles, ring and little
    with positive ones (their axes are opposite), so "towards" depends on both.
    """
    order = FINGERS.index(other) - FINGERS.index(finger)  # > 0: other is on the ulnar side
    radial_negative = finger in ("index", "middle")
    return 1.0 if (order > 0) == radial_negative else -1.0


def hand_degrees(configuration: Configuration) -> dict[str, Pose3]:
    """Per finger (abduction, flexion1, flexion2) in degrees, before clipping."""
    if configuration.basic not in BASIC:
        raise AvatarError(
            f"{configuration.span}: {configuration.basic!r} is not a basic configuration"
        )
    pose = {f: tuple(float(v) for v in BASIC[configuration.basic][f]) for f in FINGERS}
    out: dict[str, Pose3] = {f: (p[0], p[1], p[2]) for f, p in pose.items()}
    for modifier in configuration.modifiers:
        _apply(out, modifier)
    return out


def hand_angles(configuration: Configuration, side: Side) -> Arr:
    """The 20 finger angles (radians, finger-major) of a configuration, within limits."""
    if side not in SIDES:
        raise AvatarError(f"side {side!r} is not 'left' or 'right'")
    return _angles(hand_degrees(configuration))
