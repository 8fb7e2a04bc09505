"""The researcher's pictures of a Motion (compare with the paper's Figures 16 to 19).

Left: each hand's palm speed over time, with the description timeline under it (one bar
per named part, from its ``started`` to its ``ended`` event, nested parts lower). Right:
the palms' paths in 3-D, in the avatar frame.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import NDArray

from ..motion import Motion
from .captions import named_spans

Arr = NDArray[np.float64]
COLOURS = {"left": "tab:orange", "right": "tab:red"}
MAX_BARS = 60


def palm_speed(motion: Motion, side: str) -> Arr:
    """Palm speed (m/s) per tick, by central differences."""
    p = motion.point(f"{side}_palm")
    if motion.frames < 2:
        return np.zeros(motion.frames)
    return np.asarray(np.linalg.norm(np.gradient(p, motion.t, axis=0), axis=1))


def timeline(motion: Motion) -> list[tuple[str, float, float, int]]:
    """(id, start, end, depth) of the named parts, at most MAX_BARS of them."""
    return named_spans(motion.events, float(motion.t[-1]))[:MAX_BARS]


def plot_motion(motion: Motion, out: Path | str, dpi: int = 110) -> None:
    """Write the speed profiles, timeline and 3-D hand paths of ``motion`` as a PNG."""
    fig = plt.figure(figsize=(13, 6.5), dpi=dpi)
    grid = fig.add_gridspec(2, 2, width_ratios=(1.5, 1), height_ratios=(2.2, 1), hspace=0.08)
    speed = fig.add_subplot(grid[0, 0])
    bars = fig.add_subplot(grid[1, 0], sharex=speed)
    space = fig.add_subplot(grid[:, 1], projection="3d")
    for side in ("left", "right"):
        speed.plot(motion.t, palm_speed(motion, side), color=COLOURS[side], label=f"{side} hand")
        p = motion.point(f"{side}_palm")
        space.plot(p[:, 0], p[:, 1], p[:, 2], color=COLOURS[side], label=f"{side} hand")
        space.scatter(*p[0], color=COLOURS[side], marker="o", s=12)
    speed.set_ylabel("palm speed (m/s)")
    speed.legend(loc="upper right")
    speed.grid(alpha=0.3)
    speed.set_title(Path(motion.source).name)
    plt.setp(speed.get_xticklabels(), visible=False)
    items = timeline(motion)
    depth = max((b[3] for b in items), default=0) + 1
    for name, start, end, k in items:
        bars.barh(-k, max(end - start, 1e-3), left=start, height=0.8, color=f"C{k % 10}",
                  alpha=0.45, edgecolor="black", linewidth=0.5)  # fmt: skip
        bars.text(start + 0.01, -k, name, va="center", fontsize=8, clip_on=True)
    bars.set_ylim(-depth + 0.4, 0.6)
    bars.set_yticks([])
    bars.set_xlabel("time (s)")
    bars.set_xlim(float(motion.t[0]), float(motion.t[-1]))
    space.set_xlabel("x (m, right)")
    space.set_ylabel("y (m, front)")
    space.set_zlabel("z (m, up)")
    space.set_title("palm paths")
    _equal_axes(space, np.concatenate([motion.point(f"{s}_palm") for s in ("left", "right")]))
    fig.savefig(out)
    plt.close(fig)


def _equal_axes(ax: object, points: Arr) -> None:
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 0.05)
    for name, c in zip("xyz", centre, strict=True):
        getattr(ax, f"set_{name}lim")(c - half, c + half)
