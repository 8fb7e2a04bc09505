"""A lexicon: the named top-level descriptions of several QSL sources, ids global.

Also says what a source performs when nothing is named (design decision 14).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from . import ast
from .diagnostics import Diagnostic, did_you_mean, error

#: The level each level is made of; a reference at a level names one of these.
CHILD_LEVEL: dict[type, type | None] = {
    ast.Phrase: ast.Gesture,
    ast.Gesture: ast.ElementaryGesture,
    ast.ElementaryGesture: ast.SeqGestem,
    ast.SeqGestem: None,
}


@dataclass(frozen=True)
class Entry:
    """A named top-level description and the document it comes from."""

    description: ast.Description
    document: ast.Document


@dataclass
class Lexicon:
    """Top-level descriptions by id, across every document given."""

    documents: list[ast.Document] = field(default_factory=list)
    entries: dict[str, Entry] = field(default_factory=dict)

    @classmethod
    def build(cls, documents: Iterable[ast.Document]) -> tuple[Lexicon, list[Diagnostic]]:
        """Gather the documents; a duplicate id is an error naming both places."""
        lexicon = cls()
        diagnostics = []
        for doc in documents:
            lexicon.documents.append(doc)
            for desc in doc.descriptions:
                if desc.id is None:
                    continue
                first = lexicon.entries.get(desc.id)
                if first is not None:
                    diagnostics.append(
                        error(
                            f"duplicate id '{desc.id}'",
                            desc.span,
                            related=(("first defined", first.description.span),),
                        )
                    )
                    continue
                lexicon.entries[desc.id] = Entry(desc, doc)
        return lexicon, diagnostics

    def get(self, name: str) -> ast.Description | None:
        entry = self.entries.get(name)
        return entry.description if entry else None

    def ids_of(self, level: type) -> list[str]:
        return [k for k, e in self.entries.items() if isinstance(e.description, level)]

    def resolve(
        self, ref: ast.Reference, level: type
    ) -> tuple[ast.Description | None, Diagnostic | None]:
        """The description ``ref`` names, which must be of ``level``."""
        found = self.get(ref.id)
        wanted = ast.LEVEL[level]
        if found is None:
            hint = did_you_mean(ref.id, self.ids_of(level))
            return None, error(f"unknown {wanted} '{ref.id}'", ref.span, hint=hint)
        if not isinstance(found, level):
            what = ast.LEVEL[type(found)]
            here = f"a line here names {_article(wanted)} {wanted}"
            message = f"'{ref.id}' is {_article(what)} {what}; {here}"
            return None, error(message, ref.span, related=(("defined", found.span),))
        return found, None


def _article(word: str) -> str:
    return "an" if word[0] in "aeiou" else "a"


_PERFORM_ORDER = (ast.Phrase, ast.Gesture, ast.ElementaryGesture, ast.SeqGestem)


def performed(document: ast.Document) -> ast.Description | None:
    """What a source performs when nothing is named: its last top-level phrase, else its
    last gesture, else its last elementary gesture, else its last seq-gestem."""
    for level in _PERFORM_ORDER:
        found = [d for d in document.descriptions if isinstance(d, level)]
        if found:
            return found[-1]
    return None
