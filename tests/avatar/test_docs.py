"""docs/space.md shows the coordinates the code computes (a golden check on the docs)."""

from __future__ import annotations

from pathlib import Path

from reactive_gest.avatar import SignSpace, load_avatar
from reactive_gest.avatar.space_table import body_table, space_table

DOC = Path(__file__).parents[2] / "docs" / "space.md"


def test_space_doc_tables_match_the_default_avatar() -> None:
    space = SignSpace(load_avatar())
    text = DOC.read_text(encoding="utf-8")
    for line in space_table(space, "right") + body_table(space, "right"):
        assert line in text, (
            f"docs/space.md is stale; regenerate with `reactive-gest space --table`:\n{line}"
        )
