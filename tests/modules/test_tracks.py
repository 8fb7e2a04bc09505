"""A track on the wire and in the loops: lossless conversion, segments, event numbering."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.control.targets import PositionTarget, SmsEvent
from reactive_gest.modules.feeder import Feeder
from reactive_gest.modules.tracks import loop_targets, segments, track_message
from reactive_gest.protocols.codec import decode_frames, encode_frames
from reactive_gest.score.model import (
    ConfigurationTarget,
    OrientationTarget,
    SpatialTarget,
    Track,
)

coordinate = st.floats(-1.0, 2.0, allow_nan=False)
windows = st.lists(st.sampled_from([0.0, 0.1, 0.2]), min_size=1, max_size=30)


@given(st.lists(st.tuples(coordinate, coordinate, coordinate), min_size=1, max_size=20))
def test_a_spatial_track_crosses_the_wire_and_reaches_the_loops_unchanged(points: list) -> None:
    track = Track("right-arm", tuple(SpatialTarget(p, 0.02, 0.1) for p in points), True)
    _, message = decode_frames(encode_frames("target.right-arm", track_message(track, "k", 1.5)))
    loops = loop_targets(message)
    assert [t.position for t in loops] == [tuple(map(float, p)) for p in points]  # type: ignore[union-attr]
    assert message.key == "k" and message.coarticulated


def test_orientation_and_configuration_tracks_keep_their_frames_and_angles() -> None:
    turn = OrientationTarget((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), "absolute", 0.1)
    shape = ConfigurationTarget(tuple(0.01 * i for i in range(20)), 0.05)
    (o,) = loop_targets(track_message(Track("left-wrist", (turn,)), "o", 0.0))
    (c,) = loop_targets(track_message(Track("left-hand", (shape,)), "c", 0.0))
    assert o.frame == "absolute" and o.palm == (0.0, 0.0, 1.0)  # type: ignore[union-attr]
    assert c.angles == shape.angles  # type: ignore[union-attr]


@given(windows)
def test_segments_cover_the_track_and_end_where_the_chain_settles(ws: list[float]) -> None:
    spans = segments(ws)
    assert spans[0][0] == 0 and spans[-1][1] == len(ws)
    assert all(a[1] == b[0] for a, b in itertools.pairwise(spans))
    assert all(ws[stop - 1] == 0.0 or stop == len(ws) for _, stop in spans)
    assert all(w > 0.0 for begin, stop in spans for w in ws[begin : stop - 1])


def test_the_feeder_loads_the_next_segment_when_the_last_target_of_one_is_reported() -> None:
    loads: list[tuple[int, bool, float]] = []
    feeder = Feeder(lambda targets, co, t: loads.append((len(targets), co, t)))
    stop, via = PositionTarget((0, 0, 1), 0.02), PositionTarget((0, 0, 1), 0.04, 0.1)
    feeder.take([stop, via, via, stop], True, "leaf", 7, 0.25)
    assert loads == [(1, False, 0.25)]
    (first,) = feeder.events([SmsEvent("reached", 0, 0.5)], 0.51)
    assert (first.index, first.key, first.request_id) == (0, "leaf", 7)
    assert loads == [(1, False, 0.25), (3, True, 0.51)]
    events = feeder.events([SmsEvent("reached", 0, 0.6), SmsEvent("unreachable", 2, 0.9)], 0.91)
    assert [(e.kind, e.index) for e in events] == [("reached", 1), ("unreachable", 3)]
    assert not feeder.busy


def test_a_track_message_with_mismatched_lengths_is_refused() -> None:
    track = Track("right-arm", (SpatialTarget((0, 0, 1), 0.02),))
    message = track_message(track, "k", 0.0)
    bad = type(message)(
        chain=message.chain, kind=message.kind, values=np.zeros((2, 3)),
        accuracy=[0.02], window=[0.0],
    )  # fmt: skip
    try:
        loop_targets(bad)
    except ValueError as exc:
        assert "2, 3" in str(exc)
    else:
        raise AssertionError("accepted a malformed track")
