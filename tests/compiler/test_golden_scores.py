"""Golden files: every example compiled to the quantitative text form, and read back.

Regenerate with REACTIVE_GEST_UPDATE_GOLDEN=1 after a deliberate change to the compiler,
the avatar or the timing fit (and read the diff)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from reactive_gest.compiler.pipeline import prepare
from reactive_gest.score import parse_score
from reactive_gest.score.printer import format_score

ROOT = Path(__file__).parents[2]
GOLDEN = Path(__file__).parent / "golden"
EXAMPLES = sorted((ROOT / "examples").glob("*.qsl"))


@pytest.fixture(autouse=True)
def _at_the_root(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)  # origins read examples/<name>.qsl, wherever pytest runs


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_compiles_to_its_golden_score(path: Path) -> None:
    prepared = prepare([f"examples/{path.name}"])
    assert prepared.score is not None, [prepared.render(d) for d in prepared.errors]
    actual = format_score(prepared.score)
    golden = GOLDEN / f"{path.stem}.score"
    if os.environ.get("REACTIVE_GEST_UPDATE_GOLDEN"):
        GOLDEN.mkdir(exist_ok=True)
        golden.write_text(actual)
    assert golden.exists(), (
        f"no golden file for {path.name}: run with REACTIVE_GEST_UPDATE_GOLDEN=1"
    )
    assert actual == golden.read_text()


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_compiled_example_reads_back_as_the_same_score(path: Path) -> None:
    prepared = prepare([f"examples/{path.name}"])
    assert prepared.score is not None
    text = format_score(prepared.score)
    again = parse_score(text, f"{path.stem}.score")
    assert again == prepared.score
    assert [p.origin for p in again.parts] == [p.origin for p in prepared.score.parts]


def test_every_golden_score_has_its_example() -> None:
    assert {p.stem for p in GOLDEN.glob("*.score")} == {p.stem for p in EXAMPLES}
