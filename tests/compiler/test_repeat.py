"""`repeat(n) A B` repeats the sequence A B n times (the paper: "a sequence of gestural
description to be repeated"), not each part n times in a row."""

from __future__ import annotations

from perform_helpers import performed, prepared

LEXICON = """begin seq-gestem A
  pointing(point(right-forward, medial))
end seq-gestem

begin seq-gestem B
  pointing(point(forward-up, medial))
end seq-gestem

begin gesture GA
  parbegin elementary-gesture right-arm
    A
  parend elementary-gesture
end gesture

begin gesture GB
  parbegin elementary-gesture right-arm
    B
  parend elementary-gesture
end gesture
"""


def _phrase(rule: str) -> str:
    return (
        LEXICON
        + f"""
begin phrase Twice
  {rule}
  GA
  GB
end phrase
"""
    )


def _children(text: str) -> list[tuple[str | None, int]]:
    score = prepared(text).score
    assert score is not None
    root = score.part(score.root)
    return [(score.part(k).name, score.part(k).repeat) for k in root.children]


def test_a_repeated_sequence_runs_whole_n_times() -> None:
    assert _children(_phrase("repeat(2) GA GB")) == [("GA", 1), ("GB", 1), ("GA", 1), ("GB", 1)]
    motion = performed(_phrase("repeat(3) GA GB"))
    order = [e.id for e in motion.events if e.kind == "started" and e.id in ("GA", "GB")]
    assert order == ["GA", "GB"] * 3


def test_one_part_repeated_keeps_its_run_count() -> None:
    assert _children(_phrase("repeat(2) GB")) == [("GA", 1), ("GB", 2)]
