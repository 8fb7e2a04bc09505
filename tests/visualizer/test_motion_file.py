"""The motion file contract: what the engine writes, every tool reads back the same."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from visualizer_motions import phrase_motion

from reactive_gest.motion import (
    Motion,
    MotionFileError,
    read_motion,
    write_motion,
)

ARRAYS = ("t", "q", "q_min", "q_max", "points", "palm_normal", "metacarpus", "locations")


@pytest.fixture(scope="module")
def motion() -> Motion:
    return phrase_motion(12, 20.0)


def test_round_trip_keeps_every_array_and_event(motion: Motion, tmp_path: Path) -> None:
    path = tmp_path / "m.npz"
    write_motion(path, motion)
    back = read_motion(path)
    for name in ARRAYS:
        assert np.array_equal(getattr(back, name), getattr(motion, name)), name
    for name in ("joint_names", "point_names", "location_names", "events", "score", "rate",
                 "height", "dominant"):  # fmt: skip
        assert getattr(back, name) == getattr(motion, name), name


def test_file_holds_no_pickled_objects_and_fixed_width_strings(
    motion: Motion, tmp_path: Path
) -> None:
    path = tmp_path / "m.npz"
    write_motion(path, motion)
    with np.load(path, allow_pickle=False) as data:
        assert data["joint_names"].dtype.kind == "U"
        assert data["events"].shape == ()
        assert json.loads(str(data["events"]))[0] == {"t": 0.0, "kind": "started",
                                                      "id": "Thank you", "arm": "right"}  # fmt: skip


def _rewrite(src: Path, dst: Path, **changes: object) -> None:
    with np.load(src, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    for key, value in changes.items():
        if value is None:
            del arrays[key]
        else:
            arrays[key] = value  # type: ignore[assignment]
    np.savez(dst, **arrays)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"q": None}, "missing array 'q'"),
        ({"q": np.zeros((3, 2))}, "array 'q' has shape (3, 2)"),
        ({"t": np.array([0.0, 0.1, 0.1] + [0.2] * 9)}, "'t' is not increasing at row 2"),
        ({"points": np.full((12, 101, 3), np.nan)}, "'points' holds a NaN"),
        (
            {"events": np.array('[{"t": 0, "kind": "begun", "id": "x"}]')},
            "event 0: 'kind' 'begun' is not one of",
        ),
        ({"events": np.array("not json")}, "'events' is not JSON"),
        ({"dominant": np.array("both")}, "'dominant' must be 'left' or 'right'"),
        ({"joint_names": np.arange(54.0)}, "'joint_names' must be a 1-D string array"),
        ({"events": np.array([1, 2], dtype=object)}, "not a readable .npz motion file"),
    ],
)
def test_bad_file_is_one_error_naming_file_and_array(
    motion: Motion, tmp_path: Path, change: dict[str, object], message: str
) -> None:
    good, bad = tmp_path / "good.npz", tmp_path / "bad.npz"
    write_motion(good, motion)
    _rewrite(good, bad, **change)
    with pytest.raises(MotionFileError) as err:
        read_motion(bad)
    assert str(err.value).startswith(str(bad))
    assert message in str(err.value)


def test_not_an_npz_and_missing_file_are_clear_errors(tmp_path: Path) -> None:
    junk = tmp_path / "junk.npz"
    junk.write_text("hello")
    with pytest.raises(MotionFileError, match="not a readable"):
        read_motion(junk)
    with pytest.raises(MotionFileError, match="no such file"):
        read_motion(tmp_path / "absent.npz")


def test_writer_refuses_a_motion_that_breaks_the_contract(motion: Motion) -> None:
    with pytest.raises(MotionFileError, match="'palm_normal' has shape"):
        dataclasses.replace(motion, palm_normal=np.zeros((12, 3, 3)))
