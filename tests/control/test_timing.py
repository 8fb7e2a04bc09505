"""The compiler's timing constants still describe the SMS: a few movements re-measured."""

from __future__ import annotations

import numpy as np
import pytest
from control_helpers import home_arm, right_arm, target_at, trace

from reactive_gest.avatar import load_avatar, metacarpus_direction, palm_normal
from reactive_gest.control import timing
from reactive_gest.control.avatar_sms import hand_chain
from reactive_gest.laws.fitts import pointing
from reactive_gest.laws.timing import configuration_time, orientation_time


@pytest.mark.parametrize(
    ("distance", "accuracy", "direction"),
    [
        (0.15, 0.02, (0.0, 0.0, 1.0)),
        (0.35, 0.005, (-1.0, 0.0, 0.0)),
        (0.25, 0.04, (-0.7071, 0.0, 0.7071)),
    ],
)
def test_movement_time_matches_a_remeasured_pointing_within_10_percent(
    distance: float, accuracy: float, direction: tuple[float, float, float]
) -> None:
    measured, _ = pointing(right_arm(), distance, accuracy, direction)
    assert measured.time is not None
    assert measured.time == pytest.approx(timing.movement_time(distance, accuracy), rel=0.1)


@pytest.mark.parametrize(("angle", "accuracy"), [(0.5, 0.05), (1.2, 0.1)])
def test_orientation_time_matches_a_remeasured_turn_within_10_percent(
    angle: float, accuracy: float
) -> None:
    measured = orientation_time(right_arm(), palm_normal, metacarpus_direction, angle, accuracy)
    assert measured is not None
    assert measured == pytest.approx(timing.orientation_time(angle, accuracy), rel=0.1)


@pytest.mark.parametrize(("change", "accuracy"), [(0.3, 0.04), (0.9, 0.1)])
def test_configuration_time_matches_a_remeasured_hand_shape_within_10_percent(
    change: float, accuracy: float
) -> None:
    measured = configuration_time(hand_chain(load_avatar(), "right"), change, accuracy)
    assert measured is not None
    assert measured == pytest.approx(timing.configuration_time(change, accuracy), rel=0.1)


def test_via_time_is_the_beat_of_a_coarticulated_sequence() -> None:
    gap, accuracy = 0.08, 0.03
    vias = [target_at((-gap * k, 0.0, 0.0), accuracy, 0.12) for k in range(1, 7)]
    sms = home_arm()
    sms.set_targets(vias, coarticulated=True)
    run = trace(sms, 3.0)
    times = [run.first("reached", k) for k in range(1, 5)]
    assert all(t is not None for t in times)
    beats = np.diff(np.array(times, dtype=np.float64))
    assert beats.mean() == pytest.approx(timing.via_time(gap, accuracy), rel=0.1)


def test_a_target_already_reached_takes_no_time() -> None:
    assert timing.movement_time(0.01, 0.02) == 0.0
    assert timing.orientation_time(0.05, 0.1) == 0.0
    assert timing.configuration_time(0.0, 0.05) == 0.0
