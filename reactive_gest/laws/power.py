"""The two-thirds power law on ellipses, on the arm SMS.

Ellipses of several sizes and eccentricities in the frontal plane in front of the right
shoulder, each given as a coarticulated sequence of via points (16 a lap, 4 laps).
The SMS is not told any speed: it gets points and their accuracy, as from the compiler.
beta of V = K R^beta is fitted by log-log least squares on the middle laps (onset and
offset left out) and away from near-straight stretches (inflections: R above 10 times
the semi-major axis) and near-stops (V below a fifth of the mean); the negative control
fits the same path re-timed at constant speed.
"""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import Any

import numpy as np

from ..control.chain import ArmLike
from ..control.targets import PositionTarget
from .measures import constant_speed_copy, curvature_radius, power_law_fit, speed
from .runs import run_arm, settled_arm

#: Semi-major axis (m) and ratio of the axes of each ellipse.
ELLIPSES = ((0.06, 0.5), (0.10, 0.5), (0.14, 0.5), (0.10, 0.3), (0.10, 0.8))
POINTS_PER_LAP = 16
LAPS = 4
VIA_ACCURACY = 0.02
VIA_WINDOW = 0.12
#: Centre of the ellipses: this far above the HOME palm position.
RAISE = 0.12


def ellipse_points(centre: np.ndarray, a: float, ratio: float) -> list[PositionTarget]:
    """Via points on the ellipse (x semi-axis a, z semi-axis ratio * a), counter-clockwise."""
    out = []
    for k in range(1, POINTS_PER_LAP * LAPS + 1):
        th = 2.0 * math.pi * k / POINTS_PER_LAP
        p = centre + np.array((a * math.cos(th), 0.0, ratio * a * math.sin(th)))
        out.append(PositionTarget((p[0], p[1], p[2]), VIA_ACCURACY, VIA_WINDOW))
    return out


def ellipse_run(chain: ArmLike, a: float, ratio: float, dt: float = 0.01) -> dict[str, Any]:
    sms = settled_arm(chain)
    centre = sms.palm + np.array((0.0, 0.0, RAISE))
    start = centre + np.array((a, 0.0, 0.0))
    run_arm(sms, [PositionTarget((start[0], start[1], start[2]), 0.005)], False, dt, 2.0, 0.2)
    targets = ellipse_points(centre, a, ratio)
    run = run_arm(sms, targets, True, dt, 30.0, until_idle=0.3)
    lap = [run.first("reached", POINTS_PER_LAP * k - 1) for k in range(1, LAPS + 1)]
    first, before_last = lap[0], lap[LAPS - 2]
    t0 = float(first) if first is not None else 0.0
    t1 = float(before_last) if before_last is not None else float(run.t[-1])
    v = speed(run.t, run.x)
    r = curvature_radius(run.t, run.x)
    keep = (run.t >= t0) & (run.t <= t1) & (r < 10.0 * a) & (v > 0.2 * v.mean())
    fit = power_law_fit(v[keep], r[keep])
    tc, xc = constant_speed_copy(run.t[keep], run.x[keep])
    vc, rc = speed(tc, xc), curvature_radius(tc, xc)
    inner = np.zeros(len(tc), dtype=bool)
    inner[2:-2] = True  # finite differences at the copy's ends
    inner &= rc < 10.0 * a
    control = power_law_fit(vc[inner], rc[inner])
    return {
        "semi_major": a,
        "ratio": ratio,
        "fit": asdict(fit),
        "constant_speed_control": asdict(control),
        "window": [t0, t1],
        "samples": {
            "t": run.t.round(5).tolist(),
            "palm": run.x.round(6).tolist(),
            "used": keep.tolist(),
        },
    }


def power_law_experiment(chain: ArmLike, dt: float = 0.01) -> dict[str, Any]:
    runs = [ellipse_run(chain, a, ratio, dt) for a, ratio in ELLIPSES]
    betas = [r["fit"]["beta"] for r in runs]
    r2 = [r["fit"]["r2"] for r in runs]
    ctrl = [r["constant_speed_control"]["beta"] for r in runs]
    return {
        "beta": {"mean": float(np.mean(betas)), "min": min(betas), "max": max(betas)},
        "r2": {"mean": float(np.mean(r2)), "min": min(r2), "max": max(r2)},
        "control_beta": {"mean": float(np.mean(ctrl)), "min": min(ctrl), "max": max(ctrl)},
        "ellipses": runs,
    }
