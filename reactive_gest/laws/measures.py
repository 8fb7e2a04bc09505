"""Kinematic measures on sampled paths: speed, curvature, jerk, and the fits of the laws.

Pure functions on arrays; the experiments sample the SMS under a virtual clock and pass
the samples here, and laws.json keeps those samples so anyone can refit them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def speed(t: Array, x: Array) -> Array:
    """Tangential speed (m/s) of positions x (N, 3) sampled at times t (N,)."""
    return np.asarray(np.linalg.norm(np.gradient(x, t, axis=0), axis=1), dtype=np.float64)


def curvature_radius(t: Array, x: Array) -> Array:
    """Radius of curvature R = |v|^3 / |v x a| (m); inf where the path is straight."""
    v = np.gradient(x, t, axis=0)
    a = np.gradient(v, t, axis=0)
    cross = np.linalg.norm(np.cross(v, a), axis=1)
    s = np.linalg.norm(v, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(cross > 1e-12, s**3 / cross, np.inf)
    return np.asarray(r, dtype=np.float64)


def path_length(x: Array) -> float:
    return float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum())


def squared_jerk(t: Array, x: Array) -> float:
    """Integral of |d3x/dt3|^2 over the samples (m^2/s^5)."""
    v = np.gradient(x, t, axis=0)
    a = np.gradient(v, t, axis=0)
    j = np.gradient(a, t, axis=0)
    return float(np.trapezoid(np.einsum("ij,ij->i", j, j), t))


@dataclass(frozen=True)
class LineFit:
    """y = intercept + slope * x, with the correlation r of x and y."""

    intercept: float
    slope: float
    r: float


def line_fit(x: Array, y: Array) -> LineFit:
    slope, intercept = np.polyfit(x, y, 1)
    r = float(np.corrcoef(x, y)[0, 1])
    return LineFit(float(intercept), float(slope), r)


def fitts_index(distance: Array, accuracy: Array) -> Array:
    """Index of difficulty log2(2D/W) (bits), W the accuracy radius."""
    return np.asarray(np.log2(2.0 * distance / accuracy), dtype=np.float64)


@dataclass(frozen=True)
class ProfileMetrics:
    """A speed profile against minimum jerk: correlation, time to peak / duration, peak/mean."""

    correlation: float
    time_to_peak: float
    peak_over_mean: float


def profile_metrics(t: Array, v: Array, duration: float) -> ProfileMetrics:
    """Metrics of speeds v at times t (from movement start) over [0, duration]."""
    keep = t <= duration + 1e-9
    tau = t[keep] / duration
    vv = v[keep]
    mj = 30 * tau**2 - 60 * tau**3 + 30 * tau**4
    corr = float(np.corrcoef(vv, mj)[0, 1])
    peak = float(tau[int(np.argmax(vv))])
    mean = float(np.trapezoid(vv, tau))
    return ProfileMetrics(corr, peak, float(vv.max()) / mean if mean > 0 else math.inf)


@dataclass(frozen=True)
class PowerFit:
    """V = K R^beta by least squares on log V against log R."""

    beta: float
    k: float
    r2: float
    samples: int


def power_law_fit(v: Array, r: Array) -> PowerFit:
    fit = line_fit(np.log(r), np.log(v))
    return PowerFit(fit.slope, math.exp(fit.intercept), fit.r * fit.r, len(v))


def constant_speed_copy(t: Array, x: Array) -> tuple[Array, Array]:
    """The same path re-timed at constant speed over the same duration (negative control)."""
    s = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))))
    target = np.linspace(0.0, s[-1], len(t))
    xc = np.column_stack([np.interp(target, s, x[:, k]) for k in range(3)])
    tc = np.linspace(t[0], t[-1], len(t))
    return tc, xc
