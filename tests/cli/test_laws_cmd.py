"""`reactive-gest laws --out DIR`: the report's structure, and that its raw samples refit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from reactive_gest.cli import main
from reactive_gest.laws.measures import fitts_index, line_fit


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any], int]:
    out = tmp_path_factory.mktemp("laws")
    code = main(["laws", "--out", str(out), "--quiet"])
    return out, json.loads((out / "laws.json").read_text()), code


def test_laws_writes_json_and_the_four_plots(report: tuple[Path, dict[str, Any], int]) -> None:
    out, data, code = report
    assert code == 0
    assert {p.name for p in out.glob("*.png")} == {
        "fitts.png",
        "pointing_profiles.png",
        "power_law.png",
        "coarticulation.png",
    }
    assert {"fitts", "power_law", "coarticulation", "steps", "timing", "verdicts"} <= data.keys()
    for verdict in data["verdicts"].values():
        assert {"what", "value", "goal", "met", "missed_by"} <= verdict.keys()
        assert verdict["met"] == (verdict["missed_by"] == 0.0)


def test_the_raw_pointing_samples_refit_to_the_reported_fitts_law(
    report: tuple[Path, dict[str, Any], int],
) -> None:
    _, data, _ = report
    done = [s for s in data["fitts"]["samples"] if s["time"] is not None]
    assert len({s["distance"] for s in done}) >= 4 and len({s["accuracy"] for s in done}) >= 3
    ids = fitts_index(
        np.array([s["distance"] for s in done]), np.array([s["accuracy"] for s in done])
    )
    fit = line_fit(ids, np.array([s["time"] for s in done]))
    assert fit.slope == pytest.approx(data["fitts"]["fit"]["b"])
    assert fit.r == pytest.approx(data["fitts"]["fit"]["r"])
    for s in done:  # the time is when the sampled palm first entered the sphere
        t, palm = np.array(s["t"]), np.array(s["palm"])
        inside = np.linalg.norm(palm - np.array(s["goal"]), axis=1) <= s["accuracy"] + 1e-6
        assert t[int(np.argmax(inside))] == pytest.approx(s["time"], abs=1e-6)


def test_laws_refuses_a_file_as_output_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["laws", "--out", str(f)]) == 2
    assert "not a folder" in capsys.readouterr().err
