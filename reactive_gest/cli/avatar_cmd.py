"""``reactive-gest avatar``: export the avatar as URDF, or describe its chains and frames."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from ..avatar import Avatar, AvatarError, load_avatar
from ..avatar.model import shipped_urdf_text
from ..avatar.urdf import scaled_urdf


def add_body_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--height", type=float, default=1.75, help="body height in m (1.75)")
    parser.add_argument(
        "--dominant", choices=("right", "left"), default="right", help="dominant hand (right)"
    )
    parser.add_argument(
        "--from", dest="source", type=Path, metavar="URDF", help="avatar file to start from"
    )


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "avatar",
        help="export the avatar as URDF or describe it",
        description="Export the avatar (scaled to a body height) as URDF, or print its "
        "chains, joints, limits and frames.",
    )
    add_body_options(parser)
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--urdf", type=Path, metavar="FILE", help="write the avatar to FILE")
    what.add_argument("--describe", action="store_true", help="print chains, joints and frames")
    parser.set_defaults(run=run)


def load_or_report(args: argparse.Namespace) -> Avatar | None:
    """The avatar the body options name, or None after printing why it cannot be read."""
    try:
        return load_avatar(args.height, args.dominant, args.source)
    except AvatarError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None


def run(args: argparse.Namespace) -> int:
    avatar = load_or_report(args)
    if avatar is None:
        return 1
    if args.describe:
        sys.stdout.write("\n".join(describe(avatar)) + "\n")
        return 0
    text = args.source.read_text(encoding="utf-8") if args.source else shipped_urdf_text()
    name = f"signer_{avatar.height:.2f}m_{avatar.dominant}_handed".replace(".", "_")
    try:
        args.urdf.write_text(scaled_urdf(text, avatar.scale, name), encoding="utf-8")
    except OSError as exc:
        print(f"error: {args.urdf}: cannot write ({exc.strerror})", file=sys.stderr)
        return 1
    print(f"wrote {args.urdf} ({avatar.height:.2f} m, {avatar.dominant}-handed)")
    return 0


def describe(avatar: Avatar) -> list[str]:
    """The avatar as plain-text tables: chains, joints with limits, frames."""
    out = [f"avatar {avatar.source}: height {avatar.height:.3f} m, dominant {avatar.dominant}", ""]
    for side in ("right", "left"):
        arm = avatar.arm(side)
        parts = (
            f"{side} arm: shoulder at {_xyz(arm.shoulder)}",
            f"upper arm {arm.upper_arm_length:.4f} m",
            f"forearm {arm.forearm_length:.4f} m",
            f"wrist-palm {arm.hand_length:.4f} m",
            f"reach {arm.reach:.4f} m",
        )
        out.append(", ".join(parts))
    out += ["", f"{'#':>3}  {'joint':32} {'min deg':>8} {'max deg':>8}  chain / mimic"]
    chains = {i: f"{s} arm" for s in ("right", "left") for i in avatar.arm_indices(s)}
    chains |= {i: f"{s} hand" for s in ("right", "left") for i in avatar.hand_indices(s)}
    for i, name in enumerate(avatar.joint_names):
        lo, hi = math.degrees(avatar.q_min[i]), math.degrees(avatar.q_max[i])
        note = chains.get(i, "")
        m = avatar.mimic.get(name)
        if m is not None:
            note += f" = {m.multiplier:.4g} x {m.source}" + (f" + {m.offset:g}" if m.offset else "")
        out.append(f"{i:>3}  {name:32} {lo:8.1f} {hi:8.1f}  {note}")
    out += ["", f"{'frame':32} {'x':>8} {'y':>8} {'z':>8}   (rest pose, m)"]
    pos = avatar.frame_positions(avatar.rest_q)
    for name, p in zip(avatar.frame_names, pos, strict=True):
        out.append(f"{name:32} {p[0]:8.4f} {p[1]:8.4f} {p[2]:8.4f}")
    return out


def _xyz(v: Any) -> str:
    return "(" + ", ".join(f"{float(c):.4f}" for c in v) + ")"
