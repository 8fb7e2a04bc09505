"""The same movements run at 100 Hz and at 1 kHz: end point and duration compared."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..control.chain import ArmLike
from .fitts import pointing

#: (distance m, accuracy m, direction) of the movements compared.
MOVEMENTS = (
    (0.30, 0.02, (0.0, 0.0, 1.0)),
    (0.20, 0.01, (-1.0, 0.0, 0.0)),
    (0.40, 0.04, (-0.7071, 0.0, 0.7071)),
)
RATES = (100.0, 1000.0)


def step_experiment(chain: ArmLike) -> dict[str, Any]:
    rows: list[dict[str, Any]] = []
    for d, w, direction in MOVEMENTS:
        runs = [pointing(chain, d, w, direction, 1.0 / rate) for rate in RATES]
        (slow, slow_raw), (fast, fast_raw) = runs
        end_gap = float(
            np.linalg.norm(np.array(slow_raw["palm"][-1]) - np.array(fast_raw["palm"][-1]))
        )
        ratio = (slow.time / fast.time) if slow.time and fast.time else float("nan")
        rows.append(
            {
                "distance": d,
                "accuracy": w,
                "direction": direction,
                "time_100hz": slow.time,
                "time_1khz": fast.time,
                "time_ratio": ratio,
                "end_gap_m": end_gap,
            }
        )
    return {
        "movements": rows,
        "max_end_gap_m": max(float(r["end_gap_m"]) for r in rows),
        "max_time_deviation": max(abs(float(r["time_ratio"]) - 1.0) for r in rows),
    }
