"""All the laws experiments, their goals, laws.json and the plots (`reactive-gest laws`)."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..control.avatar_sms import hand_chain
from .coarticulation import coarticulation_experiment
from .fitts import fitts_experiment
from .power import power_law_experiment
from .steps import step_experiment
from .timing import timing_experiment


@dataclass(frozen=True)
class Goal:
    """A human reference figure (design notes, section 4): low <= value <= high."""

    what: str
    low: float
    high: float

    def check(self, value: float) -> dict[str, Any]:
        miss = (
            0.0
            if self.low <= value <= self.high
            else min(abs(value - self.low), abs(value - self.high))
        )
        return {
            "what": self.what,
            "value": value,
            "goal": [self.low, self.high if math.isfinite(self.high) else None],
            "met": miss == 0.0,
            "missed_by": miss,
        }


INF = math.inf
GOALS: dict[str, Goal] = {
    "fitts_r": Goal("Fitts fit correlation r", 0.95, 1.0),
    "fitts_b": Goal("Fitts slope b (s/bit)", 0.05, 0.2),
    "profile_correlation": Goal("pointing speed vs minimum jerk, mean correlation", 0.95, 1.0),
    "time_to_peak": Goal("pointing time to peak / duration, mean", 0.45, 0.55),
    "peak_over_mean": Goal("pointing peak / mean speed, mean", 1.8, 1.95),
    "duration_min": Goal("shortest pointing of 15-45 cm (s)", 0.3, 1.0),
    "duration_max": Goal("longest pointing of 15-45 cm (s)", 0.3, 1.0),
    "beta": Goal("two-thirds power law beta on ellipses, mean", 0.28, 0.38),
    "beta_r2": Goal("power-law fit r^2 on ellipses, lowest", 0.8, 1.0),
    "control_beta": Goal("constant-speed control beta, largest |beta|", 0.0, 0.05),
    "coarticulated_low_speed": Goal(
        "coarticulated: lowest speed between targets / mean speed", 0.25, INF
    ),
    "step_end_gap": Goal("100 Hz vs 1 kHz end point gap (m)", 0.0, 0.005),
    "step_time": Goal("100 Hz vs 1 kHz duration deviation", 0.0, 0.05),
}


def _verdicts(r: dict[str, Any]) -> dict[str, dict[str, Any]]:
    f, p, pw = r["fitts"], r["fitts"]["profile"], r["power_law"]
    co = r["coarticulation"]["with"]
    values = {
        "fitts_r": f["fit"]["r"],
        "fitts_b": f["fit"]["b"],
        "profile_correlation": p["correlation"]["mean"],
        "time_to_peak": p["time_to_peak"]["mean"],
        "peak_over_mean": p["peak_over_mean"]["mean"],
        "duration_min": f["durations_15_45cm"]["min"],
        "duration_max": f["durations_15_45cm"]["max"],
        "beta": pw["beta"]["mean"],
        "beta_r2": pw["r2"]["min"],
        "control_beta": max(abs(pw["control_beta"]["min"]), abs(pw["control_beta"]["max"])),
        "coarticulated_low_speed": co["lowest_speed_between"] / max(co["mean_speed_between"], 1e-9),
        "step_end_gap": r["steps"]["max_end_gap_m"],
        "step_time": r["steps"]["max_time_deviation"],
    }
    return {k: GOALS[k].check(float(v)) for k, v in values.items()}


def run_laws(out: Path, progress: Callable[[str], None] = lambda _: None) -> dict[str, Any]:
    """Run every experiment on the default avatar's right arm; write laws.json and plots."""
    from ..avatar import load_avatar, metacarpus_direction, palm_normal
    from .plots import write_plots

    avatar = load_avatar()
    chain = avatar.arm("right")
    results: dict[str, Any] = {}
    progress("Fitts' law and pointing profiles")
    results["fitts"] = fitts_experiment(chain)
    progress("two-thirds power law on ellipses")
    results["power_law"] = power_law_experiment(chain)
    progress("coarticulated and non-coarticulated via points")
    results["coarticulation"] = coarticulation_experiment(chain)
    progress("100 Hz against 1 kHz")
    results["steps"] = step_experiment(chain)
    progress("wrist and finger timing")
    hand = hand_chain(avatar, "right")
    results["timing"] = timing_experiment(chain, palm_normal, metacarpus_direction, hand)
    results["verdicts"] = _verdicts(results)
    out.mkdir(parents=True, exist_ok=True)
    (out / "laws.json").write_text(json.dumps(results, indent=1, allow_nan=False))
    progress("plots")
    write_plots(results, out)
    return results
