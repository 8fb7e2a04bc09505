"""The loops' fast paths give the same numbers as the plain ones they stand in for.

`AvatarSms` steps both hands as one filter state (`HandPair`), a hand tracking its blend
steps in one product (`TrackStep`), the arm and wrist filters run on floats (`FloatFilter`), and the wrist reads the hand frame by permutation when the
hand axes are one: each is checked against the form it replaces, on random inputs.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reactive_gest.avatar import load_avatar
from reactive_gest.control.avatar_sms import hand_chain
from reactive_gest.control.filter import FloatFilter, JointFilter
from reactive_gest.control.hand import HandPair, HandSms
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
        hand.set_targets(shapes, co)


@settings(max_examples=12, deadline=None)
@given(_ANGLES, _ANGLES, st.booleans(), st.integers(0, 60))
def test_a_hand_pair_moves_both_hands_as_their_own_steps_do(
    left: list[float], right: list[float], co: bool, alone_at: int
) -> None:
    """Same angles (to rounding) and the same events, also when a hand is stepped on its
    own in between (the pair then gathers the hands' states again)."""
    paired, single = _hands(), _hands()
    _give(paired, left, right, co)
    _give(single, left, right, co)
    pair = HandPair(*paired)
    for k in range(140):  # long enough for a hand given one target to settle (about 100)
        if k == alone_at:
            assert paired[0].step(0.01) == single[0].step(0.01)
            continue
        got = pair.step(0.01)
        want = (single[0].step(0.01), single[1].step(0.01))
        assert [[(e.kind, e.index) for e in side] for side in got] == [
            [(e.kind, e.index) for e in side] for side in want
        ]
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
    plain._track = lambda goal, dt: False  # type: ignore[method-assign]
    _give((fast, plain), angles, angles, True)
    for _ in range(140):
        assert [(e.kind, e.index) for e in fast.step(0.01)] == [
            (e.kind, e.index) for e in plain.step(0.01)
        ]
        assert np.allclose(fast.q, plain.q, rtol=0.0, atol=1e-12)
        assert (fast.idle, fast.settled) == (plain.idle, plain.settled)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-2.0, 2.0), min_size=4, max_size=4),
    st.lists(st.floats(-10.0, 10.0), min_size=4, max_size=4),
    st.lists(st.floats(-30.0, 30.0), min_size=4, max_size=4),
)
def test_the_float_filter_steps_and_clamps_as_the_array_filter(
    q: list[float], v: list[float], command: list[float]
) -> None:
    lower, upper = [-1.0, -0.5, 0.0, -2.0], [1.0, 0.5, 1.5, 0.1]
    arrays = JointFilter(np.array(q), 70.0)
    arrays.x[1] = v
    floats = FloatFilter(q, 70.0)
    floats.v = list(v)
    for _ in range(5):
        arrays.step(np.clip(command, -10.0, 10.0), 0.01)
        arrays.clamp(np.array(lower), np.array(upper))
        floats.step_clamped(command, 0.01, lower, upper, 10.0)
        # the same sums, the array form's product may round them in another order
        for got, want in ((floats.q, arrays.q), (floats.v, arrays.v), (floats.a, arrays.a)):
            assert np.allclose(got, want, rtol=1e-14, atol=1e-15)
        assert all(lo <= x <= hi for x, lo, hi in zip(floats.q, lower, upper, strict=True))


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
