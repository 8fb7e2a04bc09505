"""What a client can make big is refused early, with a message that gives the limit."""

from __future__ import annotations

from pathlib import Path

import pytest

from reactive_gest.score import ScoreError, load_score, loading, parser, read_score


def test_text_over_the_size_limit_is_refused_before_parsing(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(parser, "MAX_SCORE_CHARS", 1000)
    result = read_score('score root "A"\n' + "#" * 2000, "big.score")
    assert [d.headline() for d in result.diagnostics] == [
        "big.score:1:1: error: score text too large (2015 characters; limit 1000)"
    ]


def test_a_line_over_the_length_limit_is_refused_before_parsing() -> None:
    text = 'score root "A"\npart "A" seq-gestem right-arm\n  name "' + "x" * 200_000 + '"\n'
    assert [d.headline() for d in read_score(text, "long.score").diagnostics] == [
        "long.score:3:1: error: line too long (200009 characters; limit 100000)"
    ]


def test_file_over_the_size_limit_is_refused_before_reading(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(loading, "MAX_SCORE_BYTES", 3 * 1024 * 1024)
    big = tmp_path / "big.score"
    big.write_bytes(b"#" * (4 * 1024 * 1024))
    with pytest.raises(ScoreError, match=r"file too large \(4194304 bytes; limit 3 MiB\)"):
        load_score(big)


def test_bytes_that_are_not_utf8_are_located(tmp_path: Path) -> None:
    bad = tmp_path / "latin.score"
    bad.write_bytes(b'score root "A"\npart "\xe9" seq-gestem right-arm\n')
    with pytest.raises(ScoreError, match=r"latin.score:2:7: error: the file is not UTF-8 text"):
        load_score(bad)


def test_a_huge_repeat_or_exponent_is_an_error_not_a_crash() -> None:
    text = 'score root "A"\npart "A" seq-gestem right-arm\n  repeat ' + "9" * 5000 + "\n"
    assert "is too large" in read_score(text).diagnostics[0].message
    text = 'score root "A"\npart "A" seq-gestem right-arm\n  start at 1e9999999999 s\n'
    assert read_score(text).diagnostics[0].message == "number '1e9999999999' is too large"
