"""The gateway's per-client budget: bursts, then the average rate, per client."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from reactive_gest.modules.client_budget import ClientBudget


def test_a_burst_then_the_rate_and_other_clients_are_not_held_back() -> None:
    budget = ClientBudget(rate=100.0, burst=10.0)
    assert all(budget.allows(b"a", 0.0) for _ in range(10))
    assert not budget.allows(b"a", 0.0)
    assert budget.allows(b"b", 0.0)  # another client has its own budget
    assert budget.allows(b"a", 0.011)  # a token back after 1/rate s
    assert not budget.allows(b"a", 0.011)


@given(st.lists(st.floats(0.0, 0.05), min_size=1, max_size=300))
def test_never_more_than_the_burst_plus_the_rate_times_the_time(gaps: list[float]) -> None:
    budget, now, allowed = ClientBudget(rate=50.0, burst=5.0), 0.0, 0
    for gap in gaps:
        now += gap
        allowed += budget.allows(b"c", now)
    assert allowed <= 5 + 50.0 * now + 1e-9
