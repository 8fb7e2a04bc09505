"""`simulate` and `render` of BML files, as a user runs them."""

from __future__ import annotations

import re
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import imageio_ffmpeg
import pytest

from reactive_gest.motion import read_motion

FIRST = """<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="one" characterId="Ada">
  <speech id="s"><text>Hello there, <sync id="m"/>look at this.</text></speech>
  <gesture id="g" lexeme="POINT" stroke="s:m"/>
</bml>"""
SECOND = """<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="two" composition="REPLACE">
  <gesture id="b" lexeme="BEAT"/>
</bml>"""


def cli(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(Path(__file__).resolve().parents[2] / ".venv/bin/reactive-gest"), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


def blocks(tmp_path: Path) -> tuple[Path, Path]:
    one, two = tmp_path / "one.bml", tmp_path / "two.bml"
    one.write_text(FIRST)
    two.write_text(SECOND)
    return one, two


def test_simulate_blocks_at_their_times_with_the_feedback_on_the_motion_clock(
    tmp_path: Path,
) -> None:
    one, two = blocks(tmp_path)
    done = cli(
        tmp_path,
        "simulate",
        str(one),
        str(two),
        "--at",
        "0,1.2",
        "-o",
        "m.npz",
        "--feedback",
        "f.xml",
    )
    assert done.returncode == 0, done.stderr
    lines = (tmp_path / "f.xml").read_text().splitlines()
    elements = [ET.fromstring(line) for line in lines]  # one element per line
    progress = {
        e.get("id"): float(e.get("globalTime", "nan"))
        for e in elements
        if e.tag.endswith("Progress")
    }
    # REPLACE at 1.2 s cuts the first block short there and starts the second
    assert progress["one:end"] == pytest.approx(1.2, abs=0.011)
    assert progress["two:start"] == pytest.approx(1.2, abs=0.011)
    prediction = next(e for e in elements if e.tag.endswith("predictionFeedback"))
    assert "espeak-ng" in prediction[0].attrib.values()  # the speech timing used
    motion = read_motion(tmp_path / "m.npz")
    assert motion.t[0] <= progress["one:start"] and motion.t[-1] >= progress["two:end"]
    started = {e.key: e.t for e in motion.events if e.kind == "started"}
    assert started["two"] == pytest.approx(progress["two:start"], abs=1e-6)


def test_render_puts_the_speech_in_the_video(tmp_path: Path) -> None:
    one, _ = blocks(tmp_path)
    done = cli(tmp_path, "render", str(one), "-o", "v.mp4", "--size", "160x120")
    assert done.returncode == 0, done.stderr
    probe = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-i", str(tmp_path / "v.mp4")],
        capture_output=True,
        text=True,
    )
    streams = re.findall(r"Stream #0:\d.*?: (\w+):", probe.stderr)
    assert streams == ["Video", "Audio"]


def test_bad_bml_files_and_arguments_are_one_line_errors(tmp_path: Path) -> None:
    one, _ = blocks(tmp_path)
    (tmp_path / "bad.bml").write_text("<bml id='x'><speech></bml>")
    (tmp_path / "x.qsl").write_text("")
    for args in (
        ["simulate", "bad.bml", "-o", "m.npz"],
        ["simulate", str(one), "--at", "0,1", "-o", "m.npz"],
        ["simulate", str(one), "x.qsl", "-o", "m.npz"],
    ):
        done = cli(tmp_path, *args)
        assert "Traceback" not in done.stderr
        assert done.returncode in (1, 2) or "PARSING_FAILURE" in done.stderr, args
    bad = cli(tmp_path, "simulate", "bad.bml", "-o", "m.npz", "--feedback", "f.xml")
    assert "PARSING_FAILURE" in (tmp_path / "f.xml").read_text()
    assert bad.returncode == 1 and "no BML block to perform" in bad.stderr
