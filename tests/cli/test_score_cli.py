"""`reactive-gest score check|fmt` as a user runs it: exit codes, messages, files intact."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[2]
EXAMPLE = ROOT / "examples" / "wave_hello.score"
BAD = ROOT / "tests" / "score" / "bad"


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(Path(sys.executable).with_name("reactive-gest")), "score", *args],
        capture_output=True,
        text=True,
        timeout=60,
        # Not the repository root, whose reactive_gest/ folder would shadow the installed
        # package (and its folders mapped from modules/, protocols/, visualizer/).
        cwd=Path(__file__).parent,
    )


def test_check_passes_on_the_example() -> None:
    result = run("check", str(EXAMPLE))
    assert result.returncode == 0, result.stderr
    assert result.stdout == "ok: 1 file, 9 parts, 6 targets\n"
    assert run("fmt", "--check", str(EXAMPLE)).returncode == 0  # comments and all


def test_check_reports_every_bad_file_with_position_and_fails() -> None:
    files = [str(BAD / "trigger_cycle.score"), str(BAD / "wrong_unit.score"), str(EXAMPLE)]
    result = run("check", *files)
    assert result.returncode == 1
    assert f'{files[0]}:5:3: error: part "B" can never start' in result.stderr
    assert f"{files[1]}:4:56: error: 'm' is not a unit of time (s or ms)" in result.stderr
    assert result.stderr.rstrip().endswith("failed: 2 errors in 3 files")
    assert "Traceback" not in result.stderr


def test_check_reads_the_json_form_and_names_json_paths(tmp_path: Path) -> None:
    made = run("fmt", "--json", str(EXAMPLE))
    assert made.returncode == 0
    good = tmp_path / "hello.json"
    good.write_text(made.stdout)
    assert run("check", str(good)).returncode == 0
    obj = json.loads(made.stdout)
    obj["parts"][3]["track"]["targets"][0]["accuracy"] = 0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(obj))
    result = run("check", str(bad))
    assert result.returncode == 1
    assert f"{bad}: error: $.parts[3].track.targets[0].accuracy: part" in result.stderr


def test_fmt_prints_canonical_text_that_checks(tmp_path: Path) -> None:
    messy = tmp_path / "messy.score"
    messy.write_text(
        'score root "A"\npart "A" seq-gestem left-arm repeat 2 start at 1000 ms\n'
        "track left-arm\nspatial (0,0.3,1.2) m accuracy 2 cm\n"
    )
    result = run("fmt", str(messy))
    assert result.returncode == 0, result.stderr
    assert result.stdout == (
        'score root "A"\n\npart "A" seq-gestem left-arm\n  start at 1 s\n  repeat 2\n'
        "  track left-arm\n    spatial (0, 0.3, 1.2) m accuracy 0.02 m window 0 s\n"
    )
    assert run("fmt", "--check", str(messy)).returncode == 1
    assert run("fmt", "--write", str(messy)).returncode == 0
    assert messy.read_text() == result.stdout
    assert run("fmt", "--check", str(messy)).returncode == 0


def test_fmt_refuses_a_bad_file_and_leaves_it_intact() -> None:
    path = BAD / "duplicate_key.score"
    before = path.read_text()
    result = run("fmt", "--write", str(path))
    assert result.returncode == 1
    assert "nothing formatted" in result.stderr
    assert path.read_text() == before


def test_json_that_is_not_a_score_fails_cleanly(tmp_path: Path) -> None:
    for n, content in enumerate(["{", "[]", "[" * 100_000, '{"format": 1}']):
        path = tmp_path / f"junk{n}.json"
        path.write_text(content)
        result = run("check", str(path))
        assert result.returncode == 1, content[:10]
        assert f"{path}" in result.stderr and "Traceback" not in result.stderr


def test_missing_file_folder_and_usage_errors(tmp_path: Path) -> None:
    result = run("check", str(tmp_path / "none.score"), str(tmp_path))
    assert result.returncode == 1
    assert "cannot read the file" in result.stderr and "is a folder" in result.stderr
    assert run().returncode == 2
    assert run("fmt").returncode == 2
