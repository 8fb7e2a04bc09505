"""Files made to hurt the readers: each command answers with one clear error, fast, with
bounded memory, and never a traceback or a hang."""

from __future__ import annotations

import io
import os
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from visualizer_motions import phrase_motion

from reactive_gest.motion import write_motion

MOTION_READERS = (["render", "-o", "out.png"], ["plot", "-o", "out.png"], ["export", "-o", "o.bvh"])


def npy_header(descr: str, shape: tuple[int, ...]) -> bytes:
    d = str({"descr": descr, "fortran_order": False, "shape": shape})
    d += " " * ((64 - (11 + len(d)) % 64) % 64) + "\n"
    return b"\x93NUMPY\x01\x00" + len(d).to_bytes(2, "little") + d.encode("latin1")


def motion_with(path: Path, tmp: Path, replace: dict[str, bytes]) -> Path:
    """A valid motion file with some members replaced by raw .npy bytes."""
    base = tmp / "base.npz"
    write_motion(base, phrase_motion())
    with zipfile.ZipFile(base) as src, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as out:
        for info in src.infolist():
            key = info.filename.removesuffix(".npy")
            out.writestr(info.filename, replace.get(key, src.read(info)))
    return path


def npy_of(value: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, value, allow_pickle=False)
    return buf.getvalue()


def run(tmp: Path, *args: str) -> tuple[subprocess.CompletedProcess[str], float]:
    """The command's result and its seconds."""
    start = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-m", "reactive_gest", *args], cwd=tmp, text=True,
        capture_output=True, timeout=30,
    )  # fmt: skip
    return done, time.monotonic() - start


def assert_refused(done: subprocess.CompletedProcess[str], seconds: float, *words: str) -> None:
    assert done.returncode == 1, (done.stdout, done.stderr)
    assert "Traceback" not in done.stderr and "error" in done.stderr, done.stderr
    for word in words:
        assert word in done.stderr, done.stderr
    assert seconds < 10


HOSTILE_MOTIONS = {
    "events nested 100,000 deep": ({"events": npy_of(np.array("[" * 100_000 + "]" * 100_000))},
                                   "events"),
    "events with a 5,000-digit integer": ({"events": npy_of(np.array("[" + "9" * 5000 + "]"))},
                                          "events"),
    "a header claiming 1e11 rows": ({"q": npy_header("<f8", (10**11, 54))}, "declares"),
    "a header claiming 9.5 M frames": ({"t": npy_header("<f8", (9_500_000,))}, "declares"),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(HOSTILE_MOTIONS))
@pytest.mark.parametrize("reader", MOTION_READERS, ids=lambda r: r[0])
def test_hostile_motion_files_are_refused(tmp_path: Path, name: str, reader: list[str]) -> None:
    members, word = HOSTILE_MOTIONS[name]
    path = motion_with(tmp_path / "bad.npz", tmp_path, members)
    done, seconds = run(tmp_path, reader[0], str(path), *reader[1:])
    assert_refused(done, seconds, word)


def special_files(tmp: Path) -> list[Path]:
    fifo = tmp / "fifo"
    os.mkfifo(fifo)
    return [Path("/dev/zero"), fifo]


@pytest.mark.parametrize(
    "command",
    [
        ["check"],
        ["fmt"],
        ["parse", "--json"],
        ["compile"],
        ["score", "check"],
        ["render", "-o", "x.png"],
    ],
    ids=" ".join,
)
def test_devices_and_pipes_are_refused_without_reading_them(
    tmp_path: Path, command: list[str]
) -> None:
    for special in special_files(tmp_path):
        suffix = {"score": ".score", "render": ".npz"}.get(command[0], ".qsl")
        link = tmp_path / f"in{suffix}"
        link.unlink(missing_ok=True)
        link.symlink_to(special)
        at = 2 if command[0] in ("score", "parse") else 1  # the file after the subcommand
        done, seconds = run(tmp_path, *command[:at], str(link), *command[at:])
        assert_refused(done, seconds, "not a regular file")


def test_a_score_of_too_many_parts_is_refused_before_it_is_parsed(tmp_path: Path) -> None:
    part = 'part "p{i}" seq-gestem right-arm\n  estimate at 0 s for 0.7 s\n'
    path = tmp_path / "many.score"
    path.write_text("score 1\n\n" + "".join(part.format(i=i) for i in range(100_001)))
    done, seconds = run(tmp_path, "score", "check", str(path))
    assert_refused(done, seconds, "parts")
    assert seconds < 5


def test_a_json_score_with_a_huge_integer_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "big.json"
    path.write_text('{"version": ' + "9" * 5000 + "}")
    done, seconds = run(tmp_path, "score", "check", str(path))
    assert_refused(done, seconds)


def test_a_qsl_file_over_the_bound_is_refused_at_once(tmp_path: Path) -> None:
    path = tmp_path / "big.qsl"
    path.write_text("# padding\n" * 300_000)
    done, seconds = run(tmp_path, "check", str(path))
    assert_refused(done, seconds, "too large")
    assert seconds < 5
