"""The quantitative command (Score): typed targets and timing, its text and JSON forms.

The text form (``.score`` files) and the JSON form carry the same content; both are read
back exactly. ``validate_score`` checks any Score, whoever built it.
"""

from .json_form import ScoreJsonError, score_from_json, score_to_json
from .loading import load_score, read_score_file
from .locate import JsonLocator, Locator, OriginLocator, SpanTable
from .parser import ParsedScore, ScoreError, parse_score, read_score
from .printer import format_score
from .validate import validate_score

__all__ = [
    "JsonLocator",
    "Locator",
    "OriginLocator",
    "ParsedScore",
    "ScoreError",
    "ScoreJsonError",
    "SpanTable",
    "format_score",
    "load_score",
    "parse_score",
    "read_score",
    "read_score_file",
    "score_from_json",
    "score_to_json",
    "validate_score",
]
