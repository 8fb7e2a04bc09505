"""Camera presets framing the signer's upper body and sign space, their matrices, and a
camera fitted to what a motion shows.

A preset is fitted to the avatar's height: the frame spans from below the hands at rest
(with room for a caption at the foot) to above the head, so a 480-pixel frame gives a
hand about 90 pixels. `fit` moves a camera along its line of sight and across so that
given points (every joint of a whole motion) land inside the image.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Arr = NDArray[np.float64]
CameraName = Literal["front", "three-quarter", "side", "top"]
CAMERAS: tuple[CameraName, ...] = ("front", "three-quarter", "side", "top")
FOV_DEG = 30.0


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: where it is, what it looks at, which way is up, vertical fov."""

    eye: Arr
    center: Arr
    up: Arr
    fov_deg: float = FOV_DEG

    def extrinsic(self) -> Arr:
        """World-to-camera 4x4 (camera x right, y down, z forward)."""
        f = self.center - self.eye
        f = f / np.linalg.norm(f)
        r = np.cross(f, self.up)
        r = r / np.linalg.norm(r)
        d = np.cross(f, r)
        rot = np.stack([r, d, f])
        out = np.eye(4)
        out[:3, :3] = rot
        out[:3, 3] = -rot @ self.eye
        return out

    def focal(self, height: int) -> float:
        """Focal length in pixels for an image ``height`` pixels high."""
        return float(height / 2 / np.tan(np.radians(self.fov_deg) / 2))

    def project(self, points: Arr, width: int, height: int) -> Arr:
        """Pixel coordinates (N, 2) of world points (N, 3): x right, y down."""
        e = self.extrinsic()
        c = points @ e[:3, :3].T + e[:3, 3]
        f = self.focal(height)
        return np.column_stack(
            [f * c[:, 0] / c[:, 2] + width / 2, f * c[:, 1] / c[:, 2] + height / 2]
        )


def preset(name: str, height: float = 1.75) -> Camera:
    """One of CAMERAS for a signer ``height`` metres tall (the avatar frame: +y is front)."""
    if name not in CAMERAS:
        raise ValueError(f"unknown camera {name!r}: expected one of {', '.join(CAMERAS)}")
    s = height / 1.75
    # from 0.53 m to 1.81 m at the centre's depth: the fingertips at rest (0.69 m, nearer
    # the camera in the side views) above a caption band, the top of the head (1.75 m)
    center = np.array([0.0, 0.12, 1.17]) * s
    span = 1.28 * s  # metres seen from top to bottom of the frame
    dist = span / 2 / np.tan(np.radians(FOV_DEG) / 2)
    direction = {
        "front": np.array([0.0, 1.0, 0.0]),
        "three-quarter": np.array([np.sin(np.radians(40)), np.cos(np.radians(40)), 0.18]),
        "side": np.array([1.0, 0.0, 0.0]),
        "top": np.array([0.0, 0.45, 1.0]),
    }[name]
    direction = direction / np.linalg.norm(direction)
    return Camera(center + direction * dist, center, np.array([0.0, 0.0, 1.0]))


#: The room (m, for a 1.75 m signer) kept around each fitted point: the mesh's thickness.
PAD = 0.045
#: The image's edge kept clear (a fraction of its height).
MARGIN = 0.03
#: The nearest a fitted camera comes to any point, and to the centre it looks at (m).
NEAR = 0.05


def fit(camera: Camera, points: Arr, width: int, height: int, bottom: int = 0,
        scale: float = 1.0) -> Camera:  # fmt: skip
    """``camera`` looking the same way, moved so that every point (N, 3) lands inside the
    image (``bottom`` pixels at its foot left to a caption), as near as that allows.

    For a distance D from the centre of view and a shift s across the view, a point at
    (a_r, a_u, a_d) in the camera's right, up and backward axes projects inside when
    |a_r - s_r| <= t_x (D - a_d) and -t_lo (D - a_d) <= a_u - s_u <= t_hi (D - a_d): for
    each D the shifts that work are an interval (empty below the nearest D that works),
    so the nearest distance is found by bisection, then the shift centred."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if not len(pts):
        return camera
    back = camera.eye - camera.center
    back /= np.linalg.norm(back)
    right = np.cross(camera.up, back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    rel = pts - camera.center
    a_r, a_u, a_d = rel @ right, rel @ up, rel @ back
    f = camera.focal(height)
    m = MARGIN * height
    t_x = (width / 2 - m) / f
    t_hi, t_lo = (height / 2 - m) / f, (height / 2 - bottom - m) / f
    pad = PAD * scale

    def shifts(d: float) -> tuple[float, float, float, float]:
        depth = d - a_d - pad
        lo_r = float(np.max(a_r + pad - t_x * depth))
        hi_r = float(np.min(a_r - pad + t_x * depth))
        lo_u = float(np.max(a_u + pad - t_hi * depth))
        hi_u = float(np.min(a_u - pad + t_lo * depth))
        return lo_r, hi_r, lo_u, hi_u

    def fits(d: float) -> bool:
        lo_r, hi_r, lo_u, hi_u = shifts(d)
        in_front = d >= NEAR and float(np.min(d - a_d)) >= max(pad * 2, NEAR)
        return in_front and lo_r <= hi_r and lo_u <= hi_u

    near, far = 0.0, float(np.linalg.norm(camera.eye - camera.center))
    while not fits(far):
        far *= 2.0
    for _ in range(60):
        mid = (near + far) / 2
        near, far = (near, mid) if fits(mid) else (mid, far)
    lo_r, hi_r, lo_u, hi_u = shifts(far)
    center = camera.center + right * (lo_r + hi_r) / 2 + up * (lo_u + hi_u) / 2
    return Camera(center + back * far, center, camera.up, camera.fov_deg)
