"""Whatever text, bytes or JSON comes in, the only exception is the project's own error."""

from __future__ import annotations

import json
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from score.score_strategies import scores

from reactive_gest.score import (
    ScoreError,
    ScoreJsonError,
    format_score,
    load_score,
    parse_score,
    read_score,
    score_from_json,
    score_to_json,
)
from reactive_gest.score import model as m

_WORDS = st.sampled_from(
    [
        "score",
        "root",
        "part",
        "track",
        "spatial",
        "(",
        ")",
        ",",
        "m",
        "%",
        '"',
        "\\",
        "#",
        "\n",
        " ",
        "1e400",
        "-0",
        "children",
        "start",
        "after-end",
        "from",
        "a:1:2",
        "deg",
    ]
)
_noise = st.text(max_size=200) | st.lists(_WORDS, max_size=60).map(" ".join)


def _only_score_errors(text: str) -> None:
    read_score(text, "fuzz.score")
    try:
        parse_score(text, "fuzz.score")
    except ScoreError as exc:
        assert exc.diagnostics
        assert all(d.span.source == "fuzz.score" for d in exc.diagnostics)
        last_line = text.count("\n") + 1
        assert all(1 <= d.span.start.line <= last_line for d in exc.diagnostics)


@settings(max_examples=300, deadline=None)
@given(_noise)
def test_random_text_gives_only_score_errors(text: str) -> None:
    _only_score_errors(text)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scores(max_parts=5), st.data())
def test_damaged_valid_files_give_only_score_errors(score: m.Score, data: st.DataObject) -> None:
    text = format_score(score)
    start = data.draw(st.integers(0, len(text)))
    end = data.draw(st.integers(start, min(len(text), start + 30)))
    insert = data.draw(_noise)
    _only_score_errors(text[:start] + insert + text[end:])


@settings(max_examples=50, deadline=None)
@given(st.binary(max_size=300))
def test_random_bytes_on_disk_give_only_score_errors(tmp_path_factory: object, data: bytes) -> None:
    path = Path(str(tmp_path_factory.mktemp("fuzz"))) / "x.score"  # type: ignore[attr-defined]
    path.write_bytes(data)
    try:
        load_score(path)
    except ScoreError as exc:
        assert exc.diagnostics


_json = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=20,
)


@settings(max_examples=200, deadline=None)
@given(_json)
def test_random_json_gives_only_score_json_errors(obj: object) -> None:
    try:
        score_from_json(obj)
    except ScoreJsonError as exc:
        assert exc.problems


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scores(max_parts=5), st.data())
def test_damaged_valid_json_gives_only_score_json_errors(
    score: m.Score, data: st.DataObject
) -> None:
    text = json.dumps(score_to_json(score))
    # Replace one value by junk: walk to a random node of the decoded document.
    obj = json.loads(text)
    node = obj
    while isinstance(node, dict | list) and node and data.draw(st.booleans()):
        keys = list(node) if isinstance(node, dict) else list(range(len(node)))
        key = data.draw(st.sampled_from(keys))
        if not isinstance(node[key], dict | list):
            node[key] = data.draw(_json)
            break
        node = node[key]
    try:
        score_from_json(obj)
    except ScoreJsonError as exc:
        assert exc.problems
