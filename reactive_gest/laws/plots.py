"""PNG plots of the laws experiments, in the spirit of the paper's Figures 16 to 19."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .measures import curvature_radius, fitts_index, speed


def _fitts(r: dict[str, Any], path: Path) -> None:
    f = r["fitts"]
    done = [s for s in f["samples"] if s["time"] is not None]
    ids = fitts_index(
        np.array([s["distance"] for s in done]), np.array([s["accuracy"] for s in done])
    )
    times = np.array([s["time"] for s in done])
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.scatter(ids, times, s=12, label="SMS movements")
    x = np.linspace(ids.min(), ids.max(), 10)
    fit = f["fit"]
    label = f"T = {fit['a']:.3f} + {fit['b']:.3f} log2(2D/W), r = {fit['r']:.3f}"
    ax.plot(x, fit["a"] + fit["b"] * x, "k-", label=label)
    ax.set_xlabel("log2(2D/W) (bits)")
    ax.set_ylabel("movement time T (s)")
    ax.set_title("Fitts' law, pointing with the arm SMS")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _profiles(r: dict[str, Any], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(5, 4))
    for s in r["fitts"]["samples"]:
        if s["time"] is None:
            continue
        t, x = np.array(s["t"]), np.array(s["palm"])
        keep = t <= s["time"] + 1e-9
        v = speed(t, x)[keep]
        ax.plot(t[keep] / s["time"], v / v.max(), color="tab:blue", alpha=0.15, lw=0.8)
    tau = np.linspace(0, 1, 200)
    mj = 30 * tau**2 - 60 * tau**3 + 30 * tau**4
    ax.plot(tau, mj / mj.max(), "k--", lw=2, label="minimum jerk")
    ax.set_xlabel("time / movement time")
    ax.set_ylabel("speed / peak speed")
    ax.set_title("Pointing speed profiles (every D, W, direction)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _power(r: dict[str, Any], path: Path) -> None:
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 4))
    for e in r["power_law"]["ellipses"]:
        t, x = np.array(e["samples"]["t"]), np.array(e["samples"]["palm"])
        used = np.array(e["samples"]["used"])
        v, rad = speed(t, x)[used], curvature_radius(t, x)[used]
        label = f"a={e['semi_major']:.2f} b/a={e['ratio']:.1f}: beta={e['fit']['beta']:.3f}"
        ax.loglog(rad, v, ".", ms=2, label=label)
        bx.plot(x[:, 0], x[:, 2], lw=0.8)
    ax.set_xlabel("radius of curvature R (m)")
    ax.set_ylabel("speed V (m/s)")
    ax.set_title("V = K R^beta on ellipses (middle laps)")
    ax.legend(fontsize=6)
    bx.set_aspect("equal")
    bx.set_xlabel("x (m)")
    bx.set_ylabel("z (m)")
    bx.set_title("palm paths, frontal plane")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _coarticulation(r: dict[str, Any], path: Path) -> None:
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 4))
    for key, label in (("with", "coarticulated"), ("without", "one by one")):
        run = r["coarticulation"][key]
        t, x = np.array(run["samples"]["t"]), np.array(run["samples"]["palm"])
        ax.plot(t, speed(t, x), label=label)
        bx.plot(x[:, 0], x[:, 2], label=label)
    targets = np.array(r["coarticulation"]["with"]["targets"])
    bx.plot(targets[:, 0], targets[:, 2], "k+", ms=10, label="targets")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("palm speed (m/s)")
    ax.legend(fontsize=8)
    bx.set_aspect("equal")
    bx.set_xlabel("x (m)")
    bx.set_ylabel("z (m)")
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


PLOTS = {
    "fitts.png": _fitts,
    "pointing_profiles.png": _profiles,
    "power_law.png": _power,
    "coarticulation.png": _coarticulation,
}


def write_plots(results: dict[str, Any], out: Path) -> list[Path]:
    paths = []
    for name, draw in PLOTS.items():
        draw(results, out / name)
        paths.append(out / name)
    return paths
