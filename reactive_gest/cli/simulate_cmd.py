"""``reactive-gest simulate``: perform through the full runtime, offline, to a motion file."""

from __future__ import annotations

import argparse
import asyncio
import sys
from pathlib import Path
from typing import Any

from ..runtime.clock import MAX_RATE_HZ, MIN_RATE_HZ
from .bml_args import add_bml_args, is_bml, perform_bml_files
from .performing import add_performance_args, prepare_from


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "simulate",
        help="perform offline to a motion file",
        description="Run what FILE performs (QSL or a .score file, or BML blocks) through the "
        "RTC, the SMS tasks and the bus under the virtual clock, and write the motion "
        "(docs/motion-file.md; .bvh writes a BVH file).",
    )
    add_performance_args(parser)
    add_bml_args(parser)
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ", help="ticks per second")
    parser.add_argument("-o", "--output", required=True, metavar="OUT", help=".npz or .bvh file")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if not MIN_RATE_HZ <= args.rate <= MAX_RATE_HZ:
        print(f"error: --rate must be {MIN_RATE_HZ:g} to {MAX_RATE_HZ:g} Hz", file=sys.stderr)
        return 2
    out = Path(args.output)
    if out.suffix not in (".npz", ".bvh"):
        print(f"error: {out}: the output must end in .npz or .bvh", file=sys.stderr)
        return 2
    from ..motion import Motion, write_motion

    motion: Motion
    if is_bml(args.files):
        performed = perform_bml_files(args)
        if performed is None:
            return 1
        motion = performed.motion
    else:
        from ..modules.assembly import simulate

        prepared = prepare_from(args)
        if prepared is None or prepared.score is None:
            return 1
        motion = asyncio.run(simulate(prepared.score, prepared.avatar, args.rate))
    if out.suffix == ".bvh":
        from ..visualizer.bvh import write_bvh

        write_bvh(out, motion)
    else:
        write_motion(out, motion)
    reached = sum(e.kind == "reached" for e in motion.events)
    missed = sum(e.kind == "unreachable" for e in motion.events)
    print(
        f"wrote {out}: {len(motion.t)} frames, {motion.t[-1]:.2f} s, "
        f"{reached} targets reached, {missed} out of reach"
    )
    return 0
