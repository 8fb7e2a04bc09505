"""render, plot and export as a user runs them: outputs written, clear errors, exit codes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from visualizer_motions import phrase_motion

from reactive_gest.cli import main
from reactive_gest.cli.render_cmd import CAMERAS
from reactive_gest.motion import write_motion
from reactive_gest.visualizer import camera


@pytest.fixture(scope="module")
def motion_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("motion") / "phrase.npz"
    write_motion(path, phrase_motion(10, 10.0))
    return path


def test_render_writes_a_contact_sheet_and_reports_it(
    motion_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "sheet.png"
    assert main(["render", str(motion_file), "-o", str(out), "--size", "320x240",
                 "--camera", "top"]) == 0  # fmt: skip
    assert out.stat().st_size > 0
    assert "wrote" in capsys.readouterr().out


def test_plot_and_export_write_their_files(motion_file: Path, tmp_path: Path) -> None:
    assert main(["plot", str(motion_file), "-o", str(tmp_path / "p.png")]) == 0
    assert main(["export", str(motion_file), "-o", str(tmp_path / "m.bvh")]) == 0
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "m.bvh").read_text().startswith("HIERARCHY\nROOT base")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["render", "{bad}", "-o", "{tmp}/x.mp4"], "not a readable .npz motion file"),
        (["render", "{tmp}/absent.npz", "-o", "{tmp}/x.mp4"], "absent.npz: no such file"),
        (["render", "{good}", "-o", "{tmp}/x.avi"], "unknown output type '.avi'"),
        (
            ["render", "{good}", "-o", "{tmp}/x.mp4", "--size", "321x240"],
            "an MP4 needs an even size",
        ),
        (["render", "{good}", "-o", "{tmp}/x.gif", "--fps", "0"], "--fps 0.0 is outside"),
        (["plot", "{good}", "-o", "{tmp}/x.jpg"], "written as .png"),
        (["export", "{bad}", "-o", "{tmp}/x.bvh"], "not a readable"),
    ],
)
def test_user_mistakes_are_one_line_errors_with_exit_1(
    motion_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
    argv: list[str], message: str,
) -> None:  # fmt: skip
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    args = [a.format(bad=bad, tmp=tmp_path, good=motion_file) for a in argv]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err
    assert "Traceback" not in err


def test_bad_size_is_a_usage_error(motion_file: Path, tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["render", str(motion_file), "-o", str(tmp_path / "x.png"), "--size", "big"])
    assert exit_.value.code == 2


def test_the_command_lists_the_cameras_the_visualizer_has() -> None:
    assert CAMERAS == camera.CAMERAS
    for name in CAMERAS:
        view = camera.preset(name)
        assert np.linalg.norm(view.eye - view.center) > 1.0
