"""simulate's real-time factor: a 60-second phrase at 100 Hz through the full runtime.

The phrase strings the paper's four signs (examples/thanks.qsl) until its estimate passes
the target length, is compiled, and is performed embedded (RTC, four SMS tasks, pose and
recorder over the inproc bus, virtual clock). In the same run the control loops alone are
stepped for as many ticks (no bus), so the ratio shows what the bus and the tasks cost.
The paper's signs are one-handed (the left arm and hand rest throughout, and cost next
to nothing): a second phrase of the two-handed Greeting (examples/synchro.qsl), as long,
shows the cost with both arms and hands at work. Prints the figures and writes
benchmarks/results/runtime.json.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import platform
import time
from pathlib import Path

import numpy as np

from reactive_gest.avatar import metacarpus_direction, palm_normal
from reactive_gest.compiler.pipeline import prepare
from reactive_gest.control.avatar_sms import AvatarSms
from reactive_gest.control.targets import PositionTarget
from reactive_gest.modules.assembly import simulate

ROOT = Path(__file__).resolve().parents[1]
SIGNS = ("Thank you", "You", "Listen to", "Me")


def phrase(
    seconds: float,
    folder: Path,
    lexicon: str = "thanks.qsl",
    signs: tuple[str, ...] = SIGNS,
    name: str = "long.qsl",
) -> Path:
    """A phrase of `signs` (from the example `lexicon`) repeated until it lasts about
    `seconds`."""
    text0 = (ROOT / "examples" / lexicon).read_text()
    lines, n = [], 0
    while True:
        lines.append(f"  {signs[n % len(signs)]}")
        n += 1
        text = text0 + "\nbegin phrase Long\n" + "\n".join(lines) + "\nend phrase\n"
        path = folder / name
        path.write_text(text)
        score = prepare([str(path)]).score
        assert score is not None
        if score.duration >= seconds:
            return path


def loops_alone(ticks: int, rate: float) -> float:
    """Seconds to step every control loop of the avatar `ticks` times, busy throughout."""
    from reactive_gest.avatar import load_avatar

    avatar = load_avatar()
    sms = AvatarSms(avatar, palm_normal, metacarpus_direction)
    goals = [(0.25, 0.35, 1.3), (-0.25, 0.35, 1.3)]
    start = time.perf_counter()
    for k in range(ticks):
        if k % 80 == 0:
            for side, goal in zip(("right", "left"), goals, strict=True):
                x, y, z = goal
                flip = 1.0 if (k // 80) % 2 else -1.0
                sms.set_targets(f"{side}-arm", [PositionTarget((x, y + 0.1 * flip, z))], False)
        sms.step(1.0 / rate)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument(
        "--general", action="store_true", help="the general barrier protocol, no fast path"
    )
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/runtime.json")
    args = parser.parse_args()

    folder = ROOT / "benchmarks" / "results"
    folder.mkdir(parents=True, exist_ok=True)
    prepared = prepare([str(phrase(args.seconds, folder))])
    assert prepared.score is not None
    start = time.perf_counter()
    cpu = time.process_time()
    fast = not args.general
    motion = asyncio.run(simulate(prepared.score, prepared.avatar, args.rate, fast_path=fast))
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu
    performed = float(motion.t[-1])
    ticks = len(motion.t)
    alone = loops_alone(ticks, args.rate)
    figures = {
        "machine": platform.platform(),
        "python": platform.python_version(),
        "rate_hz": args.rate,
        "fast_path": fast,
        "performed_s": performed,
        "ticks": ticks,
        "wall_s": wall,
        "cpu_s": cpu,
        "real_time_factor": performed / wall,
        "per_tick_us": wall / ticks * 1e6,
        "cpu_per_tick_us": cpu / ticks * 1e6,
        "loops_alone_per_tick_us": alone / ticks * 1e6,
        "runtime_over_loops": wall / alone,
        "targets_reached": sum(e.kind == "reached" for e in motion.events),
        "targets_unreachable": sum(e.kind == "unreachable" for e in motion.events),
        "identical_rerun": None,
    }
    print(
        f"{performed:.1f} s performed in {wall:.2f} s wall ({cpu:.2f} s CPU): "
        f"{figures['real_time_factor']:.1f}x real time, {figures['per_tick_us']:.0f} us/tick wall, "
        f"{figures['cpu_per_tick_us']:.0f} us/tick CPU"
    )
    print(
        f"control loops alone: {figures['loops_alone_per_tick_us']:.0f} us/tick; "
        f"the runtime costs {figures['runtime_over_loops']:.1f}x that"
    )
    again = asyncio.run(simulate(prepared.score, prepared.avatar, args.rate, fast_path=fast))
    figures["identical_rerun"] = bool(np.array_equal(again.q, motion.q))
    print(f"a second run gives identical joint angles: {figures['identical_rerun']}")
    both = prepare([str(phrase(args.seconds, folder, "synchro.qsl", ("Greeting",), "both.qsl"))])
    assert both.score is not None
    start = time.perf_counter()
    two = asyncio.run(simulate(both.score, both.avatar, args.rate, fast_path=fast))
    wall = time.perf_counter() - start
    figures["two_handed"] = {
        "performed_s": float(two.t[-1]),
        "ticks": len(two.t),
        "real_time_factor": float(two.t[-1]) / wall,
        "per_tick_us": wall / len(two.t) * 1e6,
    }
    print(
        f"two-handed phrase ({two.t[-1]:.1f} s): {figures['two_handed']['real_time_factor']:.1f}x "
        f"real time, {figures['two_handed']['per_tick_us']:.0f} us/tick wall"
    )
    args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
