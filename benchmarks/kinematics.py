"""How fast the avatar's kinematics run: one arm's hand pose + both Jacobians, the same
batched over many arms, the whole body's frames, and the slower queries built on them.

Prints the figures and writes them as JSON (``--out``, default
benchmarks/results/kinematics.json). Goals (issue 3): at most 15 us for one arm's
FK + Jacobians, at most 2 us per arm batched at 100 arms.
"""

from __future__ import annotations

import argparse
import json
import platform
import timeit
from collections.abc import Callable
from pathlib import Path

import numpy as np

from reactive_gest.avatar import SignSpace, load_avatar, orientation_target, wrist_angles_for
from reactive_gest.avatar.hand import hand_angles
from reactive_gest.qsl.ast import Configuration, Direction, Modifier, Orientation, SpacePoint


def per_call(fn: Callable[[], object], number: int, repeats: int) -> float:
    """Best-of-``repeats`` seconds per call."""
    return min(timeit.repeat(fn, number=number, repeat=repeats)) / number


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--arms", type=int, default=100, help="batch size (100)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/kinematics.json"))
    args = parser.parse_args()

    avatar = load_avatar()
    arm = avatar.arm("right")
    rng = np.random.default_rng(0)
    q = rng.uniform(arm.lower, arm.upper)
    batch = rng.uniform(arm.lower, arm.upper, size=(args.arms, 7))
    body = np.array(avatar.rest_q)
    space = SignSpace(avatar)
    fig: dict[str, float] = {}
    fig["single_fk_us"] = per_call(lambda: arm.fk(q), 20_000, args.repeats) * 1e6
    fig["single_fk_jacobians_us"] = per_call(lambda: arm.kinematics(q), 20_000, args.repeats) * 1e6
    fig["batch_fk_jacobians_us_per_arm"] = (
        per_call(lambda: arm.kinematics_batch(batch), 500, args.repeats) * 1e6 / args.arms
    )
    fig["batch_fk_us_per_arm"] = (
        per_call(lambda: arm.fk_batch(batch), 500, args.repeats) * 1e6 / args.arms
    )
    fig["body_frames_us"] = per_call(lambda: avatar.frame_positions(body), 500, args.repeats) * 1e6
    fig["body_frames_batch_us_per_pose"] = (
        per_call(lambda: avatar.frame_positions(np.repeat(body[None], 100, 0)), 20, args.repeats)
        * 1e6 / 100
    )  # fmt: skip
    config = Configuration("fist", (Modifier("f-spread", ("index", "middle")),))
    fig["hand_angles_us"] = per_call(lambda: hand_angles(config, "right"), 2000, 3) * 1e6
    palm, meta = orientation_target(Orientation(Direction(vertical="down"), Direction("right")))
    fig["wrist_angles_ms"] = per_call(lambda: wrist_angles_for(arm, q, palm, meta), 20, 3) * 1e3
    near = SpacePoint(Direction("right", "forward"), "medial")
    far = SpacePoint(Direction("left"), "extended")
    fig["reach_query_reachable_ms"] = (
        per_call(lambda: space.query("right", space.target(near, "right")), 20, 3) * 1e3
    )
    fig["reach_query_out_of_reach_ms"] = (
        per_call(lambda: space.query("right", space.target(far, "right")), 5, 3) * 1e3
    )
    for name, value in fig.items():
        print(f"{name:34} {value:10.2f}")
    goals = fig["single_fk_jacobians_us"] <= 15.0 and fig["batch_fk_jacobians_us_per_arm"] <= 2.0
    print("goals (15 us single, 2 us/arm batched):", "met" if goals else "NOT met")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    record = {"python": platform.python_version(), "machine": platform.machine(), **fig}
    args.out.write_text(json.dumps(record, indent=2) + "\n")


if __name__ == "__main__":
    main()
