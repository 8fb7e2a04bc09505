"""The qualitative sign space: where QSL locations are and what each arm can reach."""

from __future__ import annotations

import numpy as np
import pytest

from reactive_gest.avatar import Avatar, AvatarError, SignSpace, load_avatar
from reactive_gest.qsl.ast import BodyPoint, Direction, SpacePoint

SIDES = ("right", "left")
DIRECTIONS = [
    Direction(lat, sag, ver)  # type: ignore[arg-type]
    for lat in (None, "left", "right")
    for sag in (None, "forward", "backward")
    for ver in (None, "up", "down")
    if (lat, sag, ver) != (None, None, None)
]


@pytest.fixture(scope="module")
def space(avatar: Avatar) -> SignSpace:
    return SignSpace(avatar)


def in_front_or_beside(direction: Direction, side: str) -> bool:
    other = "left" if side == "right" else "right"
    return direction.sagittal != "backward" and direction.lateral != other


@pytest.mark.parametrize("side", SIDES)
def test_every_front_and_side_location_up_to_distal_is_reachable(
    space: SignSpace, side: str
) -> None:
    swept = 0
    for direction in DIRECTIONS:
        if not in_front_or_beside(direction, side):
            continue
        for distance in ("proximal", "medial", "distal", None):
            resolved = space.resolve(SpacePoint(direction, distance), side)  # type: ignore[arg-type]
            assert resolved.reachable, resolved.label
            assert np.linalg.norm(resolved.nearest - resolved.position) < 1e-3
            swept += 1
    assert swept == 11 * 4


@pytest.mark.parametrize("side", SIDES)
def test_out_of_reach_is_an_answer_with_the_nearest_reachable_point(
    space: SignSpace, avatar: Avatar, side: str
) -> None:
    resolved = space.resolve(SpacePoint(Direction(sagittal="forward"), "extended"), side)  # type: ignore[arg-type]
    assert not resolved.reachable
    arm = avatar.arm(side)  # type: ignore[arg-type]
    assert np.all(resolved.q >= arm.lower) and np.all(resolved.q <= arm.upper)
    assert np.allclose(arm.fk(resolved.q).position, resolved.nearest)
    gap = np.linalg.norm(resolved.position - resolved.nearest)
    assert gap > 0.05
    # the nearest point lies towards the target: the arm is stretched out forwards
    assert resolved.nearest[1] > arm.shoulder[1] + 0.8 * arm.reach * 0.5
    assert not space.is_reachable(side, arm.shoulder + np.array([0.0, 2.0, 0.0]))  # type: ignore[arg-type]


def test_distances_grow_in_order_along_a_direction(space: SignSpace) -> None:
    d = Direction("right", "forward", "up")
    steps = [np.linalg.norm(space.point(d, dist, "right") - space.origin)
             for dist in ("proximal", "medial", "distal", "extended")]  # fmt: skip
    assert steps == sorted(steps) and steps[0] > 0
    assert np.allclose(space.point(d, None, "right"), space.point(d, "medial", "right"))


def test_points_scale_with_the_arm_of_a_taller_signer() -> None:
    short, tall = SignSpace(load_avatar(height=1.5)), SignSpace(load_avatar(height=1.9))
    d = Direction("left", "forward")
    off_short = short.point(d, "distal", "left") - short.origin
    off_tall = tall.point(d, "distal", "left") - tall.origin
    assert np.allclose(off_tall, off_short * 1.9 / 1.5)


def test_labels_read_like_qsl(space: SignSpace) -> None:
    assert (
        space.resolve(SpacePoint(Direction("left"), "extended"), "right").label
        == "point(left, extended)"
    )
    label = space.resolve(BodyPoint("contact", "top-head"), "right").label
    assert label == "point(contact, top-head)"


def test_paired_locations_take_the_acting_side_unless_a_direction_names_one(
    space: SignSpace,
) -> None:
    assert space.body_frame(BodyPoint("near", "ear"), "right") == "ear_right"
    assert space.body_frame(BodyPoint("near", "ear"), "left") == "ear_left"
    assert space.body_frame(BodyPoint("near", "ear", Direction("left")), "right") == "ear_left"
    assert space.body_frame(BodyPoint("contact", "forearm"), "right") == "forearm_left"
    assert space.body_frame(BodyPoint("contact", "chin", Direction("left")), "right") == "chin"


def test_contact_touches_the_skin_and_near_leaves_a_palm_thickness(
    space: SignSpace, avatar: Avatar
) -> None:
    chin = avatar.locations[avatar.location_names.index("chin")]
    thickness = avatar.boxes["right_palm"][2]
    contact = space.target(BodyPoint("contact", "chin"), "right")
    near = space.target(BodyPoint("near", "chin"), "right")
    assert np.isclose(np.linalg.norm(contact - chin), thickness / 2)
    assert np.isclose(np.linalg.norm(near - chin), 1.5 * thickness)
    # the approach is from the front and below, outside the face
    assert contact[1] > chin[1] and contact[2] < chin[2]
    from_above = space.target(BodyPoint("contact", "chin", Direction(vertical="up")), "right")
    assert np.allclose(from_above - chin, [0, 0, thickness / 2])


@pytest.mark.parametrize("side", SIDES)
def test_the_head_and_chest_are_within_reach_of_either_hand(space: SignSpace, side: str) -> None:
    for place in ("head", "ear", "eye", "nose", "mouth", "chin", "forehead", "temple",
                  "top-head", "cheek", "shoulder", "chest"):  # fmt: skip
        for proximity in ("near", "contact"):
            resolved = space.resolve(BodyPoint(proximity, place), side)  # type: ignore[arg-type]
            assert resolved.reachable, (side, resolved.label)


def test_the_other_arm_is_touched_where_it_is_posed(space: SignSpace, avatar: Avatar) -> None:
    q = np.array(avatar.rest_q)
    q[list(avatar.arm_indices("left"))] = np.radians([40, 0, 40, 100, 0, 0, 0])
    wrist_rest = space.target(BodyPoint("contact", "wrist"), "right")
    wrist_posed = space.target(BodyPoint("contact", "wrist"), "right", q)
    assert np.linalg.norm(wrist_posed - wrist_rest) > 0.2
    for place in ("forearm", "wrist", "hand"):
        assert space.resolve(BodyPoint("contact", place), "right", q).reachable


def test_bad_queries_are_errors_that_say_what_is_wrong(space: SignSpace) -> None:
    with pytest.raises(AvatarError, match="not a body location"):
        space.target(BodyPoint("near", "knee"), "right")
    with pytest.raises(AvatarError, match="finite"):
        space.is_reachable("right", np.array([np.nan, 0, 0]))
    with pytest.raises(AvatarError, match="side"):
        space.target(SpacePoint(Direction("left")), "middle")  # type: ignore[arg-type]
