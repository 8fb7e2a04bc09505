"""A hand-written reader of QSL that builds the AST straight from the tokens.

It reads what the grammar file accepts, the way lark's LALR parser and contextual lexer
read it, and builds the same tree with the same spans and diagnostics (both readers call
:mod:`.local_checks`). Whenever it meets anything it is not sure of (a syntax error, a
keyword written inside an id, a line end where lark would take it for the end of a
line...), it gives up and :func:`read` returns None: the lark route then reads the text
and reports what is wrong in its usual detail. Speed is the only reason it exists.
"""

from __future__ import annotations

from typing import Any

from . import ast
from . import local_checks as lc
from .diagnostics import Diagnostic
from .fast_items import ItemReader
from .fast_tokens import EOF, NL, Decline, tokenize
from .vocabulary import ARMS, DIRECTIVE_WORDS, MOVEMENT_ARITY, TIME_UNITS

_DIRECTIVES = frozenset(DIRECTIVE_WORDS)
_ITEMS = frozenset({*MOVEMENT_ARITY, "point", "configuration", "orientation"})
# Which words lark's contextual lexer reads as keywords where an id may stand (the
# states that follow; a test compares these with lark's parse table):
#: the first word of a seq-gestem's header line,
SG_FIRST = _DIRECTIVES | _ITEMS
#: the first word of a reference line in a body,
CHILD_FIRST = _DIRECTIVES | {"begin", "end", "parbegin", "parend", "parent"}
#: any other word of a header or a reference (the first of a block's header too),
ID_NEXT = _DIRECTIVES
#: a rule's id after its first (the first, after 'from', a unit or 'repeat(n)', takes any).
RULE_NEXT = _DIRECTIVES | _ITEMS
RULE_FIRST: frozenset[str] = frozenset()
_UNITS = frozenset(TIME_UNITS)
_LEVELS = frozenset(("phrase", "gesture", "seq-gestem"))
_BLOCKS: dict[str, tuple[type, str, str | None, str, tuple[str, ...]]] = {
    # level word: class, level in messages, opener of a child, child's level word, closers
    "phrase": (ast.Phrase, "phrase", "begin", "gesture", ("end",)),
    "gesture": (ast.Gesture, "gesture", "parbegin", "elementary-gesture", ("end",)),
    "elementary-gesture": (
        ast.ElementaryGesture,
        "elementary gesture",
        "begin",
        "seq-gestem",
        ("parend", "end", "parent"),
    ),
}


def read(text: str, source: str) -> tuple[list[ast.Description], list[Diagnostic]] | None:
    """The descriptions of ``text`` and their diagnostics, or None to leave it to lark."""
    tokens = tokenize(text)
    if tokens is None:
        return None
    reader = _Reader(tokens, source)
    try:
        return reader.document(), reader.out
    except Decline:
        return None


class _Reader(ItemReader):
    """Descriptions, headers and rules; the items come from :class:`ItemReader`."""

    # ---- hierarchy ----------------------------------------------------------------

    def document(self) -> list[ast.Description]:
        out: list[ast.Description] = []
        while True:
            word = self.skip()
            if word == EOF:
                return out
            start = self.i
            self.i += 1
            if word == "parbegin":
                self.expect("elementary-gesture")
                out.append(self.block("elementary-gesture", start))
            elif word == "begin":
                level = self.t[self.one_of(_LEVELS)]
                out.append(
                    self.seq_gestem(start) if level == "seq-gestem" else self.block(level, start)
                )
            else:
                raise Decline

    def block(self, level_word: str, start: int) -> Any:
        cls, level, opener, child_word, closers = _BLOCKS[level_word]
        ids: list[tuple[str, ast.Span]] = []
        arms: list[tuple[Any, ast.Span]] = []
        rules: list[ast.Rule] = []
        self.header_id(ids, ID_NEXT)
        self.directives(arms, rules)
        self.tight(NL)
        while self.t[self.i] in _DIRECTIVES:
            self.directives(arms, rules)
            self.tight(NL)
        children: list[Any] = []
        while True:
            word = self.skip()
            if word == opener:
                first = self.i
                self.i += 1
                self.expect(child_word)
                if child_word == "seq-gestem":
                    children.append(self.seq_gestem(first))
                else:
                    children.append(self.block(child_word, first))
            elif word in closers:
                closer = self.i
                self.i += 1
                last = self.expect(level_word)
                if word == "parent":
                    self.out.append(lc.parent_typo(self.span(closer, last)))
                break
            elif word[:1] == '"' or self.is_id_word(word, CHILD_FIRST):
                children.append(self.reference())
            else:
                raise Decline
        lc.extra_parts(level, ids, [s for _, s in arms], self.out)
        return cls(
            id=ids[0][0] if ids else None,
            children=tuple(children),
            arm=arms[0][0] if arms else None,
            rules=tuple(rules),
            span=self.span(start, last),
        )

    def seq_gestem(self, start: int) -> ast.SeqGestem:
        ids: list[tuple[str, ast.Span]] = []
        arms: list[tuple[Any, ast.Span]] = []
        rules: list[ast.Rule] = []
        t = self.t
        while True:  # header lines: an id and directives, or directives alone
            word = t[self.i]
            if word == NL:
                self.i += 1
            elif self.header_id(ids, SG_FIRST):
                self.directives(arms, rules)
                self.tight(NL)
            elif word in _DIRECTIVES:
                self.directives(arms, rules)
                if t[self.i] != NL:
                    break
                self.i += 1
            else:
                break
        items: list[ast.Item] = []
        while self.skip() != "end":
            items.append(self.item())
        if not items:
            raise Decline
        self.i += 1
        last = self.expect("seq-gestem")
        lc.extra_parts("seq-gestem", ids, [s for _, s in arms], self.out)
        return ast.SeqGestem(
            ids[0][0] if ids else None,
            tuple(items),
            arms[0][0] if arms else None,
            tuple(rules),
            self.span(start, last),
        )

    def header_id(self, ids: list[tuple[str, ast.Span]], first: frozenset[str]) -> bool:
        """An id on a header line: quoted, or words up to a directive (``first`` being the
        keywords where the first word stands)."""
        t, i = self.t, self.i
        word = t[i]
        if word[:1] == '"':
            if len(word) < 2:
                raise Decline
            span = self.span(i, i)
            ids.append((lc.quoted_id(word, span, self.out), span))
            self.i = i + 1
            return True
        if not self.is_id_word(word, first):
            return False
        j = i + 1
        while self.is_id_word(t[j], ID_NEXT):
            j += 1
        ids.append((" ".join(t[i:j]), self.span(i, j - 1)))
        self.i = j
        return True

    def reference(self) -> ast.Reference:
        first = self.i
        ids: list[tuple[str, ast.Span]] = []
        self.header_id(ids, CHILD_FIRST)
        last = self.i - 1
        arm = None
        if self.t[self.i] in ARMS:
            arm = self.t[self.i]
            last = self.i
            self.i += 1
        self.tight(NL)
        return ast.Reference(ids[0][0], arm, self.span(first, last))  # type: ignore[arg-type]

    # ---- directives ---------------------------------------------------------------

    def directives(self, arms: list[tuple[Any, ast.Span]], rules: list[ast.Rule]) -> None:
        """Ident-bodies and synchro rules, as many as stand here on one line."""
        t = self.t
        while (word := t[self.i]) in _DIRECTIVES:
            start = self.i
            self.i += 1
            if word in ARMS:
                arms.append((word, self.span(start, start)))
            elif word == "repeat":
                rules.append(self.repeat(start))
            else:
                rules.append(self.synchro(word, start))

    def rule_id(self, tight: bool) -> tuple[str, int]:
        """The first id of a rule may follow a line end; the others may not."""
        word = self.t[self.i] if tight else self.skip()
        if word[:1] == '"' and len(word) > 1:
            name = word[1:-1].strip()
        elif self.is_id_word(word, RULE_NEXT if tight else RULE_FIRST):
            name = word
        else:
            raise Decline
        self.i += 1
        return name, self.i - 1

    def synchro(self, word: str, start: int) -> ast.Rule:
        self.expect("after" if word == "synchro-abs" else "at")
        self.expect("(")
        n = self.number()
        self.expect(")")
        value = lc.number(self.t[n], self.span(n, n), self.out)
        if word == "synchro1":
            self.expect("%")
        else:
            unit: Any = self.t[self.one_of(_UNITS)]
            delay = ast.Duration(value, unit)
        if word == "synchro-abs":
            target, last = self.rule_id(tight=False)
            return ast.SynchroAbs(delay, target, self.span(start, last))
        self.expect("from")
        target, _ = self.rule_id(tight=False)
        reference, last = self.rule_id(tight=True)
        if word == "synchro1":
            return ast.Synchro1(value, target, reference, self.span(start, last))
        return ast.Synchro2(delay, target, reference, self.span(start, last))

    def repeat(self, start: int) -> ast.Repeat:
        self.expect("(")
        n = self.number()
        self.expect(")")
        count = lc.whole(self.t[n], self.span(n, n), "a repeat count", self.out)
        name, last = self.rule_id(tight=False)
        names = [name]
        t = self.t
        while t[self.i][:1] == '"' or self.is_id_word(t[self.i], RULE_NEXT):
            name, last = self.rule_id(tight=True)
            names.append(name)
        return ast.Repeat(count, tuple(names), self.span(start, last))
