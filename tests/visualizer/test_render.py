"""Offscreen renders a person would look at: a figure that fills the frame, moving hands,
readable videos, and hand shapes told apart in a 480-pixel-high frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray
from visualizer_motions import SHAPES, motion_from_q, phrase_motion, raised_q, with_shape

from reactive_gest.avatar import load_avatar
from reactive_gest.motion import Motion
from reactive_gest.visualizer.camera import preset
from reactive_gest.visualizer.frames import FrameOptions, Scene, motion_camera, motion_frames
from reactive_gest.visualizer.render import render_motion
from reactive_gest.visualizer.renderer import BACKGROUND

pytest.importorskip("open3d")
Image = NDArray[np.uint8]
W, H = 640, 480


def _figure(image: Image) -> NDArray[np.bool_]:
    """Pixels that are not the background."""
    bg = np.array(BACKGROUND) * 255
    return np.abs(image.astype(float) - bg).max(axis=2) > 12


@pytest.fixture(scope="module")
def phrase() -> Motion:
    return phrase_motion(30, 15.0)


@pytest.fixture(scope="module")
def frames(phrase: Motion) -> list[Image]:
    options = FrameOptions(W, H, "front", trail=False, captions=False)
    return list(motion_frames(phrase, phrase.t, options))


def test_frames_are_not_blank_and_the_figure_fills_the_middle(frames: list[Image]) -> None:
    for image in frames:
        assert image.shape == (H, W, 3)
        mask = _figure(image)
        ys, xs = np.nonzero(mask)
        assert 0.08 < mask.mean() < 0.5
        assert ys.min() < 0.15 * H and ys.max() > 0.85 * H  # head near the top, body low
        assert 0.2 * W < xs.mean() < 0.8 * W  # centred


def test_hands_region_changes_while_the_phrase_plays(phrase: Motion, frames: list[Image]) -> None:
    camera = motion_camera(phrase, FrameOptions(W, H, "front", trail=False, captions=False))
    changed = []
    for a, b, k in zip(frames[:-1], frames[1:], range(len(frames)), strict=False):
        palm = phrase.point("right_palm")[k]
        x, y = camera.project(palm[None], W, H)[0].astype(int)
        box = (slice(max(0, y - 50), y + 50), slice(max(0, x - 50), x + 50))
        changed.append(np.abs(a[box].astype(int) - b[box].astype(int)).mean())
    assert np.mean(np.array(changed) > 1.0) > 0.8  # the hand moves in most frames
    still = np.abs(frames[0].astype(int) - frames[0].astype(int)).mean()
    assert still == 0.0


def _hand_crop(shape: str, jitter: float = 0.0) -> Image:
    avatar = load_avatar()
    q = with_shape(avatar, raised_q(avatar), shape)
    q[list(avatar.hand_indices("right"))] += jitter
    scene = Scene(avatar, FrameOptions(W, H, "front", trail=False, captions=False))
    rot, pos = avatar.frame_poses(q[None])
    image = scene.draw(rot[0], pos[0])
    palm = pos[0][avatar.frame_index("right_palm")]
    x, y = preset("front").project(palm[None], W, H)[0].astype(int)
    return image[max(0, y - 110) : y + 40, max(0, x - 75) : x + 75].astype(np.int16)


def _differing_pixels(a: Image, b: Image) -> int:
    return int((np.abs(a - b).max(axis=2) > 30).sum())


def test_four_hand_shapes_give_visibly_different_hand_crops() -> None:
    crops = {name: _hand_crop(name) for name in SHAPES}
    # noise: the same shape with every finger joint off by a tenth of a degree
    noise = {n: _differing_pixels(_hand_crop(n, 0.002), crops[n]) for n in SHAPES}
    names = list(crops)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            differ = _differing_pixels(crops[a], crops[b])
            assert differ > max(5 * max(noise[a], noise[b]), 150), (a, b, differ, noise)


def _decode(path: Path, width: int, height: int) -> Image:
    """Every frame of a video, decoded by the ffmpeg binary that imageio-ffmpeg ships."""
    import subprocess

    import imageio_ffmpeg

    cmd = [imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-i", str(path), "-f", "rawvideo",
           "-pix_fmt", "rgb24", "-fps_mode", "passthrough", "-"]  # fmt: skip
    raw = subprocess.run(cmd, capture_output=True, check=True, timeout=60).stdout
    return np.frombuffer(raw, dtype=np.uint8).reshape(-1, height, width, 3)


def test_video_mp4_and_gif_are_readable_with_the_expected_frames(
    phrase: Motion, tmp_path: Path
) -> None:
    options = FrameOptions(320, 240, "three-quarter")
    for name in ("phrase.mp4", "phrase.gif"):
        result = render_motion(phrase, tmp_path / name, options, fps=10.0)
        expected = int(np.floor(phrase.duration * 10.0 + 1e-9)) + 1
        assert result.frames == expected
        video = _decode(tmp_path / name, 320, 240)
        assert video.shape[0] == expected
        assert video.shape[1:3] == (240, 320)
        assert _figure(video[len(video) // 2][..., :3]).mean() > 0.05


def test_contact_sheet_has_one_still_per_sign_and_frames_folder_every_frame(
    phrase: Motion, tmp_path: Path
) -> None:
    import imageio.v3 as iio

    options = FrameOptions(320, 240)
    sheet = render_motion(phrase, tmp_path / "sheet.png", options)
    assert sheet.frames == 2  # point and fist, the signs inside 'Thank you', at their middles
    image = iio.imread(tmp_path / "sheet.png")
    assert image.shape[1] > 2 * 320 and image.shape[0] > 240
    folder = render_motion(phrase, tmp_path / "frames", options, fps=5.0)
    assert len(list((tmp_path / "frames").glob("frame_*.png"))) == folder.frames


def test_rest_motion_renders_without_events() -> None:
    avatar = load_avatar()
    still = motion_from_q(avatar, np.tile(avatar.rest_q, (2, 1)))
    image = next(motion_frames(still, still.t[:1], FrameOptions(320, 240, "side")))
    assert _figure(image).mean() > 0.05


def test_the_papers_phrase_moves_the_hand_between_its_signs(thanks: Motion) -> None:
    """Stills at the middle of each sign of the simulated phrase: the right hand's region
    differs from sign to sign, while the resting left hand's region stays the same."""
    from reactive_gest.visualizer.captions import key_times

    times = np.array(key_times(thanks, 12))
    assert len(times) == 4  # Thank you, You, Listen to, Me
    options = FrameOptions(W, H, "front", trail=False, captions=False)
    images = [im.astype(int) for im in motion_frames(thanks, times, options)]
    camera = motion_camera(thanks, options)

    def region(side: str, t: float) -> tuple[slice, slice]:
        track = thanks.point(f"{side}_palm")
        palm = np.array([[np.interp(t, thanks.t, track[:, i]) for i in range(3)]])
        x, y = camera.project(palm, W, H)[0].astype(int)
        return slice(max(0, y - 50), y + 50), slice(max(0, x - 50), x + 50)

    for k in range(len(images) - 1):
        right = region("right", times[k])
        assert np.abs(images[k][right] - images[k + 1][right]).mean() > 5.0
        left = region("left", times[k])
        assert np.abs(images[k][left] - images[k + 1][left]).mean() < 1.0
