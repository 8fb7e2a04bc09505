"""The fast reader's idea of where a word is a keyword is lark's, read off its parse table.

lark's contextual lexer reads a word as a keyword only where the parser state it is in
can take that keyword; the fast reader must treat at least those words as keywords in
each place an id may stand (else it would read as an id what lark reads as a keyword).
"""

from __future__ import annotations

import pytest
from lark.lexer import PatternStr

from reactive_gest.qsl import fast_reader as fr
from reactive_gest.qsl.parser import _lark


def keywords_after(prefix: str) -> frozenset[str]:
    """The keywords lark's lexer would recognise right after ``prefix``."""
    parser = _lark()
    literals = {
        t.name: t.pattern.value for t in parser.terminals if isinstance(t.pattern, PatternStr)
    }
    interactive = parser.parse_interactive(prefix)
    for _ in interactive.iter_parse():
        pass
    choices = interactive.choices()
    return frozenset(literals[n] for n in choices if n in literals and literals[n][0].isalpha())


BLOCK_HEADERS = ["begin phrase", "begin gesture", "parbegin elementary-gesture"]
NESTED = {
    "phrase": "begin phrase P\n  begin gesture G\n",
    "gesture": "begin gesture G\n  parbegin elementary-gesture E\n",
    "elementary gesture": "parbegin elementary-gesture E\n  begin seq-gestem S\n",
}


@pytest.mark.parametrize("opener", [*BLOCK_HEADERS, "begin phrase P\n  begin gesture"])
def test_a_block_header_s_words_end_only_at_directives(opener: str) -> None:
    assert keywords_after(opener + " ") == fr.ID_NEXT
    assert keywords_after(opener + " A ") == fr.ID_NEXT
    assert keywords_after(opener + " A B ") == fr.ID_NEXT


@pytest.mark.parametrize("before", ["", "\n", "\n  repeat(2) x\n", " S\n"])
def test_a_seq_gestem_s_first_header_word_may_start_an_item(before: str) -> None:
    for prefix in (f"begin seq-gestem{before} ", f"{NESTED['elementary gesture']}{before} "):
        assert keywords_after(prefix) == fr.SG_FIRST
    assert keywords_after(f"begin seq-gestem{before} S ") == fr.ID_NEXT


@pytest.mark.parametrize(
    "body",
    [
        "begin phrase P\n",
        "begin phrase P\n  A\n",
        "begin phrase P\n  begin gesture G\n  end gesture ",
        "begin phrase P\n  begin gesture G\n  end gesture\n",
        "begin gesture G\n",
        "begin gesture G\n  A right-arm\n",
        "begin gesture G\n  parbegin elementary-gesture\n  parend elementary-gesture\n",
        "parbegin elementary-gesture\n",
        "parbegin elementary-gesture\n  A\n",
        "parbegin elementary-gesture\n  begin seq-gestem point(up) end seq-gestem ",
        "parbegin elementary-gesture\n  begin seq-gestem point(up) end seq-gestem\n",
        "begin phrase P\n  begin gesture G\n  A\n",
    ],
)
def test_a_reference_s_first_word_is_never_a_keyword_lark_sees(body: str) -> None:
    assert keywords_after(body) <= fr.CHILD_FIRST
    assert keywords_after(body + "A ") == fr.ID_NEXT
    assert keywords_after(body + '"A" ') <= fr.ID_NEXT


@pytest.mark.parametrize(
    "rule",
    [
        "synchro1 at (5) % from",
        "synchro2 at (5) ms from",
        "synchro-abs after (5) sec",
        "repeat(2)",
    ],
)
@pytest.mark.parametrize("where", ["begin gesture G ", "begin seq-gestem "])
def test_a_rule_s_first_id_takes_any_word_and_the_next_stop_at_keywords(
    rule: str, where: str
) -> None:
    assert keywords_after(f"{where}{rule} ") == fr.RULE_FIRST
    assert keywords_after(f"{where}{rule} a ") <= fr.RULE_NEXT
    assert keywords_after(f'{where}{rule} "a" ') <= fr.RULE_NEXT
