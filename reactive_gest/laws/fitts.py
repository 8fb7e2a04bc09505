"""Fitts' law and the pointing speed profile, on the arm SMS.

Pointing from rest at HOME towards targets at distances D along a few directions, with
accuracy radii W; T is the time until the palm enters the sphere. The fit is
T = a + b log2(2D/W) over every movement; each movement's speed profile over [0, T] is
compared with minimum jerk.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..control.chain import ArmLike
from ..control.params import ArmParams
from ..control.targets import PositionTarget
from .measures import fitts_index, line_fit, profile_metrics, speed
from .runs import run_arm, settled_arm

DISTANCES = (0.10, 0.20, 0.30, 0.40)
ACCURACIES = (0.005, 0.01, 0.02, 0.04)
#: Directions of movement from HOME: up, to the left (across the body), up and left.
DIRECTIONS = ((0.0, 0.0, 1.0), (-1.0, 0.0, 0.0), (-0.7071, 0.0, 0.7071))


@dataclass(frozen=True)
class Pointing:
    distance: float
    accuracy: float
    direction: tuple[float, float, float]
    time: float | None  # None: never entered the sphere
    correlation: float
    time_to_peak: float
    peak_over_mean: float


def pointing(
    chain: ArmLike,
    distance: float,
    accuracy: float,
    direction: tuple[float, float, float],
    dt: float = 0.01,
    params: ArmParams | None = None,
) -> tuple[Pointing, dict[str, Any]]:
    """One pointing movement; the result and its raw samples."""
    sms = settled_arm(chain, params)
    start = sms.palm
    goal = start + distance * np.array(direction)
    run = run_arm(sms, [PositionTarget((goal[0], goal[1], goal[2]), accuracy)], False, dt, 2.5)
    t_in = run.first("reached", 0)
    raw = {"t": run.t.round(5).tolist(), "palm": run.x.round(6).tolist(), "goal": goal.tolist()}
    if t_in is None:
        return Pointing(distance, accuracy, direction, None, 0.0, 0.0, 0.0), raw
    m = profile_metrics(run.t, speed(run.t, run.x), t_in)
    p = Pointing(
        distance, accuracy, direction, t_in, m.correlation, m.time_to_peak, m.peak_over_mean
    )
    return p, raw


def fitts_experiment(chain: ArmLike, dt: float = 0.01) -> dict[str, Any]:
    """Every (D, W, direction) movement, the Fitts fit and the profile summary."""
    movements: list[Pointing] = []
    samples: list[dict[str, Any]] = []
    for direction in DIRECTIONS:
        for d in DISTANCES:
            for w in ACCURACIES:
                p, raw = pointing(chain, d, w, direction, dt)
                movements.append(p)
                samples.append({**asdict(p), **raw})
    done = [p for p in movements if p.time is not None]
    ids = fitts_index(np.array([p.distance for p in done]), np.array([p.accuracy for p in done]))
    times = np.array([p.time for p in done], dtype=np.float64)
    fit = line_fit(ids, times)
    return {
        "fit": {"a": fit.intercept, "b": fit.slope, "r": fit.r, "movements": len(done)},
        "missed": [asdict(p) for p in movements if p.time is None],
        "profile": _profile_summary(done),
        "durations_15_45cm": _durations(done),
        "samples": samples,
    }


def _profile_summary(done: list[Pointing]) -> dict[str, Any]:
    def stats(values: list[float]) -> dict[str, float]:
        a = np.array(values)
        return {"mean": float(a.mean()), "min": float(a.min()), "max": float(a.max())}

    return {
        "correlation": stats([p.correlation for p in done]),
        "time_to_peak": stats([p.time_to_peak for p in done]),
        "peak_over_mean": stats([p.peak_over_mean for p in done]),
    }


def _durations(done: list[Pointing]) -> dict[str, float]:
    mid = [p.time for p in done if 0.15 <= p.distance <= 0.45 and p.time is not None]
    return {"min": min(mid), "max": max(mid)} if mid else {"min": 0.0, "max": 0.0}
