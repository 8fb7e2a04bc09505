"""QSL text to AST: a fast reader first, the LALR parser (built once) as the reference.

:func:`parse_source` never raises on user input: it returns the tree it could build and
every diagnostic. :func:`parse` is the strict form that raises :class:`QslError`.
A text the fast reader reads without an error is not given to lark (the two give the
same result there, which the tests check); anything else is read by lark, so that every
error is reported with lark's recovery and suggestions.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from lark import Lark
from lark.exceptions import UnexpectedInput
from lark.lexer import PatternStr

from . import ast, fast_reader
from .diagnostics import Diagnostic, QslError
from .syntax_errors import Expectation, explain
from .transformer import ToAst

#: A file holding more errors than this stops being read.
MAX_ERRORS = 50


@lru_cache(maxsize=1)
def _lark() -> Lark:
    return Lark.open(
        "grammar.lark",
        rel_to=__file__,
        parser="lalr",
        lexer="contextual",
        propagate_positions=True,
        maybe_placeholders=False,
    )


@lru_cache(maxsize=1)
def _expectation() -> Expectation:
    literals = {
        t.name: t.pattern.value for t in _lark().terminals if isinstance(t.pattern, PatternStr)
    }
    return Expectation(literals)


@dataclass(frozen=True)
class ParseResult:
    """The tree (None when the text could not be read as QSL) and what was found."""

    document: ast.Document | None
    diagnostics: tuple[Diagnostic, ...]

    @property
    def ok(self) -> bool:
        return self.document is not None and not any(d.is_error for d in self.diagnostics)


def parse_source(text: str, source: str = "<string>") -> ParseResult:
    """Parse ``text``; ``source`` names it in diagnostics (a path, usually)."""
    fast = parse_source_fast(text, source)
    if fast is not None and not any(d.is_error for d in fast.diagnostics):
        return fast
    return parse_source_lark(text, source)


def parse_source_fast(text: str, source: str = "<string>") -> ParseResult | None:
    """The fast reader alone: None when it leaves the text to lark."""
    read = fast_reader.read(text, source)
    if read is None:
        return None
    descriptions, diagnostics = read
    document = ast.Document(tuple(descriptions), source, tuple(_comments(text)))
    return ParseResult(document, tuple(_dedupe(diagnostics)))


def parse_source_lark(text: str, source: str = "<string>") -> ParseResult:
    """The reference route: lark's LALR parser, error recovery and the transformer."""
    diagnostics: list[Diagnostic] = []

    def on_error(exc: UnexpectedInput) -> bool:
        recovery = explain(exc, source, text, _expectation())
        diagnostics.append(recovery.diagnostic)
        if recovery.replacement is None or len(diagnostics) >= MAX_ERRORS:
            return False
        exc.interactive_parser.feed_token(recovery.replacement)
        return True

    try:
        tree = _lark().parse(text, on_error=on_error)
    except UnexpectedInput as exc:
        # lark re-raises the error on_error declined (already explained, deduplicated
        # below) or one it never passed to on_error (explained here).
        diagnostics.append(explain(exc, source, text, _expectation()).diagnostic)
        return ParseResult(None, tuple(_dedupe(diagnostics)))
    to_ast = ToAst(source)
    descriptions = to_ast.transform(tree)
    document = ast.Document(tuple(descriptions), source, tuple(_comments(text)))
    return ParseResult(document, tuple(_dedupe(diagnostics + to_ast.diagnostics)))


def _dedupe(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    seen: set[tuple[str, int, int, str]] = set()
    out = []
    for d in diagnostics:
        key = (d.severity, d.span.start.line, d.span.start.column, d.message)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


def parse(text: str, source: str = "<string>") -> ast.Document:
    """Parse ``text`` or raise :class:`QslError` with every diagnostic."""
    result = parse_source(text, source)
    if not result.ok or result.document is None:
        raise QslError(result.diagnostics)
    return result.document


def _comments(text: str) -> list[ast.Comment]:
    """Every ``#`` comment with its line; quoted ids may hold a ``#``."""
    out = []
    lines = text.splitlines()
    for number, line in enumerate(lines, start=1):
        if "#" not in line:
            continue
        quoted = False
        for col, ch in enumerate(line):
            if ch == '"':
                quoted = not quoted
            elif ch == "#" and not quoted:
                trailing = bool(line[:col].strip())
                blank = number < len(lines) and not lines[number].strip()
                out.append(ast.Comment(line[col:].rstrip(), number, trailing, blank))
                break
    return out
