"""Camera presets framing the signer's upper body and sign space, and their matrices.

The view is fitted to the avatar's height: the frame spans from the hips to above the
head, and out to where the hands reach, so a 480-pixel frame gives a hand ~90 pixels.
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
    center = np.array([0.0, 0.12, 1.26]) * s
    span = 1.18 * s  # metres seen from top to bottom of the frame
    dist = span / 2 / np.tan(np.radians(FOV_DEG) / 2)
    direction = {
        "front": np.array([0.0, 1.0, 0.0]),
        "three-quarter": np.array([np.sin(np.radians(40)), np.cos(np.radians(40)), 0.18]),
        "side": np.array([1.0, 0.0, 0.0]),
        "top": np.array([0.0, 0.45, 1.0]),
    }[name]
    direction = direction / np.linalg.norm(direction)
    return Camera(center + direction * dist, center, np.array([0.0, 0.0, 1.0]))
