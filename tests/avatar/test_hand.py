"""Hand configurations tested by the geometry they produce, on both hands."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from reactive_gest.avatar import REST_HAND, Avatar, hand_angles
from reactive_gest.qsl.ast import Configuration, Modifier
from reactive_gest.qsl.vocabulary import BASIC_CONFIGURATIONS, FINGERS, MODIFIERS

Arr = NDArray[np.float64]
SIDES = ("right", "left")


def frames(avatar: Avatar, side: str, hand: Arr) -> dict[str, Arr]:
    """World positions of the hand's named frames with the hand angles applied."""
    q = np.array(avatar.rest_q)
    q[list(avatar.hand_indices(side))] = hand  # type: ignore[arg-type]
    pos = avatar.frame_positions(q)
    names = [f"{side}_palm"] + [
        f"{side}_{f}_{part}" for f in FINGERS for part in ("knuckle", "middle", "distal", "tip")
    ]
    return {n.removeprefix(f"{side}_"): pos[avatar.frame_index(n)] for n in names}


def config(basic: str, *mods: tuple[str, tuple[str, ...]]) -> Configuration:
    return Configuration(basic, tuple(Modifier(k, f) for k, f in mods))


def straightness(p: dict[str, Arr], finger: str) -> float:
    """Largest angle (rad) between consecutive phalanges of a finger."""
    pts = [p[f"{finger}_{k}"] for k in ("knuckle", "middle", "distal", "tip")]
    segs = [b - a for a, b in itertools.pairwise(pts)]
    cos = [a @ b / np.linalg.norm(a) / np.linalg.norm(b) for a, b in itertools.pairwise(segs)]
    return float(np.max(np.arccos(np.clip(cos, -1, 1))))


@pytest.mark.parametrize("side", SIDES)
def test_fist_brings_the_four_fingertips_to_the_palm(avatar: Avatar, side: str) -> None:
    p = frames(avatar, side, hand_angles(config("fist"), side))  # type: ignore[arg-type]
    open_ = frames(avatar, side, hand_angles(config("stretched"), side))  # type: ignore[arg-type]
    for f in FINGERS[1:]:
        assert np.linalg.norm(p[f"{f}_tip"] - p["palm"]) < 0.045
        assert np.linalg.norm(open_[f"{f}_tip"] - open_["palm"]) > 0.10


@pytest.mark.parametrize("side", SIDES)
def test_stretched_fingers_are_straight(avatar: Avatar, side: str) -> None:
    p = frames(avatar, side, hand_angles(config("stretched"), side))  # type: ignore[arg-type]
    for f in FINGERS:
        assert straightness(p, f) < 1e-6


@pytest.mark.parametrize("side", SIDES)
def test_f_spread_extends_and_separates_the_named_fingers(avatar: Avatar, side: str) -> None:
    fist = frames(avatar, side, hand_angles(config("fist"), side))  # type: ignore[arg-type]
    spread = frames(
        avatar,
        side,
        hand_angles(config("fist", ("f-spread", ("index", "middle"))), side),  # type: ignore[arg-type]
    )
    for f in ("index", "middle"):
        assert straightness(spread, f) < 1e-6
        assert np.linalg.norm(spread[f"{f}_tip"] - spread["palm"]) > 0.10
    tips = np.linalg.norm(spread["index_tip"] - spread["middle_tip"])
    knuckles = np.linalg.norm(spread["index_knuckle"] - spread["middle_knuckle"])
    assert tips > knuckles + 0.015
    for f in ("ring", "little", "thumb"):
        assert np.allclose(spread[f"{f}_tip"], fist[f"{f}_tip"])


@pytest.mark.parametrize("side", SIDES)
def test_f_clenched_lays_the_named_fingers_against_each_other(avatar: Avatar, side: str) -> None:
    """Stretched, the little finger fans 3.1 cm from the ring at the tip (1.6 cm at the
    knuckles); clenched, the index, middle and ring touch (tips no further apart than
    knuckles, with 1 mm to spare) and the little finger comes as close as its joint
    allows (at least 2 mm closer)."""
    fingers = ("index", "middle", "ring", "little")
    open_ = frames(avatar, side, hand_angles(config("stretched"), side))  # type: ignore[arg-type]
    closed = frames(
        avatar,
        side,
        hand_angles(config("stretched", ("f-clenched", fingers)), side),  # type: ignore[arg-type]
    )
    for a, b in itertools.pairwise(fingers):
        gap = np.linalg.norm(closed[f"{a}_tip"] - closed[f"{b}_tip"])
        stretched = np.linalg.norm(open_[f"{a}_tip"] - open_[f"{b}_tip"])
        if b == "little":
            assert gap < stretched - 0.002
        else:
            knuckles = np.linalg.norm(closed[f"{a}_knuckle"] - closed[f"{b}_knuckle"])
            assert gap <= knuckles + 0.001
    for f in fingers:
        assert straightness(closed, f) < 1e-6


@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("other", ["index", "middle", "ring", "little"])
def test_f_contact_brings_thumb_and_finger_tips_within_15_mm(
    avatar: Avatar, side: str, other: str
) -> None:
    for basic in ("fist", "stretched", "spread"):
        hand = hand_angles(config(basic, ("f-contact", ("thumb", other))), side)  # type: ignore[arg-type]
        p = frames(avatar, side, hand)
        assert np.linalg.norm(p["thumb_tip"] - p[f"{other}_tip"]) < 0.015


@pytest.mark.parametrize("side", SIDES)
def test_f_crossing_puts_the_index_across_the_middle_finger(avatar: Avatar, side: str) -> None:
    hand = hand_angles(config("fist", ("f-crossing", ("index", "middle"))), side)  # type: ignore[arg-type]
    p = frames(avatar, side, hand)
    # across the palm's width, the tips are in the opposite order to the knuckles
    across = p["index_knuckle"] - p["middle_knuckle"]
    across /= np.linalg.norm(across)
    assert (p["index_tip"] - p["middle_tip"]) @ across < -0.005
    # and the index passes on the back of the middle finger, not through it
    rotation = avatar.frame_poses(np.array(avatar.rest_q)[None])[0][
        0, avatar.frame_index(f"{side}_palm")
    ]
    out_of_palm = rotation[:, 2]
    assert (p["index_distal"] - p["middle_distal"]) @ out_of_palm < -0.01


modifiers = st.builds(
    Modifier,
    st.sampled_from(MODIFIERS),
    st.lists(st.sampled_from(FINGERS), min_size=1, max_size=5, unique=True).map(tuple),
)


def _valid(mod: Modifier) -> bool:
    if mod.kind == "f-contact":
        return len(mod.fingers) >= 2
    if mod.kind == "f-crossing":
        return len(mod.fingers) == 2 and "thumb" not in mod.fingers
    return True


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(BASIC_CONFIGURATIONS), st.lists(modifiers.filter(_valid), max_size=3))
def test_every_configuration_is_within_the_urdf_limits_and_coupled(
    basic: str, mods: list[Modifier]
) -> None:
    from reactive_gest.avatar import load_avatar

    avatar = load_avatar()
    idx = list(avatar.hand_indices("right"))
    hand = hand_angles(Configuration(basic, tuple(mods)), "right")
    assert hand.shape == (20,)
    assert np.all(hand >= avatar.q_min[idx]) and np.all(hand <= avatar.q_max[idx])
    assert np.allclose(hand[3::4], hand[2::4] * 2 / 3)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(BASIC_CONFIGURATIONS), modifiers.filter(_valid))
def test_a_modifier_changes_only_the_fingers_it_names(basic: str, mod: Modifier) -> None:
    before = hand_angles(Configuration(basic), "left")
    after = hand_angles(Configuration(basic, (mod,)), "left")
    for k, finger in enumerate(FINGERS):
        if finger not in mod.fingers:
            assert np.array_equal(before[4 * k : 4 * k + 4], after[4 * k : 4 * k + 4])


def test_modifiers_written_without_f_prefix_mean_the_same() -> None:
    with_prefix = hand_angles(config("fist", ("f-angle", ("index",))), "right")
    without = hand_angles(config("fist", ("angle", ("index",))), "right")
    assert np.array_equal(with_prefix, without)


def test_rest_hand_is_within_the_urdf_limits(avatar: Avatar) -> None:
    idx = list(avatar.hand_indices("left"))
    assert np.all(avatar.q_min[idx] <= REST_HAND) and np.all(avatar.q_max[idx] >= REST_HAND)
    assert np.allclose(avatar.rest_q[idx], REST_HAND)
