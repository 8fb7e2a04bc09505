"""The JSON form: generated scores match the schema; broken ones are refused, by the
schema and by the reader, the reader naming the JSON path of what is wrong."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import jsonschema
import pytest
from hypothesis import given, settings
from score.score_strategies import scores

from reactive_gest.score import ScoreJsonError, parse_score, score_from_json, score_to_json
from reactive_gest.score import model as m

SCHEMA = json.loads((Path(__file__).parents[2] / "protocols" / "score.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)

SAMPLE = """\
score root "G"
part "G" elementary-gesture right-arm
  children "G/move" "G/wrist" "G/hand"
part "G/move" seq-gestem right-arm
  track right-arm
    spatial (0.2, 0.3, 1.2) m accuracy 2 cm window 0.1 s from g.qsl:2:3
part "G/wrist" seq-gestem right-arm
  start after-start "G/move" + 0.2 s
  track right-wrist
    orientation palm (0, 0, 1) metacarpus (0, 1, 0) absolute accuracy 0.1 rad
part "G/hand" seq-gestem right-arm
  start at-progress "G/move" 50 %
  repeat 2
  track right-hand
    configuration (0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0) rad
"""


def sample() -> dict[str, Any]:
    return score_to_json(parse_score(SAMPLE))


def test_schema_is_valid_draft_2020_12() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@settings(max_examples=50, deadline=None)
@given(scores())
def test_json_of_generated_scores_matches_the_schema(score: m.Score) -> None:
    VALIDATOR.validate(score_to_json(score))


def _set(path: list[Any], value: Any) -> Callable[[dict[str, Any]], None]:
    def apply(obj: dict[str, Any]) -> None:
        for step in path[:-1]:
            obj = obj[step]
        obj[path[-1]] = value

    return apply


def _drop(path: list[Any]) -> Callable[[dict[str, Any]], None]:
    def apply(obj: dict[str, Any]) -> None:
        for step in path[:-1]:
            obj = obj[step]
        del obj[path[-1]]

    return apply


TARGET0 = ["parts", 1, "track", "targets", 0]
BROKEN = {
    "wrong format": (_set(["format"], "other"), "$.format", "expected 'reactive-gest/score'"),
    "missing root": (_drop(["root"]), "$", "missing field 'root'"),
    "unknown field": (_set(["parts", 0, "colour"], 1), "$.parts[0].colour", "unknown field"),
    "level": (_set(["parts", 0, "level"], "sentence"), "$.parts[0].level", "expected one of"),
    "repeat": (_set(["parts", 3, "repeat"], 0), "$.parts[3].repeat", "repeat must be 1 to 100"),
    "repeat type": (_set(["parts", 3, "repeat"], "2"), "$.parts[3].repeat", "expected a number"),
    "position size": (
        _set([*TARGET0, "position"], [1, 2]),
        "$.parts[1].track.targets[0].position",
        "expected 3 numbers",
    ),
    "accuracy": (
        _set([*TARGET0, "accuracy"], 0),
        "$.parts[1].track.targets[0].accuracy",
        "accuracy must be a number above 0",
    ),
    "bool number": (
        _set([*TARGET0, "window"], True),
        "$.parts[1].track.targets[0].window",
        "expected a number, found a boolean",
    ),
    "angles": (
        _set(["parts", 3, "track", "targets", 0, "angles"], [0.0] * 19),
        "$.parts[3].track.targets[0].angles",
        "takes 20 angles",
    ),
    "fraction": (
        _set(["parts", 3, "start", "fraction"], 1.5),
        "$.parts[3].start.fraction",
        "progress must be 0 to 100 %",
    ),
    "trigger type": (
        _set(["parts", 2, "start", "type"], "after"),
        "$.parts[2].start.type",
        "expected one of",
    ),
    "chain": (
        _set(["parts", 1, "track", "chain"], "right-leg"),
        "$.parts[1].track.chain",
        "expected one of",
    ),
    "frame": (
        _set(["parts", 2, "track", "targets", 0, "frame"], "global"),
        "$.parts[2].track.targets[0].frame",
        "expected one of",
    ),
    "origin line": (
        _set([*TARGET0, "origin", "line"], 0),
        "$.parts[1].track.targets[0]",
        "origin line must be 1",
    ),
    "delay": (
        _set(["parts", 2, "start", "delay"], -1),
        "$.parts[2].start.delay",
        "delay must be 0 to 3600 s",
    ),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_broken_json_is_refused_by_schema_and_reader_with_its_path(case: str) -> None:
    mutate, path, message = BROKEN[case]
    obj = copy.deepcopy(sample())
    mutate(obj)
    assert not VALIDATOR.is_valid(obj)
    with pytest.raises(ScoreJsonError) as caught:
        score_from_json(obj)
    assert any(p == path and message in text for p, text in caught.value.problems), (
        caught.value.problems
    )


def test_structure_the_schema_cannot_see_is_refused_by_the_reader() -> None:
    obj = sample()
    obj["parts"][1]["start"] = {"type": "after-end", "ref": "G/hand"}
    obj["parts"][3]["start"] = {"type": "after-end", "ref": "G/move"}
    obj["parts"][0]["children"].append("G/nothing")
    assert VALIDATOR.is_valid(obj)
    with pytest.raises(ScoreJsonError) as caught:
        score_from_json(obj)
    assert caught.value.problems == (("$.parts[0].children[3]", 'part "G": no part "G/nothing"'),)


def test_reader_refuses_what_is_not_an_object() -> None:
    for junk in (None, [], "score", 3, {"parts": {}}):
        with pytest.raises(ScoreJsonError):
            score_from_json(junk)
