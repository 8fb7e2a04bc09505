"""The pictures framed right: every drawn point of a motion inside the image and above the
caption band, the rest pose inside the default views, captions on one band."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.motion import Motion
from reactive_gest.visualizer.camera import CAMERAS, MARGIN, NEAR, Camera, fit, preset
from reactive_gest.visualizer.captions import caption_band, draw_caption
from reactive_gest.visualizer.frames import FrameOptions, motion_camera

W, H = 640, 480


def _inside(camera, points: np.ndarray, bottom: int, edge: float = 0.0) -> bool:  # type: ignore[no-untyped-def,type-arg]
    """Whether every point lands in the image, ``edge`` pixels from its sides, above
    ``bottom`` pixels at its foot."""
    uv = camera.project(points, W, H)
    return bool((uv[:, 0] > edge).all() and (uv[:, 0] < W - edge).all()
                and (uv[:, 1] > edge).all() and (uv[:, 1] < H - bottom - edge).all())  # fmt: skip


@pytest.mark.parametrize("name", CAMERAS)
def test_every_point_of_the_motion_is_in_the_frame_above_the_caption(
    thanks: Motion, name: str
) -> None:
    options = FrameOptions(W, H, name)
    camera = motion_camera(thanks, options)
    drawn = [k for k, n in enumerate(thanks.point_names) if n not in ("base", "sign_space_origin")]
    assert _inside(camera, thanks.points[:, drawn].reshape(-1, 3), caption_band(H))


@pytest.mark.parametrize("name", CAMERAS)
def test_the_rest_pose_fits_each_default_view_above_a_caption(name: str) -> None:
    avatar = load_avatar()
    rest = avatar.frame_positions(avatar.rest_q)
    body = [i for i, n in enumerate(avatar.frame_names) if n not in ("base", "sign_space_origin")]
    assert _inside(preset(name, avatar.height), rest[body], caption_band(H))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-1, 1), st.floats(-0.5, 1.5), st.floats(0.2, 2.4)),
                min_size=2, max_size=30))  # fmt: skip
@example([(0.0, 0.0, 1.0), (0.0, -0.5, 1.0)])  # in a line along the view: the nearest limit
def test_a_fitted_camera_sees_every_point_and_comes_as_near_as_it_can(
    raw: list[tuple[float, float, float]],
) -> None:
    points = np.array(raw)
    assume(np.ptp(points, axis=0).max() > 0.1)
    camera = fit(preset("front"), points, W, H, bottom=40, scale=0.0)  # no room around them
    edge = MARGIN * H
    assert _inside(camera, points, 40, edge - 0.5)
    back = camera.eye - camera.center
    closer = Camera(camera.center + back * 0.97, camera.center, camera.up, camera.fov_deg)
    depth = (closer.eye - points) @ (back / np.linalg.norm(back))
    # unless the camera is as near as it may be: to a point, or to the centre it looks at
    at_the_nearest = depth.min() < NEAR or np.linalg.norm(back) * 0.97 < NEAR
    assert not _inside(closer, points, 40, edge + 0.5) or at_the_nearest


def test_caption_bands_are_one_height_whatever_the_letters() -> None:
    blank = np.zeros((H, W, 3), dtype=np.uint8)
    bands = []
    for text in ("Thanks > Thank you", "ME", "gyp qj"):
        image = draw_caption(blank, text)
        white = (image == 255).all(axis=2).all(axis=1)  # rows wholly of the band
        rows = np.nonzero((image == 255).all(axis=2).any(axis=1))[0]
        bands.append(rows.min())
        assert white[-1]  # the band reaches the foot: nothing of the picture under it
    assert len(set(bands)) == 1 and bands[0] == H - caption_band(H)
