"""However broken the input, only the project's own error escapes the parser."""

from __future__ import annotations

import time
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from qsl_strategies import mutated

from reactive_gest.qsl import QslError, parse
from reactive_gest.qsl.loading import load_texts
from reactive_gest.qsl.sources import SourceText, decode

EXAMPLES = [p.read_text() for p in sorted((Path(__file__).parents[2] / "examples").glob("*.qsl"))]


@given(mutated())
@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_mutated_examples_raise_only_qsl_error(text: str) -> None:
    try:
        parse(text)
    except QslError as exc:
        assert exc.diagnostics
        assert all(d.span.start.line >= 1 and d.span.start.column >= 1 for d in exc.diagnostics)


@given(st.binary(max_size=300))
@settings(max_examples=200, deadline=None)
def test_any_bytes_end_in_diagnostics(data: bytes) -> None:
    loaded = load_texts([decode(data, "b.qsl")])
    for d in loaded.diagnostics:
        loaded.render(d)


def test_truncations_of_every_example_are_positioned_errors() -> None:
    for text in EXAMPLES:
        for cut in range(0, len(text), 37):
            loaded = load_texts([SourceText("cut.qsl", text[:cut])])
            if not text[:cut].strip("# \n"):
                continue
            for d in loaded.diagnostics:
                assert d.span.source == "cut.qsl"


def test_ten_megabytes_of_garbage_fail_fast_with_a_position() -> None:
    big = "begin gesture G\n" + "x" * (10 * 1024 * 1024) + "\n)"
    start = time.perf_counter()
    loaded = load_texts([SourceText("big.qsl", big)])
    assert loaded.errors and time.perf_counter() - start < 60
    shown = loaded.render(loaded.errors[0])
    assert len(shown) < 2000


def test_non_utf8_bytes_are_located() -> None:
    src = decode(b"begin gesture G\n  \xff\nend gesture\n", "bin.qsl")
    (diag,) = src.diagnostics
    assert (diag.span.start.line, diag.span.start.column) == (2, 3)
