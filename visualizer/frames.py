"""Frames of a Motion: the character posed at chosen times, with trail, targets, caption.

This is the one drawing path that the video, the contact sheet and the frame folder
share; the live viewer uses the same Scene with a visible window.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import Avatar, load_avatar

from ..motion import Motion, MotionFileError
from .camera import Camera, fit, preset
from .captions import caption_at, caption_band, draw_caption
from .character import Character
from .renderer import Renderer, shared_renderer

Arr = NDArray[np.float64]
Image = NDArray[np.uint8]
TRAIL_SECONDS = 1.0
TRAIL_COLOURS = {"left": (0.85, 0.45, 0.1), "right": (0.8, 0.1, 0.35)}
TARGET_COLOUR = (0.1, 0.6, 0.3)


@dataclass(frozen=True)
class TargetSphere:
    """A target drawn as a wire sphere while it is current: centre, accuracy radius, times."""

    center: tuple[float, float, float]
    radius: float
    start: float
    end: float


@dataclass(frozen=True)
class FrameOptions:
    """How frames look: size in pixels, camera preset, and which overlays to draw."""

    width: int = 640
    height: int = 480
    camera: str = "front"
    trail: bool = True
    captions: bool = True
    targets: Sequence[TargetSphere] = field(default=())


def avatar_for(motion: Motion) -> Avatar:
    """The avatar a motion was performed with; its joints must be the file's joints."""
    avatar = load_avatar(motion.height, "left" if motion.dominant == "left" else "right")
    if tuple(avatar.joint_names) != motion.joint_names:
        raise MotionFileError(
            f"{motion.source}: its joint_names do not match the avatar's "
            f"({len(motion.joint_names)} in the file, {len(avatar.joint_names)} in the avatar)"
        )
    return avatar


def sample_q(motion: Motion, times: Arr) -> Arr:
    """Joint angles at ``times`` (linear between ticks, held at the ends)."""
    return np.stack(
        [np.interp(times, motion.t, motion.q[:, j]) for j in range(motion.q.shape[1])], 1
    )


def frame_times(motion: Motion, fps: float) -> Arr:
    """One time per video frame, from the first tick to the last inclusive."""
    if not (0 < fps <= 240):
        raise ValueError(f"--fps {fps} is outside (0, 240]")
    count = int(np.floor(motion.duration * fps + 1e-9)) + 1
    return np.asarray(motion.t[0] + np.arange(count) / fps, dtype=np.float64)


#: Points of the motion file that are not drawn (the root at the floor, a reference point).
_UNDRAWN = ("base", "sign_space_origin")
#: At most this many ticks are looked at to fit the camera (evenly spread).
_FIT_TICKS = 2000


def motion_camera(motion: Motion, options: FrameOptions) -> Camera:
    """The options' camera preset, fitted to every drawn point of the whole motion (hands
    included) and to the caption band at the foot, when there are captions."""
    keep = [k for k, name in enumerate(motion.point_names) if name not in _UNDRAWN]
    ticks = np.unique(np.linspace(0, max(motion.frames - 1, 0), _FIT_TICKS).astype(int))
    points = motion.points[ticks][:, keep].reshape(-1, 3)
    bottom = caption_band(options.height) if options.captions else 0
    start = preset(options.camera, motion.height)
    scale = motion.height / 1.75
    return fit(start, points, options.width, options.height, bottom, scale)


class Scene:
    """The character of one avatar in one renderer; draws frames from frame positions,
    through ``camera`` (the options' preset unless given)."""

    def __init__(
        self,
        avatar: Avatar,
        options: FrameOptions,
        renderer: Renderer | None = None,
        camera: Camera | None = None,
    ) -> None:
        self.avatar, self.options = avatar, options
        self.character = Character(avatar)
        self.renderer = renderer or shared_renderer(options.width, options.height)
        self.camera = camera or preset(options.camera, avatar.height)
        self.renderer.set_camera(self.camera)

    def draw(
        self,
        rot: Arr,
        pos: Arr,
        trail: dict[str, Arr] | None = None,
        targets: Sequence[TargetSphere] = (),
        caption: str = "",
    ) -> Image:
        """One frame: the frames' rotations (P, 3, 3) and positions (P, 3); trail: per side
        the palm's recent path (K, 3)."""
        ch = self.character
        self.renderer.set_mesh(ch.pose(rot, pos), ch.triangles, ch.colors)
        self.renderer.set_lines(*self._overlay(trail, targets))
        image = self.renderer.capture()
        return draw_caption(image, caption) if caption else image

    def _overlay(
        self, trail: dict[str, Arr] | None, targets: Sequence[TargetSphere]
    ) -> tuple[Arr, NDArray[np.int64], Arr]:
        pts: list[Arr] = []
        segs: list[NDArray[np.int64]] = []
        cols: list[Arr] = []
        base = 0
        for side, path in (trail or {}).items():
            k = len(path)
            if k >= 2:
                pts.append(path)
                segs.append(base + np.column_stack([np.arange(k - 1), np.arange(1, k)]))
                fade = np.linspace(0.75, 0.0, k - 1)[:, None]
                cols.append(np.array(TRAIL_COLOURS.get(side, (0.5, 0.5, 0.5))) * (1 - fade) + fade)
                base += k
        for target in targets:
            ring = _wire_sphere(np.array(target.center), target.radius)
            k = len(ring)
            pts.append(ring)
            idx = np.arange(k).reshape(3, -1)
            segs.append(base + np.concatenate(
                [np.column_stack([r, np.roll(r, -1)]) for r in idx]))  # fmt: skip
            cols.append(np.tile(TARGET_COLOUR, (k, 1)))
            base += k
        if not pts:
            return np.zeros((0, 3)), np.zeros((0, 2), dtype=np.int64), np.zeros((0, 3))
        return np.concatenate(pts), np.concatenate(segs), np.concatenate(cols)


def _wire_sphere(center: Arr, radius: float, n: int = 32) -> Arr:
    """Three great circles (3n points, one circle after another)."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    c, s, z = np.cos(a), np.sin(a), np.zeros(n)
    rings = [np.column_stack(x) for x in ((c, s, z), (c, z, s), (z, c, s))]
    return np.concatenate(rings) * radius + center


def palm_trails(motion: Motion, t: float, samples: int = 24) -> dict[str, Arr]:
    """Per side, the palm's path over the last TRAIL_SECONDS before ``t``, oldest first."""
    times = np.linspace(max(float(motion.t[0]), t - TRAIL_SECONDS), t, samples)
    out = {}
    for side in ("left", "right"):
        track = motion.point(f"{side}_palm")
        path = np.column_stack([np.interp(times, motion.t, track[:, k]) for k in range(3)])
        if np.ptp(path, axis=0).max() > 0.01:  # a hand that stays put leaves no trail
            out[side] = path
    return out


def motion_frames(motion: Motion, times: Arr, options: FrameOptions) -> Iterator[Image]:
    """The frames of ``motion`` at ``times``, drawn in the process's shared renderer."""
    avatar = avatar_for(motion)
    scene = Scene(avatar, options, camera=motion_camera(motion, options))
    rot, pos = avatar.frame_poses(sample_q(motion, times))
    for k, t in enumerate(times):
        trail = palm_trails(motion, float(t)) if options.trail else None
        shown = [x for x in options.targets if x.start <= t <= x.end]
        caption = caption_at(motion.events, float(t)) if options.captions else ""
        yield scene.draw(rot[k], pos[k], trail, shown, caption)
