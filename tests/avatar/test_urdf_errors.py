"""A bad avatar file fails with the file and the element named, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from reactive_gest.avatar import Avatar, AvatarError, load_avatar
from reactive_gest.avatar.model import shipped_urdf_text


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    return path


def test_a_missing_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(AvatarError, match=r"nowhere\.urdf: cannot read"):
        load_avatar(urdf=tmp_path / "nowhere.urdf")


def test_malformed_xml_is_reported_with_its_position(tmp_path: Path) -> None:
    path = write(tmp_path, shipped_urdf_text()[:500])
    with pytest.raises(AvatarError, match=r"bad\.urdf: not well-formed XML .*line"):
        load_avatar(urdf=path)


def test_a_joint_with_min_above_max_is_named(tmp_path: Path) -> None:
    text = shipped_urdf_text().replace(
        'lower="-0.174532925199" upper="3.14159265359"', 'lower="1" upper="0.5"', 1
    )
    assert text != shipped_urdf_text()
    with pytest.raises(
        AvatarError,
        match=r"bad\.urdf: joint 'right_shoulder_flexion': <limit> has lower 1.0 > upper 0.5",
    ):
        load_avatar(urdf=write(tmp_path, text))


def test_a_joint_naming_an_unknown_link_is_named(tmp_path: Path) -> None:
    text = shipped_urdf_text().replace(
        '<parent link="right_elbow"/>', '<parent link="right_elbw"/>', 1
    )
    with pytest.raises(
        AvatarError,
        match=r"joint 'right_forearm_rotation': parent link 'right_elbw' is not defined",
    ):
        load_avatar(urdf=write(tmp_path, text))


def test_a_missing_body_location_is_named(tmp_path: Path) -> None:
    text = shipped_urdf_text().replace('"chin"', '"jaw"')
    with pytest.raises(AvatarError, match=r"bad\.urdf: the avatar has no link 'chin'"):
        load_avatar(urdf=write(tmp_path, text))


def test_unsupported_joint_types_and_bad_numbers_are_named(tmp_path: Path) -> None:
    text = shipped_urdf_text().replace(
        'name="right_elbow_flexion" type="revolute"', 'name="right_elbow_flexion" type="prismatic"'
    )
    with pytest.raises(
        AvatarError, match="joint 'right_elbow_flexion': type 'prismatic' is not supported"
    ):
        load_avatar(urdf=write(tmp_path, text))
    text = shipped_urdf_text().replace(
        '<origin xyz="0 0 -0.3255"/>', '<origin xyz="0 zero -0.3255"/>', 1
    )
    with pytest.raises(AvatarError, match="is not 3 numbers"):
        load_avatar(urdf=write(tmp_path, text))


def test_unknown_frame_and_joint_names_are_errors(avatar: Avatar) -> None:
    with pytest.raises(AvatarError, match="unknown frame 'left_knee'"):
        avatar.frame_index("left_knee")
    with pytest.raises(AvatarError, match="unknown joint 'x'"):
        avatar.joint_index("x")
    with pytest.raises(AvatarError, match="side 'up'"):
        avatar.arm("up")  # type: ignore[arg-type]


def test_a_loaded_file_round_trips_to_the_same_avatar(tmp_path: Path, avatar: Avatar) -> None:
    path = write(tmp_path, shipped_urdf_text())
    again = load_avatar(urdf=path)
    assert again.joint_names == avatar.joint_names and again.frame_names == avatar.frame_names
    assert (again.locations == avatar.locations).all()
