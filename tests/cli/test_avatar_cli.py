"""``reactive-gest avatar`` and ``reactive-gest space`` as a user runs them."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from reactive_gest.avatar import load_avatar
from reactive_gest.cli import main


def test_exported_urdf_loads_in_another_library_at_the_asked_height(tmp_path: Path) -> None:
    out = tmp_path / "small.urdf"
    result = subprocess.run(
        [sys.executable, "-m", "reactive_gest", "avatar", "--urdf", str(out), "--height", "1.6",
         "--dominant", "left"],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    robot = yourdfpy.URDF.load(str(out), load_meshes=False)
    assert np.isclose(robot.get_transform("top_head", robot.base_link)[2, 3], 1.6)
    assert "left_handed" in out.read_text()
    again = load_avatar(urdf=out, height=1.6)
    assert np.isclose(again.arm("right").reach, load_avatar(height=1.6).arm("right").reach)


def test_describe_lists_every_joint_with_limits_and_every_frame(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["avatar", "--describe"]) == 0
    text = capsys.readouterr().out
    avatar = load_avatar()
    for name in avatar.joint_names + avatar.frame_names:
        assert f" {name} " in text or text.count(f"{name} ") > 0
    assert "right_elbow_flexion                   0.0    170.0  right arm" in text
    assert "= 0.6667 x left_little_flexion2" in text


def test_space_plot_writes_a_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "space.png"
    assert main(["space", "--plot", str(out), "--side", "left"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_space_table_marks_what_is_out_of_reach(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["space", "--table"]) == 0
    text = capsys.readouterr().out
    forward = next(line for line in text.splitlines() if line.startswith("| forward |"))
    assert forward.count("out of reach") == 1 and forward.rstrip(" |").endswith("(out of reach)")
    assert "| chin | `chin` |" in text


def test_a_bad_avatar_file_is_one_clear_line_and_exit_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot><joint name='j' type='revolute'/></robot>")
    assert main(["avatar", "--describe", "--from", str(bad)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"error: {bad}: joint 'j': needs <parent link=...>")
    assert "Traceback" not in err
    assert main(["space", "--plot", str(tmp_path / "x.jpg")]) == 2
