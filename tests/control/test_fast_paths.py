"""The loops' fast paths give the same numbers as the plain ones they stand in for.

`Hands` steps several hands as one filter state, a group tracking its blends steps in one
product (`TrackStep`), the arm and wrist filters run on floats (`Filter.step_floats`), and
the wrist reads the hand frame by permutation when the hand axes are one: each is checked
against the form it replaces, on random inputs.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.control.avatar_sms import hand_chain
from reactive_gest.control.filter import Filter, JointLimits
from reactive_gest.control.hand import Hands, HandSms, TrackStep
from reactive_gest.control.targets import ConfigurationTarget
from reactive_gest.control.wrist_command import hand_frame, permuted_frame, signed_permutation

_ANGLES = st.lists(st.floats(-1.5, 1.5), min_size=20, max_size=20)


def _hands() -> tuple[HandSms, HandSms]:
    avatar = load_avatar()
    return HandSms(hand_chain(avatar, "left")), HandSms(hand_chain(avatar, "right"))


def _give(hands: tuple[HandSms, ...], left: list[float], right: list[float], co: bool) -> None:
    for hand, angles in zip(hands, (left, right), strict=True):
        shapes = [ConfigurationTarget(tuple(angles), 0.05, 0.12)]
        if co:  # a coarticulated back and forth
            shapes = [*shapes, ConfigurationTarget(tuple(hand.q), 0.05, 0.12)] * 2
        hand.set_targets(shapes, co, 0.0)


class _Declines(TrackStep):
    """The product that always hands over to the general step."""

    __slots__ = ()

    def step(self, x: np.ndarray, goals: object, dt: float) -> None:  # type: ignore[override]
        return None


def _kinds(events: list) -> list:  # type: ignore[type-arg]
    return [(e.kind, e.index) for e in events]


@settings(max_examples=12, deadline=None)
@given(_ANGLES, _ANGLES, st.booleans())
def test_two_hands_stepped_as_one_move_as_each_stepped_alone(
    left: list[float], right: list[float], co: bool
) -> None:
    """Same angles (to rounding) and the same events at every step."""
    paired, single = _hands(), _hands()
    _give(paired, left, right, co)
    _give(single, left, right, co)
    pair, alone = Hands(paired), [Hands([hand]) for hand in single]
    for k in range(140):  # long enough for a hand given one target to settle (about 100)
        t = 0.01 * k
        got = pair.step(t, 0.01)
        want = [hands.step(t, 0.01)[0] for hands in alone]
        assert [_kinds(side) for side in got] == [_kinds(side) for side in want]
        for a, b in zip(paired, single, strict=True):
            assert np.allclose(a.q, b.q, rtol=0.0, atol=1e-12)
            assert (a.idle, a.settled) == (b.idle, b.settled)


@settings(max_examples=12, deadline=None)
@given(_ANGLES)
def test_a_hand_tracking_its_blend_in_one_product_moves_as_the_general_step(
    angles: list[float],
) -> None:
    """Same angles (to rounding) and events as the command, filter, clamp and coupling run
    one by one, limits and bounds included (the product then hands over to them)."""
    fast, plain = _hands()[1], _hands()[1]
    _give((fast, plain), angles, angles, True)
    fast_hands, plain_hands = Hands([fast]), Hands([plain])
    plain_hands._tracker.__class__ = _Declines
    tracked = 0
    for k in range(140):
        t = 0.01 * k
        assert _kinds(fast_hands.step(t, 0.01)[0]) == _kinds(plain_hands.step(t, 0.01)[0])
        assert np.allclose(fast.q, plain.q, rtol=0.0, atol=1e-12)
        assert (fast.idle, fast.settled) == (plain.idle, plain.settled)
        tracked += fast_hands._tracker._dt > 0.0
    assert tracked  # the product did run


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-2.0, 2.0), min_size=4, max_size=4),
    st.lists(st.floats(-10.0, 10.0), min_size=4, max_size=4),
    st.lists(st.floats(-30.0, 30.0), min_size=4, max_size=4),
)
def test_the_filter_on_floats_steps_and_clamps_as_on_arrays(
    q: list[float], v: list[float], command: list[float]
) -> None:
    lower, upper = [-1.0, -0.5, 0.0, -2.0], [1.0, 0.5, 1.5, 0.1]
    limits = JointLimits(np.array(lower), np.array(upper))
    on_arrays, on_floats = Filter(70.0), Filter(70.0)
    x = np.array([q, v, [0.0] * 4])
    state = (list(q), list(v), [0.0] * 4)
    for _ in range(5):
        x = on_arrays.step_array(x, np.clip(command, -10.0, 10.0), 0.01)
        limits.clamp(x)
        state = on_floats.step_floats(state, command, 0.01, lower, upper, 10.0)
        # a joint that lands on a limit to rounding may be clamped in one form and not in
        # the other (the two round the same sum in another order): its angle agrees, its
        # speed and acceleration may not
        free = np.array([min(abs(a - lo), abs(a - hi)) > 1e-9 for a, lo, hi in
                         zip(x[0], lower, upper, strict=True)])  # fmt: skip
        assert np.allclose(state[0], x[0], rtol=1e-14, atol=1e-15)
        for got, want in zip(state[1:], x[1:], strict=True):
            assert np.allclose(np.array(got)[free], want[free], rtol=1e-14, atol=1e-15)
        if not np.allclose(state[1], x[1], rtol=1e-14, atol=1e-15):
            break  # one form clamped a joint the other did not: two trajectories from here
        assert all(lo <= q <= hi for q, lo, hi in zip(state[0], lower, upper, strict=True))


@settings(max_examples=40, deadline=None)
@given(st.permutations([0, 1, 2]), st.lists(st.sampled_from([-1.0, 1.0]), min_size=3, max_size=3))
def test_hand_axes_that_permute_read_the_same_frame_by_permutation(
    order: list[int], signs: list[float]
) -> None:
    axes = [[0.0] * 3 for _ in range(3)]
    for j, (k, s) in enumerate(zip(order, signs, strict=True)):
        axes[k][j] = s
    picks = signed_permutation(axes)
    assert picks is not None
    rng = np.random.default_rng(len(order) + int(sum(signs)))
    rotation = np.linalg.qr(rng.normal(size=(3, 3)))[0].tolist()
    assert permuted_frame(rotation, picks) == hand_frame(rotation, axes)


def test_general_hand_axes_are_not_taken_for_a_permutation() -> None:
    c, s = np.cos(0.3), np.sin(0.3)
    assert signed_permutation([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) is None
    assert signed_permutation([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]]) is None
