"""The movement primitives as paths: from the QSL points of a primitive to via points.

Pure geometry on 3-vectors (metres, body frame). Each primitive returns the points the
hand must pass through, in order, and whether they flow into each other (coarticulated,
smooth) or are taken one by one (the hand settles, corners are sharp). See
docs/compiler.md for the table of defaults.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..score.model import Side

Points = NDArray[np.float64]

#: Via points per full turn of an ellipse or a spiral: enough for a smooth closed path.
POINTS_PER_TURN = 12


@dataclass(frozen=True)
class Path:
    """Via points of one primitive (N, 3) and whether the hand flows through them."""

    points: Points
    coarticulated: bool


def pointing(target: Points) -> Path:
    return Path(np.asarray([target], dtype=np.float64), coarticulated=False)


def straight_line(start: Points, end: Points) -> Path:
    """The hand goes to `start`, then draws the line to `end`."""
    return Path(np.stack([start, end]), coarticulated=False)


def curve(start: Points, middle: Points, end: Points) -> Path:
    """Through `middle` without stopping."""
    return Path(np.stack([start, middle, end]), coarticulated=True)


def ellipse(corners: Sequence[Points]) -> Path:
    """The ellipse inscribed in the quadrilateral of the four points, once round.

    The ellipse runs through the midpoints of the four sides (they form a parallelogram
    around the corners' centroid, so it exists for any quadrilateral); when the
    quadrilateral is a parallelogram it touches each side at its midpoint. The path
    starts at the ellipse point nearest the first corner and turns in the order of the
    corners.
    """
    quad = np.asarray(corners, dtype=np.float64)
    mids = (quad + np.roll(quad, -1, axis=0)) / 2.0
    centre = mids.mean(axis=0)
    u = (mids[0] - mids[2]) / 2.0
    v = (mids[1] - mids[3]) / 2.0
    angles = np.linspace(0.0, 2.0 * math.pi, 512, endpoint=False)
    ring = centre + np.outer(np.cos(angles), u) + np.outer(np.sin(angles), v)
    first = angles[int(np.argmin(np.linalg.norm(ring - quad[0], axis=1)))]
    theta = first + np.linspace(0.0, 2.0 * math.pi, POINTS_PER_TURN + 1)
    points = centre + np.outer(np.cos(theta), u) + np.outer(np.sin(theta), v)
    return Path(points, coarticulated=True)


def _oscillation(start: Points, middle: Points, end: Points, periods: int) -> Points:
    """start, middle, end, middle, start, ...: `periods` sweeps over the three points."""
    points = [start]
    for k in range(periods):
        points += [middle, end] if k % 2 == 0 else [middle, start]
    return np.stack(points)


def wave(start: Points, middle: Points, end: Points, periods: int) -> Path:
    """A smooth back-and-forth sweep: each period passes the three points."""
    return Path(_oscillation(start, middle, end, periods), coarticulated=True)


def zigzag(start: Points, middle: Points, end: Points, periods: int) -> Path:
    """The same sweep with sharp corners: the hand settles at every point."""
    return Path(_oscillation(start, middle, end, periods), coarticulated=False)


def spiral(start: Points, centre: Points, end: Points, turns: int, side: Side) -> Path:
    """A planar spiral around `centre`, winding `turns` times from `start` to `end`.

    The plane is that of the three points, and the spiral turns from the start towards
    the end the short way round. When the points are in line, the plane is the frontal
    one (or the nearest plane holding them) and the spiral turns clockwise as the signer
    sees it for the right arm, counterclockwise for the left: the two arms' spirals are
    mirror images, as the rest of a gesture is. The radius goes steadily from the start's
    distance to the centre to the end's.
    """
    a, b = start - centre, end - centre
    r0, r1 = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    normal = np.cross(a, b)
    if np.linalg.norm(normal) < 1e-9 * max(r0 * r1, 1e-12):
        normal = _facing_normal(a if r0 >= r1 else b)
        if side == "left":  # a turn's sense is mirrored with the arm
            normal = -normal
    normal /= np.linalg.norm(normal)
    e1 = a if r0 > 1e-9 else (b if r1 > 1e-9 else _any_perpendicular(normal))
    e1 = e1 - normal * float(e1 @ normal)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    bend = math.atan2(float(b @ e2), float(b @ e1)) if r1 > 1e-9 else 0.0
    if bend < 0.0:
        bend += 2.0 * math.pi
    total = 2.0 * math.pi * turns + bend
    count = max(2, math.ceil(POINTS_PER_TURN * total / (2.0 * math.pi)))
    s = np.linspace(0.0, 1.0, count + 1)
    radius = r0 + (r1 - r0) * s
    theta = total * s
    rim = np.outer(np.cos(theta), e1) + np.outer(np.sin(theta), e2)
    points = centre + radius[:, None] * rim
    points[0], points[-1] = start, end
    return Path(points, coarticulated=True)


def _facing_normal(radius: Points) -> Points:
    """The normal of the plane that holds `radius` and is closest to the frontal plane."""
    length = float(np.linalg.norm(radius))
    if length < 1e-12:
        return np.array([0.0, 1.0, 0.0])
    r = radius / length
    for axis in (np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])):
        n = axis - r * float(r @ axis)
        if np.linalg.norm(n) > 1e-6:
            out: Points = n / np.linalg.norm(n)
            return out
    return np.array([1.0, 0.0, 0.0])


def _any_perpendicular(normal: Points) -> Points:
    seed = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    out: Points = np.cross(normal, seed)
    return out
