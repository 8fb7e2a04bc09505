"""QSL text cut into tokens by one regular expression, and a cursor over them.

The cut is the one lark's lexer makes wherever it expects an id: a word is a maximal run
of characters other than blanks, ``(),"#%``; a run of line ends, blank lines and comments
is one line-end token, written ``NL``; blanks between tokens and a last comment with no
line end are dropped. The fast reader then checks each word against what its place in
the grammar allows, so a word the grammar would cut differently is refused, not misread.
"""

from __future__ import annotations

import re
from bisect import bisect_right
from dataclasses import dataclass
from itertools import accumulate

from . import ast
from .diagnostics import Diagnostic

#: The token that stands for a run of line ends (with the comments and blank lines in it).
NL = "\n"
#: The token after the last one.
EOF = ""

_TOKEN = re.compile(
    r"[ \t]*"  # blanks, kept with the token that follows them
    r"(?:(?:#[^\n]*)?\r?\n(?:[ \t]*(?:#[^\n]*)?\r?\n)*"  # line ends, comments, blank lines
    r"|#[^\n]*"  # a last comment, with no line end after it
    r'|"[^"\n]*"'
    r"|[(),%]"
    r'|[^\s(),"#%]+'
    r'|")'  # a quote that is never closed: no token the reader takes
)
_LINE_START = re.compile(r"^", re.MULTILINE)
_NOT_WORD = frozenset('(),%"' + NL)
_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
#: White space lark reads in its own ways (form feed, a carriage return that does not
#: end a line, Unicode spaces): a text holding any is left to lark.
_ODD_SPACE = re.compile(r"[^\S \t\n\r]|\r(?!\n)")


@dataclass(frozen=True)
class Tokens:
    """The tokens' texts (``NL`` for a run of line ends, then ``EOF``), the offset just
    past each, and where each line of the text starts."""

    texts: list[str]
    ends: list[int]
    line_starts: list[int]


def tokenize(text: str) -> Tokens | None:
    """The tokens of ``text``, or None when it holds white space the cut does not cover.

    Positions are not worked out here, only offsets (summed in C): the reader turns into
    a line and a column only the offsets that a span needs."""
    if _ODD_SPACE.search(text):
        return None
    # Blanks that end the text would be rescanned from each of their positions: cut them.
    raw = _TOKEN.findall(text, 0, len(text.rstrip(" \t")))
    ends = list(accumulate(map(len, raw)))
    texts = [NL if x[-1] == "\n" else x.lstrip(" \t") for x in raw]
    if texts and texts[-1][0] == "#":
        texts.pop()
        ends.pop()
    texts.append(EOF)
    ends.append(len(text))
    return Tokens(texts, ends, [m.start() for m in _LINE_START.finditer(text)])


_new = object.__new__
_Position, _Span = ast.Position, ast.Span


class Decline(Exception):
    """The text is not one the fast reader is sure of: lark is to read it."""


class Cursor:
    """A position in the tokens, the source's name and the diagnostics found so far."""

    def __init__(self, tokens: Tokens, source: str) -> None:
        self.t, self.ends, self.line_starts = tokens.texts, tokens.ends, tokens.line_starts
        self.source = source
        self.i = 0
        self.out: list[Diagnostic] = []

    # ---- tokens and spans ---------------------------------------------------------

    def span(self, first: int, last: int) -> ast.Span:
        """From the start of token ``first`` to the end of token ``last``.

        The Span and its Positions are filled in directly: a frozen dataclass's
        ``__init__`` goes through ``object.__setattr__`` per field, which was most of the
        cost of reading a large file (these classes have no ``__post_init__`` to skip).
        """
        starts, ends = self.line_starts, self.ends
        begin = ends[first] - len(self.t[first])
        end = ends[last]
        line = bisect_right(starts, begin)
        start = _new(_Position)
        d = start.__dict__
        d["line"] = line
        d["column"] = begin - starts[line - 1] + 1
        if line < len(starts) and end > starts[line]:
            line = bisect_right(starts, end - 1)
        stop = _new(_Position)
        d = stop.__dict__
        d["line"] = line
        d["column"] = end - starts[line - 1] + 1
        span = _new(_Span)
        d = span.__dict__
        d["source"] = self.source
        d["start"] = start
        d["end"] = stop
        return span

    def skip(self) -> str:
        """Pass line ends where lark reads them as blank space; the next token."""
        t, i = self.t, self.i
        while t[i] == NL:
            i += 1
        self.i = i
        return t[i]

    def expect(self, word: str) -> int:
        """Take ``word`` after blank space; its index."""
        t, i = self.t, self.i
        if t[i] != word:
            while t[i] == NL:
                i += 1
            if t[i] != word:
                raise Decline
        self.i = i + 1
        return i

    def tight(self, word: str) -> int:
        """Take ``word`` with no line end before it (lark would read one as a line end)."""
        if self.t[self.i] != word:
            raise Decline
        self.i += 1
        return self.i - 1

    def one_of(self, words: frozenset[str]) -> int:
        """Take a word of ``words`` after blank space; its index."""
        t, i = self.t, self.i
        while t[i] == NL:
            i += 1
        if t[i] not in words:
            raise Decline
        self.i = i + 1
        return i

    def is_id_word(self, word: str, keywords: frozenset[str]) -> bool:
        """Whether ``word`` is read as (part of) an id where ``keywords`` are keywords."""
        return word != EOF and word[0] not in _NOT_WORD and word not in keywords

    def number(self) -> int:
        if not _NUMBER.fullmatch(self.skip()):
            raise Decline
        self.i += 1
        return self.i - 1
