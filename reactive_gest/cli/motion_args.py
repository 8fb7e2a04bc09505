"""What the commands that read a motion file share: the argument and a guarded read."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the visualizer is imported only by the commands that use it
    from ..motion import Motion


def add_motion(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("motion", type=Path, metavar="MOTION.npz", help="a motion file")


def load_motion(path: Path) -> Motion | None:
    """The motion, or None after printing why it cannot be read."""
    from ..motion import MotionFileError, read_motion

    try:
        return read_motion(path)
    except MotionFileError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None


def fail(message: str) -> int:
    print(f"error: {message}", file=sys.stderr)
    return 1
