"""One full-avatar control step: 2 arms, 2 wrists, 10 fingers, coarticulation on.

Prints the figures and writes them as JSON (``--out``, default
benchmarks/results/sms.json). Compute only: no messages, no clock. Every chain has a
coarticulated sequence under way during the timed steps (an ellipse for each hand, a
turn of each wrist, a change of shape of each hand), so nothing is idle.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from reactive_gest.avatar import load_avatar, metacarpus_direction, palm_normal
from reactive_gest.control.avatar_sms import SIDES, AvatarSms
from reactive_gest.control.hand import Hands
from reactive_gest.control.limb import Limb
from reactive_gest.control.targets import ConfigurationTarget, OrientationTarget, PositionTarget

DT = 0.01


def _busy_avatar() -> AvatarSms:
    """Every chain with a long coarticulated sequence (a few minutes of motion)."""
    avatar = load_avatar()
    body = AvatarSms(avatar, palm_normal, metacarpus_direction)
    for side in SIDES:
        sign = 1.0 if side == "right" else -1.0
        centre = np.array((0.15 * sign, 0.35, 1.25))
        ring = [
            PositionTarget(
                tuple(centre + 0.1 * np.array((math.cos(a), 0.0, math.sin(a)))), 0.03, 0.12
            )
            for a in np.linspace(0.0, 128 * math.pi, 1024)
        ]
        body.set_targets(f"{side}-arm", ring, True)
        palms = ((0.0, 0.0, -1.0), (-sign, 0.0, 0.0))
        turn = [
            OrientationTarget(palms[k % 2], (0.0, 1.0, 0.0), "absolute", 0.05, 0.12)
            for k in range(400)
        ]
        body.set_targets(f"{side}-wrist", turn, True)
        hand = body.hands[side].q
        shape = [ConfigurationTarget(tuple(hand + 0.4 * (k % 2)), 0.05, 0.12) for k in range(600)]
        body.set_targets(f"{side}-hand", shape, True)
    return body


def _clocked(step: Callable[[float, float], object], t: float = 0.0) -> Callable[[float], None]:
    """A loop's `step(t, dt)` as a step of dt on a clock of its own, from t."""
    clock = [t]

    def advance(dt: float) -> None:
        step(clock[0], dt)
        clock[0] += dt

    return advance


def _per_step(step: object, n: int, clock: object = time.perf_counter) -> float:
    fn, now = step, clock  # a bound method taking dt; a clock
    t0 = now()  # type: ignore[operator]
    for _ in range(n):
        fn(DT)  # type: ignore[operator]
    return (now() - t0) / n  # type: ignore[operator]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/results/sms.json"))
    args = ap.parse_args()

    body = _busy_avatar()
    for _ in range(50):
        body.step(DT)
    full = [_per_step(body.step, args.steps) for _ in range(args.repeats)]
    cpu = [_per_step(body.step, args.steps, time.process_time) for _ in range(args.repeats)]
    busy = not body.idle

    chain = load_avatar().arm("right")
    q = chain.rest
    t0 = time.perf_counter()
    for _ in range(args.steps):
        chain.fk(q)
        chain.jacobians(q)
    kin = (time.perf_counter() - t0) / args.steps

    limb = Limb(chain, palm_normal, metacarpus_direction)
    limb.set_arm_targets([PositionTarget((0.1, 0.35, 1.3), 0.02, 0.12)] * 3, True, 0.0)
    limb_only = min(_per_step(_clocked(limb.step), args.steps) for _ in range(args.repeats))
    hand = Hands([body.hands["right"]])
    hand_only = min(_per_step(_clocked(hand.step, body.t), args.steps) for _ in range(args.repeats))

    best = min(full)
    figures = {
        "full_avatar_step_us": {"best": best * 1e6, "median": statistics.median(full) * 1e6},
        "full_avatar_step_cpu_us": {"best": min(cpu) * 1e6, "median": statistics.median(cpu) * 1e6},
        "real_time_factor_at_100hz": DT / best,
        "all_chains_busy_to_the_end": busy,
        "limb_step_us": limb_only * 1e6,
        "hand_step_us": hand_only * 1e6,
        "arm_fk_and_jacobians_us": kin * 1e6,
        "goal_full_step_us": 150.0,
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    for key, value in figures.items():
        print(f"{key}: {value:.1f}" if isinstance(value, float) else f"{key}: {value}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2))


if __name__ == "__main__":
    main()
