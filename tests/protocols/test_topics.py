"""Topic names and the matching rule that every subscriber applies after ZeroMQ's prefix."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.protocols import topics

WORD = st.from_regex(r"\A[a-z][a-z0-9\-]{0,6}\Z")


@given(st.lists(WORD, min_size=1, max_size=4), st.lists(WORD, max_size=3))
def test_a_subscription_matches_itself_and_its_dotted_children(
    parts: list[str], extra: list[str]
) -> None:
    sub = ".".join(parts)
    assert topics.matches(sub, ".".join([*parts, *extra]))


@given(st.lists(WORD, min_size=1, max_size=3), WORD, st.text("abc-", min_size=1, max_size=3))
def test_a_subscription_does_not_match_a_longer_word(
    parts: list[str], last: str, more: str
) -> None:
    sub = ".".join([*parts, last])
    assert not topics.matches(sub, ".".join([*parts, last + more]))


def test_the_empty_subscription_matches_everything() -> None:
    assert topics.matches("", "pose") and topics.matches("", "state.right-arm")


def test_chain_topics() -> None:
    assert topics.target("right-arm") == "target.right-arm"
    assert topics.state("left-hand.index") == "state.left-hand.index"


@pytest.mark.parametrize("bad", ["", "a b", "a..b", ".a", "a.", "é", "x" * 129])
def test_bad_topic_names_are_refused_with_the_reason(bad: str) -> None:
    with pytest.raises(topics.TopicError, match="topic"):
        topics.check_topic(bad)
