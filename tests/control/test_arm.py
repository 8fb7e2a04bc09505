"""The arm SMS on the real avatar arm: reaching, limits, unreachable targets, retargeting."""

from __future__ import annotations

import numpy as np
import pytest
from control_helpers import home_arm, peaks, right_arm, target_at, trace
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.control.arm import ArmSms
from reactive_gest.control.errors import ControlError
from reactive_gest.control.targets import OrientationTarget, PositionTarget


def test_pointing_enters_the_sphere_with_one_speed_peak() -> None:
    sms = home_arm()
    goal = target_at((-0.2, 0.0, 0.1), accuracy=0.01)
    sms.set_targets([goal], coarticulated=False)
    run = trace(sms, 1.5)
    t_in = run.first("reached")
    assert t_in is not None and 0.3 < t_in - run.t[0] < 1.0
    inside = np.linalg.norm(run.palm - np.array(goal.position), axis=1) <= goal.accuracy
    assert inside[-1] and sms.idle
    assert peaks(run.speed()) == 1


def test_reached_event_names_the_target_and_its_distance() -> None:
    sms = home_arm()
    targets = [target_at((0.0, 0.0, 0.15)), target_at((-0.15, 0.0, 0.15))]
    sms.set_targets(targets, coarticulated=False)
    run = trace(sms, 2.5)
    kinds = [(e.kind, e.index) for e in run.events]
    assert kinds == [("reached", 0), ("reached", 1)]
    assert all(e.error <= 0.02 for e in run.events)
    assert run.events[0].t < run.events[1].t


_offsets = st.tuples(st.floats(-0.9, 0.9), st.floats(-0.9, 0.9), st.floats(-0.9, 0.9))


@settings(max_examples=12, deadline=None)
@given(_offsets, st.floats(0.005, 0.05))
def test_joint_limits_hold_at_every_step_even_for_targets_out_of_reach(
    offset: tuple[float, float, float], accuracy: float
) -> None:
    chain = right_arm()
    sms = home_arm()
    sms.set_targets([target_at(offset, accuracy)], coarticulated=False)
    run = trace(sms, 2.0)
    assert np.all(np.isfinite(run.q))
    assert np.all(run.q >= chain.lower - 1e-12) and np.all(run.q <= chain.upper + 1e-12)


def test_unreachable_target_is_reported_in_bounded_time_and_the_arm_stays_still() -> None:
    sms = home_arm()
    far = target_at((0.0, 1.2, 0.0))  # 1.2 m in front of the hand: beyond any reach
    sms.set_targets([far], coarticulated=False)
    run = trace(sms, 4.0)
    t_out = run.first("unreachable")
    assert t_out is not None and t_out - run.t[0] < 3.0
    assert sms.idle
    last = run.speed()[-50:]  # the last half second: settled, not oscillating
    assert np.all(np.isfinite(run.palm)) and last.max() < 0.01
    # as close as the limits allow: about the reach sphere's distance from the target
    chain = right_arm()
    best = np.linalg.norm(np.array(far.position) - chain.shoulder) - chain.reach
    assert np.linalg.norm(run.palm[-1] - np.array(far.position)) < best + 0.03


def test_same_movement_at_100_hz_and_1_khz_ends_within_5_mm_and_takes_the_same_time() -> None:
    goal = target_at((-0.15, 0.0, 0.2), accuracy=0.01)
    out = []
    for dt in (0.01, 0.001):
        sms = home_arm()
        sms.set_targets([goal], coarticulated=False)
        t0 = sms.t
        run = trace(sms, 1.5, dt)
        t_in = run.first("reached")
        assert t_in is not None
        out.append((t_in - t0, run.palm[-1]))
    (slow_t, slow_x), (fast_t, fast_x) = out
    assert np.linalg.norm(slow_x - fast_x) < 0.005
    assert abs(slow_t / fast_t - 1.0) < 0.05


def test_new_targets_mid_movement_continue_without_a_jump() -> None:
    sms = home_arm()
    sms.set_targets([target_at((0.0, 0.0, 0.3))], coarticulated=False)
    first = trace(sms, 0.25)
    new = target_at((-0.25, 0.0, 0.0))
    sms.set_targets([new], coarticulated=False)
    second = trace(sms, 1.5)
    q = np.vstack((first.q, second.q[1:]))
    assert np.abs(np.diff(q, axis=0)).max() < 0.05  # rad per 10 ms step
    t = np.concatenate((first.t, second.t[1:]))
    palm = np.vstack((first.palm, second.palm[1:]))
    accel = np.linalg.norm(np.diff(np.gradient(palm, t, axis=0), axis=0), axis=1) / 0.01
    assert accel.max() < 15.0  # m/s^2: the velocity turns, it does not jump
    assert second.first("reached") is not None


def test_two_runs_give_identical_arrays() -> None:
    runs = []
    for _ in range(2):
        sms = home_arm()
        sms.set_targets([target_at((-0.1, 0.0, 0.2)), target_at((0.05, 0.0, 0.1))], True)
        runs.append(trace(sms, 1.5))
    assert np.array_equal(runs[0].q, runs[1].q)
    assert runs[0].events == runs[1].events


@pytest.mark.parametrize("offset", [(-0.2, 0.0, 0.1), (0.0, 0.05, 0.25), (-0.3, 0.0, 0.0)])
def test_redundancy_gives_a_natural_posture(offset: tuple[float, float, float]) -> None:
    chain = right_arm()
    sms = home_arm()
    sms.set_targets([target_at(offset, 0.01)], coarticulated=False)
    trace(sms, 1.5)
    q = sms.q
    shoulder, hand = np.asarray(chain.shoulder), np.asarray(chain.fk(q).position)
    elbow = np.asarray(chain.elbow_position(q))
    s = np.clip((elbow - shoulder) @ (hand - shoulder) / np.sum((hand - shoulder) ** 2), 0, 1)
    on_line = shoulder + s * (hand - shoulder)
    assert elbow[2] < on_line[2]  # below the shoulder-hand line
    assert elbow[0] > on_line[0] - 0.02  # not tucked inside it (x points to the right)
    margin = np.minimum(q - chain.lower, chain.upper - q)[:4]
    assert margin.min() > 0.05  # no position joint parked on a limit


def test_coarticulation_flows_through_via_points_and_one_by_one_stops() -> None:
    vias = [target_at((-0.1 * k, 0.0, 0.08 * (k % 2)), 0.03, 0.12) for k in range(1, 5)]
    lows = {}
    for co in (True, False):
        sms = home_arm()
        sms.set_targets(vias, coarticulated=co)
        run = trace(sms, 3.0)
        t1, t3 = run.first("reached", 0), run.first("reached", 3)
        assert t1 is not None and t3 is not None
        between = (run.t > t1) & (run.t < t3)
        v = run.speed()
        lows[co] = v[between].min() / v[between].mean()
    assert lows[True] > 0.25
    assert lows[False] < 0.15


def test_bad_targets_and_postures_are_clear_errors() -> None:
    sms = home_arm()
    with pytest.raises(ControlError, match="not a position"):
        sms.set_targets([OrientationTarget((0, 0, 1), (0, 1, 0))], False)  # type: ignore[list-item]
    with pytest.raises(ControlError, match="accuracy"):
        PositionTarget((0.0, 0.3, 1.2), 0.0)
    with pytest.raises(ControlError, match="finite"):
        PositionTarget((float("nan"), 0.3, 1.2))
    with pytest.raises(ControlError, match="7 finite"):
        ArmSms(right_arm(), q0=np.zeros(5))
    with pytest.raises(ControlError, match="dt"):
        sms.step(0.0)
