"""Coarticulated against non-coarticulated via-point sequences, on the arm SMS.

The same via points (a zigzag in the frontal plane, then a last, accurate target) taken
once with coarticulation (eq. 2) and once one by one. Measured between reaching the
first and the last target: the lowest speed, the path length, and the integrated
squared jerk; and the time the whole sequence takes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..control.chain import ArmLike
from ..control.targets import PositionTarget
from .measures import path_length, speed, squared_jerk
from .runs import run_arm, settled_arm

#: Offsets (m) of the via points from the HOME palm position; the last one is the end.
VIA_OFFSETS = (
    (-0.08, 0.0, 0.10),
    (-0.16, 0.0, 0.0),
    (-0.24, 0.0, 0.10),
    (-0.32, 0.0, 0.0),
    (-0.40, 0.0, 0.10),
)
VIA_ACCURACY = 0.03
VIA_WINDOW = 0.12
END_ACCURACY = 0.02


def _targets(home: np.ndarray) -> list[PositionTarget]:
    out = []
    for k, off in enumerate(VIA_OFFSETS):
        p = home + np.array(off)
        last = k == len(VIA_OFFSETS) - 1
        acc, win = (END_ACCURACY, 0.0) if last else (VIA_ACCURACY, VIA_WINDOW)
        out.append(PositionTarget((p[0], p[1], p[2]), acc, win))
    return out


def sequence_run(chain: ArmLike, coarticulated: bool, dt: float = 0.01) -> dict[str, Any]:
    sms = settled_arm(chain)
    targets = _targets(sms.palm)
    run = run_arm(sms, targets, coarticulated, dt, 10.0, until_idle=0.3)
    first = run.first("reached", 0)
    last = run.first("reached", len(targets) - 1)
    v = speed(run.t, run.x)
    if first is None or last is None:
        inner = np.zeros(len(run.t), dtype=bool)
    else:
        inner = (run.t >= first) & (run.t <= last)
    upto = run.t <= (last if last is not None else run.t[-1])
    return {
        "coarticulated": coarticulated,
        "first_reached": first,
        "last_reached": last,
        "lowest_speed_between": float(v[inner].min()) if inner.any() else 0.0,
        "mean_speed_between": float(v[inner].mean()) if inner.any() else 0.0,
        "path_length": path_length(run.x[upto]),
        "squared_jerk": squared_jerk(run.t[upto], run.x[upto]),
        "events": [
            {"kind": e.kind, "index": e.index, "t": e.t, "error": e.error} for e in run.events
        ],
        "targets": [list(t.position) for t in targets],
        "samples": {"t": run.t.round(5).tolist(), "palm": run.x.round(6).tolist()},
    }


def coarticulation_experiment(chain: ArmLike, dt: float = 0.01) -> dict[str, Any]:
    return {"with": sequence_run(chain, True, dt), "without": sequence_run(chain, False, dt)}
