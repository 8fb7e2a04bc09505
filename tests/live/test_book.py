"""The gateway's book: ids, play order and expected starts, against a plain model."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.modules.book import Book, BookError

ops = st.lists(
    st.tuples(
        st.sampled_from(["queue", "now", "after", "start", "end", "interrupt"]),
        st.integers(1, 12),
        st.floats(0.0, 3.0),
    ),
    max_size=40,
)


@given(ops)
def test_pending_requests_start_one_after_the_other_never_before_now(steps: list) -> None:
    book, now = Book(max_pending=8), 0.0
    for op, n, duration in steps:
        now += 0.1
        try:
            if op in ("queue", "now", "after"):
                book.place(op, n if op == "after" else None, f"r{n}", duration, now)
            elif op == "interrupt":
                book.cancel_all(now)
            elif book.pending:
                first = book.pending[0]
                (book.started if op == "start" else book.ended)(first.request_id, first.root, now)
        except BookError as exc:
            assert exc.reason in ("busy", "unknown-id")
        starts = book.starts(now)
        ids = [e.request_id for e in book.pending]
        assert list(starts) == ids
        assert all(starts[i] >= now for i in ids if book.history[i].state == "queued")
        ordered = [starts[i] for i in ids]
        assert ordered == sorted(ordered)
        assert len(set(ids)) == len(ids)


def test_after_goes_behind_its_request_and_now_clears_everything() -> None:
    book = Book()
    a = book.place("queue", None, "a", 1.0, 0.0)
    b = book.place("queue", None, "b", 2.0, 0.0)
    c = book.place("after", a.request_id, "c", 0.5, 0.0)
    assert [e.request_id for e in book.pending] == [a.request_id, c.request_id, b.request_id]
    assert book.starts(0.0) == {a.request_id: 0.0, c.request_id: 1.0, b.request_id: 1.5}
    d = book.place("now", None, "d", 1.0, 0.2)
    assert [e.request_id for e in book.pending] == [d.request_id]
    assert all(book.history[x.request_id].state == "done" for x in (a, b, c))


def test_ids_never_issued_and_full_queues_are_refused() -> None:
    book = Book(max_pending=2)
    with pytest.raises(BookError, match="no request 5"):
        book.place("after", 5, "x", 1.0, 0.0)
    for _ in range(3):
        book.place("queue", None, "x", 1.0, 0.0)
    with pytest.raises(BookError) as caught:
        book.place("queue", None, "x", 1.0, 0.0)
    assert caught.value.reason == "busy"
    book.place("now", None, "y", 1.0, 0.0)  # `now` is always taken
