"""Movement times of the wrist and finger SMS, fitted like Fitts' law for the compiler.

Orientation: the hand at HOME turned about its metacarpus (a pure forearm rotation) by
angles A to within accuracies W (absolute frame). Configuration: every flexion joint of
one hand bent by A from rest to within W. Both fitted T = a + b log2(2A/W).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from ..control.chain import ArmLike, HandChain, kinematics_floats_of
from ..control.hand import Hands, HandSms
from ..control.targets import ConfigurationTarget, OrientationTarget
from ..control.wrist import WristSms
from .measures import fitts_index, line_fit
from .runs import HOME

Array = npt.NDArray[np.float64]
DirectionOf = Callable[[Array], Array]

ANGLES = (0.3, 0.6, 1.0, 1.4)
ANGULAR_ACCURACIES = (0.03, 0.06, 0.12)
FINGER_CHANGES = (0.2, 0.4, 0.7, 1.0)
MAX_TIME = 3.0


def _rotate(v: Array, axis: Array, angle: float) -> Array:
    """Rodrigues' rotation of v about the unit axis."""
    c, s = math.cos(angle), math.sin(angle)
    out: Array = v * c + np.cross(axis, v) * s + axis * (axis @ v) * (1.0 - c)
    return out


def orientation_time(
    chain: ArmLike,
    palm_normal: DirectionOf,
    metacarpus: DirectionOf,
    angle: float,
    accuracy: float,
    dt: float = 0.01,
) -> float | None:
    """Time for the wrist SMS to turn the hand by `angle` about its metacarpus, or None."""
    q = np.array(HOME, dtype=np.float64)
    kinematics = kinematics_floats_of(chain)
    rot = np.asarray(chain.fk(q).rotation)
    palm, meta = palm_normal(rot), metacarpus(rot)
    # supination side has the larger range from HOME's forearm angle: try it first
    for sign in (-1.0, 1.0):
        target = _rotate(palm, meta, sign * angle)
        sms = WristSms(chain, palm_normal, metacarpus, q0=q)
        arm = q[0:4].tolist()  # held still: only the wrist's loop is under test
        sms.set_targets(
            [OrientationTarget(tuple(target), tuple(meta), "absolute", accuracy)], False, 0.0, arm
        )
        t = 0.0
        while t < MAX_TIME:
            _, rotation, _, jw = kinematics(arm + sms.q)
            for e in sms.step(t, dt, arm, rotation, jw):
                if e.kind == "reached":
                    return e.t
                if e.kind == "unreachable":
                    t = MAX_TIME
            t += dt
    return None


def configuration_time(
    hand: HandChain, change: float, accuracy: float, dt: float = 0.01
) -> float | None:
    """Time for the finger SMS to bend every flexion joint by `change` from rest, or None."""
    goal = hand.rest.copy()
    for f in range(5):
        for k in (1, 2):
            goal[4 * f + k] = min(goal[4 * f + k] + change, hand.upper[4 * f + k])
    hand.couple(goal)
    sms = HandSms(hand)
    sms.set_targets([ConfigurationTarget(tuple(goal.tolist()), accuracy)], False, 0.0)
    stepper = Hands([sms])
    t = 0.0
    while t < MAX_TIME:
        for e in stepper.step(t, dt)[0]:
            return e.t if e.kind == "reached" else None
        t += dt
    return None


def _fit(rows: list[dict[str, Any]], size: str) -> dict[str, float]:
    done = [r for r in rows if r["time"] is not None]
    ids = fitts_index(np.array([r[size] for r in done]), np.array([r["accuracy"] for r in done]))
    fit = line_fit(ids, np.array([r["time"] for r in done], dtype=np.float64))
    return {"a": fit.intercept, "b": fit.slope, "r": fit.r, "movements": float(len(done))}


def timing_experiment(
    chain: ArmLike, palm_normal: DirectionOf, metacarpus: DirectionOf, hand: HandChain
) -> dict[str, Any]:
    orient = [
        {"angle": a, "accuracy": w, "time": orientation_time(chain, palm_normal, metacarpus, a, w)}
        for a in ANGLES
        for w in ANGULAR_ACCURACIES
    ]
    config = [
        {"change": c, "accuracy": w, "time": configuration_time(hand, c, w)}
        for c in FINGER_CHANGES
        for w in ANGULAR_ACCURACIES
    ]
    return {
        "orientation": {"fit": _fit(orient, "angle"), "samples": orient},
        "configuration": {"fit": _fit(config, "change"), "samples": config},
    }
