"""Playing a Score: triggers fire when their relation holds, parts end with their children."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
from score.score_strategies import scores

from reactive_gest.score.model import (
    AfterEnd,
    AfterStart,
    AtProgress,
    AtTime,
    Estimate,
    Part,
    Score,
    SpatialTarget,
    Track,
)
from reactive_gest.score.schedule import Dispatch, PartEvent, Scheduler


def _leaf(key: str, chain: str = "right-arm", n: int = 1, **kw: object) -> Part:
    targets = tuple(SpatialTarget((0.1 * i, 0.3, 1.2), 0.02) for i in range(n))
    side = "left" if chain.startswith("left") else "right"
    return Part(key, "seq-gestem", side, track=Track(chain, targets), name=key, **kw)  # type: ignore[arg-type]


def _inner(key: str, children: tuple[str, ...], level: str = "gesture", **kw: object) -> Part:
    return Part(key, level, "right", children=children, name=key, **kw)  # type: ignore[arg-type]


class Player:
    """Drives a scheduler the way the RTC does: a clock, and chains that reach at once
    when told to (each dispatched track is reached `delay` seconds later)."""

    def __init__(self, score: Score, delay: float = 0.1, dt: float = 0.01) -> None:
        self.s = Scheduler(score)
        self.delay, self.dt = delay, dt
        self.log: list[tuple[str, str, float]] = []
        self.pending: list[tuple[float, Dispatch]] = []

    def _take(self, actions: list, t: float) -> None:
        for a in actions:
            if isinstance(a, PartEvent):
                self.log.append((a.kind, a.key, round(a.t, 6)))
            else:
                self.pending = [(due, d) for due, d in self.pending if d.chain != a.chain]
                self.pending.append((t + self.delay, a))

    def run(self, until: float = 30.0) -> list[tuple[str, str, float]]:
        t = 0.0
        while not self.s.done and t < until:
            self._take(self.s.advance(t), t)
            due = [(d_t, d) for d_t, d in self.pending if d_t <= t + 1e-9]
            self.pending = [p for p in self.pending if p not in due]
            for _, d in due:
                last = d.first + len(d.targets) - 1
                self._take(self.s.target_done(d.chain, d.leaf, last, t), t)
            t = round(t + self.dt, 9)
        return self.log

    def time_of(self, kind: str, key: str) -> float:
        return next(t for k, p, t in self.log if k == kind and p == key)


def test_sequence_then_end_with_the_last_child() -> None:
    score = Score("G", (_inner("G", ("a", "b")), _leaf("a"), _leaf("b", start=AfterEnd("a"))))
    p = Player(score)
    p.run()
    assert p.time_of("started", "b") == p.time_of("ended", "a")
    assert p.time_of("ended", "G") == p.time_of("ended", "b")


def test_parallel_children_start_together() -> None:
    score = Score("G", (_inner("G", ("a", "b")), _leaf("a"), _leaf("b", "left-arm")))
    p = Player(score)
    p.run()
    assert p.time_of("started", "a") == p.time_of("started", "b") == 0.0


def test_after_start_delay_fires_within_one_tick() -> None:
    score = Score(
        "G",
        (
            _inner("G", ("a", "b")),
            _leaf("a", n=3),
            _leaf("b", "left-arm", start=AfterStart("a", 0.25)),
        ),
    )
    p = Player(score)
    p.run()
    assert abs(p.time_of("started", "b") - 0.25) <= 0.01 + 1e-9


def test_at_time_counts_from_the_performance_start() -> None:
    score = Score("G", (_inner("G", ("a",)), _leaf("a", start=AtTime(1.0))))
    p = Player(score)
    p.run()
    assert abs(p.time_of("started", "a") - 1.0) <= 0.01 + 1e-9


def test_at_progress_uses_the_estimated_duration() -> None:
    score = Score(
        "G",
        (
            _inner("G", ("a", "b")),
            _leaf("a", estimate=Estimate(0.0, 2.0)),
            _leaf("b", "left-arm", start=AtProgress("a", 0.5)),
        ),
    )
    p = Player(score, delay=3.0)
    p.run()
    assert abs(p.time_of("started", "b") - 1.0) <= 0.01 + 1e-9


def test_repeat_runs_a_leaf_n_times_before_it_ends() -> None:
    score = Score("G", (_inner("G", ("a",)), _leaf("a", n=2, repeat=3)))
    p = Player(score, delay=0.1)
    p.run()
    # 3 runs, the chain reports each whole track 0.1 s after it is given
    assert abs(p.time_of("ended", "a") - 0.3) < 0.02


def test_repeat_of_an_inner_part_reruns_its_children() -> None:
    score = Score(
        "P",
        (
            _inner("P", ("G",), level="phrase"),
            _inner("G", ("a", "b"), repeat=2),
            _leaf("a"),
            _leaf("b", start=AfterEnd("a")),
        ),
    )
    p = Player(score)
    p.run()
    assert [k for k, key, _ in p.log if key == "a"] == ["started", "ended", "started", "ended"]
    assert p.log[-1][:2] == ("ended", "P")


def test_a_leaf_that_takes_a_busy_chain_preempts_it() -> None:
    score = Score(
        "G",
        (_inner("G", ("a", "b")), _leaf("a", n=5), _leaf("b", start=AfterStart("a", 0.05))),
    )
    p = Player(score, delay=1.0)
    p.run()
    assert p.time_of("ended", "a") == p.time_of("started", "b")


class _EveryPartScheduler(Scheduler):
    """The scheduler as it was first written: `advance` looks at every part each pass."""

    def advance(self, t: float) -> list:  # type: ignore[override]
        out: list = []
        progress = True
        while progress:
            progress = False
            for key, part in self.parts.items():
                if self.state[key].started is None and self._armed(key) and self._fired(part, t):
                    out += self._start(part, t)
                    progress = True
        return out


def _actions(scheduler: Scheduler, delay: float) -> list[tuple[object, ...]]:
    """Every action in order, driven like `Player` (each track reached after `delay`)."""
    log: list[tuple[object, ...]] = []
    pending: list[tuple[float, Dispatch]] = []

    def take(actions: list, t: float) -> None:
        nonlocal pending
        for a in actions:
            if isinstance(a, PartEvent):
                log.append((a.kind, a.key, round(a.t, 6)))
            else:
                log.append(("dispatch", a.chain, a.leaf, a.first, round(t, 6)))
                pending = [(due, d) for due, d in pending if d.chain != a.chain]
                pending.append((t + delay, a))

    t = 0.0
    while not scheduler.done and t < 20.0:
        take(scheduler.advance(t), t)
        due = [(d_t, d) for d_t, d in pending if d_t <= t + 1e-9]
        pending = [p for p in pending if p not in due]
        for _, d in due:
            take(scheduler.target_done(d.chain, d.leaf, d.first + len(d.targets) - 1, t), t)
        t = round(t + 0.01, 9)
    return log


@settings(max_examples=150, deadline=None)
@given(scores(max_parts=12), st.sampled_from([0.0, 0.03, 0.25]))
def test_advance_fires_what_a_look_at_every_part_fires_in_the_same_order(
    score: Score, delay: float
) -> None:
    assert _actions(Scheduler(score), delay) == _actions(_EveryPartScheduler(score), delay)
