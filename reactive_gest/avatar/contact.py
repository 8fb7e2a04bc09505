"""``f-contact``: finger angles that bring the named fingertips together, solved on the
hand's geometry (not typed in), once per finger set.

Projected Gauss-Newton on the tips' spread around their centroid, over the named fingers'
abduction, flexion1 and flexion2 (flexion3 follows by the mimic coupling), with a small
pull towards a rounded "O" start so the solution is the natural pinch, not a contortion.
Angles do not depend on body height (the hand scales as a whole), so the default
avatar's right hand serves both sides and every height.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
from numpy.typing import NDArray

from .errors import AvatarError

Arr = NDArray[np.float64]
FINGERS = ("thumb", "index", "middle", "ring", "little")
_START = {"thumb": (-55.0, 25.0, 30.0), "other": (0.0, 45.0, 45.0)}
_PULL = 1e-3  # weight of the pull to the start, in m^2 per rad^2
_ITERATIONS = 60


def _tips(hand: Arr) -> Arr:
    """Fingertip positions (N, 5, 3) of the default avatar's right hand for angles (N, 20)."""
    from .model import load_avatar

    avatar = load_avatar()
    q = np.repeat(avatar.rest_q[None, :], hand.shape[0], axis=0)
    q[:, list(avatar.hand_indices("right"))] = hand
    _, pos = avatar.frame_poses(q)
    return pos[:, [avatar.frame_index(f"right_{f}_tip") for f in FINGERS]]


def _full(x: Arr, fingers: tuple[str, ...], base: Arr) -> Arr:
    """Hand angles (N, 20) from the free variables x (N, 3 per finger)."""
    out = np.repeat(base[None, :], x.shape[0], axis=0)
    for k, finger in enumerate(fingers):
        i = 4 * FINGERS.index(finger)
        out[:, i : i + 3] = x[:, 3 * k : 3 * k + 3]
        out[:, i + 3] = x[:, 3 * k + 2] * 2.0 / 3.0
    return out


@cache
def solve_contact(fingers: tuple[str, ...]) -> tuple[dict[str, tuple[float, float, float]], float]:
    """Degrees per named finger, and the largest tip-to-centroid distance reached (m)."""
    from .hand import REST_HAND, hand_limits

    if len(set(fingers)) < 2 or any(f not in FINGERS for f in fingers):
        raise AvatarError(f"f-contact needs two or more different fingers, got {list(fingers)}")
    low, high = hand_limits()
    free = [4 * FINGERS.index(f) + k for f in fingers for k in range(3)]
    lo, hi = low[free], high[free]
    x0 = np.radians(np.concatenate([_START["thumb" if f == "thumb" else "other"] for f in fingers]))
    x = x0.copy()
    sel = [FINGERS.index(f) for f in fingers]
    eps = 1e-6

    def residual(xs: Arr) -> Arr:
        tips = _tips(_full(xs, fingers, REST_HAND))[:, sel]
        spread = tips - tips.mean(axis=1, keepdims=True)
        pull = math.sqrt(_PULL) * (xs - x0)
        return np.concatenate([spread.reshape(xs.shape[0], -1), pull], axis=1)

    for _ in range(_ITERATIONS):
        probes = np.vstack([x, x + eps * np.eye(x.size)])
        res = residual(probes)
        r0, jac = res[0], (res[1:] - res[0]).T / eps
        step = np.linalg.lstsq(jac.T @ jac + 1e-9 * np.eye(x.size), -jac.T @ r0, rcond=None)[0]
        x = np.clip(x + step, lo, hi)
        if np.max(np.abs(step)) < 1e-7:
            break
    tips = _tips(_full(x[None, :], fingers, REST_HAND))[0, sel]
    gap = float(np.max(np.linalg.norm(tips - tips.mean(axis=0), axis=1)))
    deg = np.degrees(x)
    return {
        f: (float(deg[3 * k]), float(deg[3 * k + 1]), float(deg[3 * k + 2]))
        for k, f in enumerate(fingers)
    }, gap


def contact_pose(
    pose: dict[str, tuple[float, float, float]], fingers: tuple[str, ...]
) -> dict[str, tuple[float, float, float]]:
    """The named fingers' angles for their tips to touch (other fingers untouched)."""
    del pose  # the contact shape does not depend on what the other fingers do
    solved, _ = solve_contact(tuple(dict.fromkeys(fingers)))
    return solved


#: The finger each long finger closes towards with `f-clenched` (the middle stays).
_CLOSES_TOWARDS = {"index": "middle", "ring": "middle", "little": "ring"}


@cache
def together_abduction(finger: str) -> float:
    """`f-clenched`: the abduction (degrees) that lays a stretched long finger against
    the one it closes towards, solved on the hand's geometry: its tip as far from that
    finger's tip as their knuckles are apart (the fingers parallel and touching). At 0
    degrees the avatar's ring and little fingertips are 3.1 cm apart, their knuckles 1.6.
    The thumb and the middle finger keep 0."""
    other = _CLOSES_TOWARDS.get(finger)
    if other is None:
        return 0.0
    from .hand import hand_limits

    low, high = hand_limits()
    i = 4 * FINGERS.index(finger)
    base = np.zeros(20)

    def gap(abduction: float) -> float:
        hand = base.copy()
        hand[i] = math.radians(abduction)
        tips = _tips(hand[None, :])[0]
        return float(np.linalg.norm(tips[FINGERS.index(finger)] - tips[FINGERS.index(other)]))

    knuckles = _knuckle_gap(finger, other)
    # from 0 towards each limit by degrees: the first abduction that closes the gap to
    # the knuckles' (then refined between it and the one before), else the closest
    best, best_gap = 0.0, gap(0.0)
    for limit in (math.degrees(high[i]), math.degrees(low[i])):
        step = 1.0 if limit > 0 else -1.0
        before = 0.0
        for k in range(1, int(abs(limit)) + 1):
            a = step * k
            g = gap(a)
            if g <= knuckles:
                lo_a, hi_a = before, a
                for _ in range(30):
                    mid = (lo_a + hi_a) / 2.0
                    lo_a, hi_a = (mid, hi_a) if gap(mid) > knuckles else (lo_a, mid)
                return round(hi_a, 3)
            if g < best_gap:
                best, best_gap = a, g
            before = a
    return round(best, 3)


def _knuckle_gap(finger: str, other: str) -> float:
    from .model import load_avatar

    avatar = load_avatar()
    _, pos = avatar.frame_poses(np.asarray(avatar.rest_q)[None])
    a = pos[0, avatar.frame_index(f"right_{finger}_knuckle")]
    b = pos[0, avatar.frame_index(f"right_{other}_knuckle")]
    return float(np.linalg.norm(a - b))
