"""QSL text cut into tokens by one regular expression, each with its line and column.

The cut is the one lark's lexer makes wherever it expects an id: a word is a maximal run
of characters other than blanks, ``(),"#%``; a run of line ends, blank lines and comments
is one line-end token, written ``NL``; blanks between tokens and a last comment with no
line end are dropped. The fast reader then checks each word against what its place in
the grammar allows, so a word the grammar would cut differently is refused, not misread.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from . import ast
from .diagnostics import Diagnostic

#: The token that stands for a run of line ends (with the comments and blank lines in it).
NL = "\n"
#: The token after the last one.
EOF = ""

_TOKEN = re.compile(
    r"([ \t]*)"
    r"((?:#[^\n]*)?\n(?:[ \t]*(?:#[^\n]*)?\n)*[ \t]*"  # line ends, comments, blank lines
    r"|#[^\n]*"  # a last comment, with no line end after it
    r'|"[^"\n]*"'
    r"|[(),%]"
    r'|[^\s(),"#%]+'
    r'|")'  # a quote that is never closed: no token the reader takes
)
_NOT_WORD = frozenset('(),%"' + NL)
_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
#: White space lark reads in its own ways (form feed, carriage return, Unicode spaces):
#: a text holding any is left to lark.
_ODD_SPACE = re.compile(r"[^\S \t\n]")


@dataclass(frozen=True)
class Tokens:
    """Parallel lists: each token's text, line and column (1-based), then ``EOF``."""

    texts: list[str]
    lines: list[int]
    columns: list[int]


def tokenize(text: str) -> Tokens | None:
    """The tokens of ``text``, or None when it holds white space the cut does not cover."""
    if _ODD_SPACE.search(text):
        return None
    texts: list[str] = []
    lines: list[int] = []
    columns: list[int] = []
    add_text, add_line, add_column = texts.append, lines.append, columns.append
    pos = 0
    line = 1
    line_start = 0
    for blank, tok in _TOKEN.findall(text.rstrip(" \t")):
        pos += len(blank)
        first = tok[0]
        if first == "\n" or first == "#":
            size = len(tok)
            last = tok.rfind("\n")
            if last >= 0:
                add_text(NL)
                add_line(line)
                add_column(pos - line_start + 1)
                line += tok.count("\n")
                line_start = pos + last + 1
            pos += size
            continue
        add_text(tok)
        add_line(line)
        add_column(pos - line_start + 1)
        pos += len(tok)
    add_text(EOF)
    add_line(line)
    add_column(pos - line_start + 1)
    return Tokens(texts, lines, columns)


class Decline(Exception):
    """The text is not one the fast reader is sure of: lark is to read it."""


class Cursor:
    """A position in the tokens, the source's name and the diagnostics found so far."""

    def __init__(self, tokens: Tokens, source: str) -> None:
        self.t, self.lines, self.cols = tokens.texts, tokens.lines, tokens.columns
        self.source = source
        self.i = 0
        self.out: list[Diagnostic] = []

    # ---- tokens and spans ---------------------------------------------------------

    def span(self, first: int, last: int) -> ast.Span:
        """From the start of token ``first`` to the end of token ``last``."""
        lines, cols = self.lines, self.cols
        return ast.Span(
            self.source,
            ast.Position(lines[first], cols[first]),
            ast.Position(lines[last], cols[last] + len(self.t[last])),
        )

    def skip(self) -> str:
        """Pass line ends where lark reads them as blank space; the next token."""
        t, i = self.t, self.i
        while t[i] == NL:
            i += 1
        self.i = i
        return t[i]

    def expect(self, word: str) -> int:
        """Take ``word`` after blank space; its index."""
        if self.skip() != word:
            raise Decline
        self.i += 1
        return self.i - 1

    def tight(self, word: str) -> int:
        """Take ``word`` with no line end before it (lark would read one as a line end)."""
        if self.t[self.i] != word:
            raise Decline
        self.i += 1
        return self.i - 1

    def one_of(self, words: frozenset[str]) -> int:
        if self.skip() not in words:
            raise Decline
        self.i += 1
        return self.i - 1

    def is_id_word(self, word: str, keywords: frozenset[str]) -> bool:
        """Whether ``word`` is read as (part of) an id where ``keywords`` are keywords."""
        return word != EOF and word[0] not in _NOT_WORD and word not in keywords

    def number(self) -> int:
        if not _NUMBER.fullmatch(self.skip()):
            raise Decline
        self.i += 1
        return self.i - 1
