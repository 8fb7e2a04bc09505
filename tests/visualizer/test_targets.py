"""Targets read back from a real performance: each spatial target of the paper's phrase,
current from the previous event to its own, drawn where it is."""

from __future__ import annotations

import numpy as np
import pytest

from reactive_gest.motion import Motion
from reactive_gest.visualizer.frames import FrameOptions, motion_camera, motion_frames
from reactive_gest.visualizer.targets import motion_targets, spatial_tracks


def test_one_sphere_per_arm_target_event_in_time_order(thanks: Motion) -> None:
    spheres = motion_targets(thanks)
    tracks = spatial_tracks(thanks)  # the return to rest after the score is no target of it
    arm_events = [e for e in thanks.events
                  if e.kind in ("reached", "unreachable") and e.key in tracks]  # fmt: skip
    assert len(spheres) == len(arm_events) == sum(len(t) for t in tracks.values()) > 0
    for sphere, event in zip(spheres, sorted(arm_events, key=lambda e: e.t), strict=True):
        assert sphere.end == pytest.approx(event.t)
        assert thanks.t[0] <= sphere.start <= sphere.end <= thanks.t[-1]
        assert 0 < sphere.radius < 0.5


def test_a_current_target_is_drawn_where_it_is(thanks: Motion) -> None:
    sphere = motion_targets(thanks)[1]
    t = np.array([(sphere.start + sphere.end) / 2])
    options = FrameOptions(320, 240, "front", trail=False, captions=False, targets=[sphere])
    with_target = next(motion_frames(thanks, t, options)).astype(int)
    without = next(motion_frames(thanks, t, FrameOptions(320, 240, "front", False, False)))
    camera = motion_camera(thanks, options)
    x, y = camera.project(np.array([sphere.center]), 320, 240)[0].astype(int)
    changed = np.abs(with_target - without.astype(int)).max(axis=2) > 40
    ys, xs = np.nonzero(changed)
    assert len(xs) > 20
    assert abs(xs.mean() - x) < 10 and abs(ys.mean() - y) < 10


def test_a_motion_without_a_score_has_no_targets(thanks: Motion) -> None:
    import dataclasses

    assert motion_targets(dataclasses.replace(thanks, score="")) == []
    assert motion_targets(dataclasses.replace(thanks, score="not a score")) == []
