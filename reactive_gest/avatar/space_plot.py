"""A picture of the sign space around the body: front, side and top views of the rest
pose with every ``point(direction, distance)`` of one arm, marked when out of reach."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from ..qsl.ast import SpacePoint
from ..qsl.vocabulary import DISTANCES
from .arm_chain import Side
from .space import SignSpace
from .space_table import DIRECTIONS

_VIEWS = (("front (from +y)", 0, 2), ("side (from +x)", 1, 2), ("top (from +z)", 0, 1))
_COLOURS = {"proximal": "#1b9e77", "medial": "#7570b3", "distal": "#d95f02", "extended": "#e7298a"}


def _skeleton(space: SignSpace) -> list[tuple[str, str]]:
    bones = [("chest", "chin"), ("chin", "top_head"), ("left_shoulder", "right_shoulder")]
    for side in ("left", "right"):
        bones += [(f"{side}_shoulder", f"{side}_elbow"), (f"{side}_elbow", f"{side}_wrist"),
                  (f"{side}_wrist", f"{side}_palm")]  # fmt: skip
        bones += [(f"{side}_palm", f"{side}_{f}_tip") for f in ("thumb", "index", "little")]
    return bones


def plot_space(space: SignSpace, path: Path, side: Side) -> None:
    """Write the picture to ``path`` (PNG)."""
    avatar = space.avatar
    pos = avatar.frame_positions(np.asarray(avatar.rest_q))
    at = {name: pos[i] for i, name in enumerate(avatar.frame_names)}
    fig, axes = plt.subplots(1, 3, figsize=(15, 6.6))
    points = {d: [space.resolve(SpacePoint(direction, d), side) for direction in DIRECTIONS]
              for d in DISTANCES}  # fmt: skip
    for ax, (title, i, j) in zip(axes, _VIEWS, strict=True):
        if "torso" in avatar.boxes:
            centre, size = at["torso"], avatar.boxes["torso"]
            ax.add_patch(Rectangle((centre[i] - size[i] / 2, centre[j] - size[j] / 2),
                                   size[i], size[j], fill=False, color="0.6", lw=1))  # fmt: skip
        for a, b in _skeleton(space):
            ax.plot([at[a][i], at[b][i]], [at[a][j], at[b][j]], color="0.35", lw=2)
        locs = avatar.locations
        ax.scatter(locs[:, i], locs[:, j], s=10, color="black", zorder=3)
        o = space.origin
        ax.scatter([o[i]], [o[j]], marker="+", s=120, color="black", zorder=4)
        for distance, resolved in points.items():
            ok = np.array([r.position for r in resolved if r.reachable])
            out = np.array([r.position for r in resolved if not r.reachable])
            colour = _COLOURS[distance]
            if len(ok):
                ax.scatter(ok[:, i], ok[:, j], s=22, color=colour, label=distance, zorder=2)
            if len(out):
                ax.scatter(out[:, i], out[:, j], s=30, facecolors="none", edgecolors=colour,
                           label=f"{distance}, out of reach", zorder=2)  # fmt: skip
        ax.set_title(title)
        ax.set_xlabel("xyz"[i] + " (m)")
        ax.set_ylabel("xyz"[j] + " (m)")
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=8, frameon=False, fontsize=9)
    fig.suptitle(
        f"Sign space of the {avatar.height:.2f} m avatar, {side} arm acting "
        f"(reach {avatar.arm(side).reach:.3f} m; + = sign-space origin, dots = body locations)"
    )
    fig.tight_layout(rect=(0, 0.07, 1, 0.95))
    fig.savefig(path, dpi=90)
    plt.close(fig)
