"""Golden files: each example's AST as JSON. Regenerate with REACTIVE_GEST_UPDATE_GOLDEN=1."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from reactive_gest.qsl import parse
from reactive_gest.qsl.ast_json import to_json

ROOT = Path(__file__).parents[2]
GOLDEN = Path(__file__).parent / "golden"
EXAMPLES = sorted((ROOT / "examples").glob("*.qsl"))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_ast_matches_its_golden_json(path: Path) -> None:
    doc = parse(path.read_text(), f"examples/{path.name}")
    actual = json.dumps(to_json(doc), indent=2, ensure_ascii=False) + "\n"
    golden = GOLDEN / f"{path.stem}.json"
    if os.environ.get("REACTIVE_GEST_UPDATE_GOLDEN"):
        golden.write_text(actual)
    assert golden.exists(), (
        f"no golden file for {path.name}: run with REACTIVE_GEST_UPDATE_GOLDEN=1"
    )
    assert actual == golden.read_text()


def test_every_golden_file_has_its_example() -> None:
    assert {p.stem for p in GOLDEN.glob("*.json")} == {p.stem for p in EXAMPLES}
