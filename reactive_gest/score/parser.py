""".score text to Score: the LALR parser, built once, with positioned errors.

:func:`read_score` never raises on user input: it returns the score it could build, where
each element stands, and every diagnostic. :func:`parse_score` is the strict form that
raises :class:`ScoreError`. Both run the validator, so a score they return is one the
controller can run.
"""

from __future__ import annotations

import gc
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Final, cast

from lark import Lark
from lark.exceptions import UnexpectedInput
from lark.lexer import PatternStr

from ..qsl.diagnostics import Diagnostic, QslError, error, point_span
from .comments import Comments, collect_comments
from .limits import MAX_PARTS
from .locate import SpanTable
from .model import Score
from .reading import CURRENT, ParseState
from .syntax import Names, explain
from .transformer import ToScore
from .validate import validate_score

#: Longer texts are refused before parsing (about 100,000 targets; see docs).
MAX_SCORE_CHARS: Final = 16 * 1024 * 1024
#: A part's header line (counted before parsing: the parts bound is checked first).
_PART_LINE: Final = re.compile(r"^[ \t]*part[ \t]", re.MULTILINE)
SCORE_SUFFIX: Final = ".score"
#: Longer lines are refused before parsing (the printer's longest is about 1,100).
MAX_LINE_CHARS: Final = 100_000
_GC_PAUSE_CHARS: Final = 100_000
#: Syntax errors reported per text, and the largest text read again to find more than one.
MAX_SYNTAX_ERRORS: Final = 20
_RECOVER_CHARS: Final = 1_000_000


class ScoreError(QslError):
    """A quantitative file (or Score) with errors; holds every diagnostic found."""


@lru_cache(maxsize=1)
def _lark() -> Lark:
    return Lark.open(
        "grammar.lark",
        rel_to=__file__,
        parser="lalr",
        lexer="contextual",
        maybe_placeholders=False,
        transformer=ToScore(),
    )


@lru_cache(maxsize=1)
def _names() -> Names:
    literals = {
        t.name: t.pattern.value for t in _lark().terminals if isinstance(t.pattern, PatternStr)
    }
    return Names(literals)


@dataclass(frozen=True)
class ParsedScore:
    """The score (None when the text could not be read), its spans and what was found."""

    score: Score | None
    spans: SpanTable
    diagnostics: tuple[Diagnostic, ...]
    text: str = ""

    @property
    def comments(self) -> Comments:
        """The text's comments, placed for :func:`format_score`."""
        return collect_comments(self.text, self.spans)

    @property
    def ok(self) -> bool:
        return self.score is not None and not any(d.is_error for d in self.diagnostics)


def read_score(text: str, source: str = "<string>", validate: bool = True) -> ParsedScore:
    """Parse (and by default validate) ``text``; ``source`` names it in diagnostics."""
    table = SpanTable(source)
    if len(text) > MAX_SCORE_CHARS:
        message = f"score text too large ({len(text)} characters; limit {MAX_SCORE_CHARS})"
        return ParsedScore(None, table, (error(message, point_span(source, 1, 1)),))
    long_line = _long_line(text, source)
    if long_line is not None:
        return ParsedScore(None, table, (long_line,))
    parts = _PART_LINE.findall(text, 0, len(text))
    if len(parts) > MAX_PARTS:  # before lark builds 100,000 trees to say so
        message = f"the score has {len(parts)} parts, more than {MAX_PARTS}"
        return ParsedScore(None, table, (error(message, point_span(source, 1, 1)),))
    state = ParseState(source)
    try:
        score = _parse(text, state)
    except UnexpectedInput as exc:
        first = explain(exc, source, text, _names())
        return ParsedScore(None, table, (first, *_more_syntax_errors(text, source, first)))
    diagnostics = list(state.diagnostics)
    if validate and not diagnostics:
        diagnostics += validate_score(score, state.table)
    return ParsedScore(score, state.table, tuple(diagnostics), text)


def _long_line(text: str, source: str = "<string>") -> Diagnostic | None:
    """A line too long to be written by hand or by the printer (keys are 1,000 at most)."""
    if len(text) <= MAX_LINE_CHARS:
        return None
    for number, line in enumerate(text.split("\n"), start=1):
        if len(line) > MAX_LINE_CHARS:
            message = f"line too long ({len(line)} characters; limit {MAX_LINE_CHARS})"
            return error(message, point_span(source, number, 1))
    return None


def _parse(text: str, state: ParseState) -> Score:
    # A last line without its new line still ends its clause.
    padded = text if text.endswith("\n") else text + "\n"
    token = CURRENT.set(state)
    # A large file makes many small objects and no cycles: the collector's passes over
    # them cost about a fifth of the parse, so it waits until the parse is done.
    pause = len(text) > _GC_PAUSE_CHARS and gc.isenabled()
    if pause:
        gc.disable()
    try:
        return cast(Score, _lark().parse(padded))
    finally:
        CURRENT.reset(token)
        if pause:
            gc.enable()


def _more_syntax_errors(text: str, source: str, first: Diagnostic) -> list[Diagnostic]:
    """The syntax errors after the first, found by blanking each bad line and reading again.

    Blanking a line keeps the line numbers of the rest, and the lines that follow a blanked
    header read as clauses of the part above, which is syntax the parser accepts: so this
    finds further mistakes without cascades. Not tried on large texts (each try is a parse)
    nor past an error in the `score` line or at the end of the file.
    """
    found: list[Diagnostic] = []
    lines = text.split("\n")
    last = first
    while len(text) <= _RECOVER_CHARS and len(found) < MAX_SYNTAX_ERRORS - 1:
        line = last.span.start.line
        if line >= len(lines) or "'score'" in last.message or not lines[line - 1].strip():
            break
        lines[line - 1] = ""
        blanked = "\n".join(lines)  # the same lines and columns, other offsets
        try:
            _parse(blanked, ParseState(source))
            break
        except UnexpectedInput as exc:
            nxt = explain(exc, source, blanked, _names())
        if nxt.span.start.line <= line or "'score'" in nxt.message:
            break
        found.append(nxt)
        last = nxt
    return found


def parse_score(text: str, source: str = "<string>", validate: bool = True) -> Score:
    """Parse ``text`` into a Score or raise :class:`ScoreError` with every diagnostic."""
    result = read_score(text, source, validate)
    if not result.ok or result.score is None:
        raise ScoreError(result.diagnostics)
    return result.score
