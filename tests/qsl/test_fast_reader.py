"""The fast reader gives lark's result exactly, or leaves the text to lark."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from qsl_strategies import documents, mutated, relaid, same_reading

from reactive_gest.qsl import ast
from reactive_gest.qsl.formatter import format_document
from reactive_gest.qsl.parser import parse_source, parse_source_fast, parse_source_lark

ROOT = Path(__file__).parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.qsl"))
_SETTINGS = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def agree_or_decline(text: str) -> bool:
    """True when the fast reader read ``text`` (and then it must agree with lark)."""
    fast = parse_source_fast(text, "t.qsl")
    if fast is None:
        return False
    lark = parse_source_lark(text, "t.qsl")
    assert same_reading(fast, lark), text
    return True


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_every_example_is_read_by_the_fast_reader_as_lark_reads_it(path: Path) -> None:
    assert agree_or_decline(path.read_text())


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_windows_line_ends_take_the_fast_path_too(path: Path) -> None:
    assert agree_or_decline(path.read_text().replace("\n", "\r\n"))


def test_a_carriage_return_that_ends_no_line_is_left_to_lark() -> None:
    assert not agree_or_decline("begin gesture G\r end gesture\n")


def test_the_benchmark_lexicon_takes_the_fast_path() -> None:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from parse import lexicon_text  # type: ignore[import-not-found]
    finally:
        sys.path.pop(0)
    assert agree_or_decline(lexicon_text(300))


@given(documents)
@_SETTINGS
def test_formatted_random_trees_read_the_same_by_both(doc: ast.Document) -> None:
    # canonical text is what the fast reader is for: it must take it, not leave it
    assert agree_or_decline(format_document(doc))


@given(st.data(), documents)
@_SETTINGS
def test_relaid_random_trees_read_the_same_or_are_declined(
    data: st.DataObject, doc: ast.Document
) -> None:
    agree_or_decline(data.draw(relaid(format_document(doc))))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
@pytest.mark.parametrize("separator", ["\n", "  # note\n", " #\n"], ids=repr)
def test_a_line_end_in_any_gap_of_an_example_is_read_as_lark_reads_it(
    path: Path, separator: str
) -> None:
    text = path.read_text()
    gaps = [m.span() for m in re.finditer(r"[ \t]+|(?<=[(,])|(?=[),])", text)]
    for start, end in gaps[::3] if len(gaps) > 300 else gaps:
        agree_or_decline(text[:start] + separator + text[end:])


@given(mutated())
@_SETTINGS
def test_randomly_edited_examples_read_the_same_or_are_declined(text: str) -> None:
    agree_or_decline(text)


def test_warnings_alone_keep_the_fast_path_and_errors_go_to_lark() -> None:
    warned = "begin seq-gestem\n  pointing(point(up-right))\nend seq-gestem\n"
    assert parse_source(warned) == parse_source_fast(warned)
    wrong = "begin seq-gestem\n  pointing(point(left-right))\nend seq-gestem\n"
    fast = parse_source_fast(wrong)
    assert fast is not None and not fast.ok
    assert same_reading(fast, parse_source_lark(wrong))


@pytest.mark.parametrize(
    "text",
    [
        "parbegin elementary-gesture\nparent elementary-gesture\n",
        'begin gesture ""\nend gesture\n',
        "begin seq-gestem\n  wave(point(up), point(up), point(up), 2.5)\nend seq-gestem\n",
        "begin gesture G\n  repeat(1e999) a\nend gesture\n",
        "begin seq-gestem a\n b\n configuration(fist, f-spread(index, index))\nend seq-gestem",
        "begin gesture G left-arm right-arm\nend gesture\n",
    ],
)
def test_local_errors_and_warnings_are_lark_s(text: str) -> None:
    assert agree_or_decline(text)


def test_blanks_and_comments_at_the_end_of_a_text_are_read_in_one_pass() -> None:
    text = "begin gesture G\nend gesture" + " \t" * 200_000
    assert agree_or_decline(text)
    assert agree_or_decline(text + "# the end")
    assert agree_or_decline(text + "\n" + " " * 100_000 + "\n")
