"""Solving a block's timing: every sync point of every behaviour at a time (s from the
block's start), as the block's attributes and constraints ask, within what each
behaviour can do (docs/bml.md, "Scheduling").

A behaviour's timing is a `Shape`: its sync points in order and the gaps between them,
each with the lengths it may take. A gesture's preparation, stroke and retraction last
what the motion model says (fixed gaps); its pre-stroke hold (ready to strokeStart) and
post-stroke hold (strokeEnd to relax) may last any time from 0. A speech's gaps are the
speech's own; a wait lasts any time.

Times are equalities between sync points (``start="speech1:s1+0.2"``,
``<synchronize>``) or with the block's clock (``start="2"``), and inequalities
(``<before>``, ``<after>``). Behaviours linked by equalities are placed together, from
one that the clock anchors if any, each from the times its placed neighbours give it; a
group with no anchor starts at the block's start. What cannot be met is an
IMPOSSIBLE_TO_SCHEDULE warning, and the nearest timing that can: the more important
sync point is kept (the stroke first) and the others move.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from itertools import pairwise

from .model import BmlWarning, Constraint, SyncRef

#: Which of a behaviour's required times wins when they cannot all be met.
PRIORITY = ("stroke", "strokeStart", "strokeEnd", "ready", "relax", "start", "end")
#: Two times this close (s) are the same time.
EPS = 1e-6


@dataclass(frozen=True)
class Gap:
    """How long the time between two sync points may be (s): at least ``low``, at most
    ``high``, ``nominal`` when nothing asks otherwise."""

    low: float
    nominal: float
    high: float

    @staticmethod
    def fixed(seconds: float) -> Gap:
        return Gap(seconds, seconds, seconds)

    @staticmethod
    def hold(nominal: float = 0.0) -> Gap:
        return Gap(0.0, nominal, math.inf)


@dataclass(frozen=True)
class Shape:
    """A behaviour's sync points in order, and the gaps between them."""

    points: tuple[str, ...]
    gaps: tuple[Gap, ...]

    def index(self, point: str) -> int | None:
        return self.points.index(point) if point in self.points else None

    def span(self, i: int, j: int) -> tuple[float, float]:
        """The least and most time from point i to point j (i <= j)."""
        gaps = self.gaps[i:j]
        return sum(g.low for g in gaps), sum(g.high for g in gaps)


@dataclass(frozen=True)
class Timed:
    """A behaviour to place: its id, shape, and the times its own attributes ask for."""

    id: str
    shape: Shape
    syncs: tuple[tuple[str, SyncRef], ...] = ()


@dataclass
class Schedule:
    """Each behaviour's sync point times, and the warnings on the way."""

    times: dict[str, dict[str, float]] = field(default_factory=dict)
    warnings: list[BmlWarning] = field(default_factory=list)
    #: the behaviours whose times the block's clock fixes (not moved as a group)
    anchored: set[str] = field(default_factory=set)


@dataclass(frozen=True)
class _Link:
    """t(a, pa) + da = t(b, pb) + db."""

    a: str
    pa: str
    da: float
    b: str
    pb: str
    db: float
    what: str


@dataclass(frozen=True)
class _Anchor:
    id: str
    point: str
    t: float
    what: str


def solve(
    block_id: str, behaviours: Sequence[Timed], constraints: Sequence[Constraint] = ()
) -> Schedule:
    """Every behaviour's sync point times (s from the block's start)."""
    out = Schedule()
    shapes = {b.id: b.shape for b in behaviours}
    links, anchors, order_rules = _relations(block_id, behaviours, constraints, shapes, out)
    groups = _groups([b.id for b in behaviours], links)
    for group in groups:
        _place_group(block_id, group, shapes, links, anchors, out)
    _orders(block_id, order_rules, shapes, links, out)
    return out


def _relations(
    block_id: str,
    behaviours: Sequence[Timed],
    constraints: Sequence[Constraint],
    shapes: Mapping[str, Shape],
    out: Schedule,
) -> tuple[list[_Link], list[_Anchor], list[tuple[str, SyncRef, SyncRef]]]:
    links: list[_Link] = []
    anchors: list[_Anchor] = []

    def known(ref: SyncRef, about: str, what: str) -> tuple[str, str] | None:
        """(behaviour, point) for a reference, or None with a warning."""
        if ref.behaviour is None:
            return None
        bid = ref.behaviour
        if bid.startswith(block_id + ":"):
            bid = bid[len(block_id) + 1 :]
        if ":" in bid:
            _warn(
                out,
                "NO_SUCH_TARGET",
                block_id,
                about,
                f"{what}: {ref} is another block's sync point (not followed)",
            )
            return ("", "")
        shape = shapes.get(bid)
        if shape is None:
            _warn(out, "NO_SUCH_TARGET", block_id, about, f"{what}: no behaviour {bid!r}")
            return ("", "")
        point = _point(shape, ref.sync)
        if point is None:
            _warn(
                out,
                "NO_SUCH_TARGET",
                block_id,
                about,
                f"{what}: {bid!r} has no sync point {ref.sync!r}",
            )
            return ("", "")
        return bid, point

    for b in behaviours:
        for name, ref in b.syncs:
            point = _point(b.shape, name)
            what = f"{name}={ref}"
            if point is None:
                _warn(out, "NO_SUCH_TARGET", block_id, b.id, f"{what}: no sync point {name!r}")
                continue
            other = known(ref, b.id, what)
            if other is None:
                anchors.append(_Anchor(b.id, point, ref.offset, what))
            elif other[0]:
                links.append(_Link(b.id, point, 0.0, other[0], other[1], ref.offset, what))
    order_rules: list[tuple[str, SyncRef, SyncRef]] = []
    for c in constraints:
        refs = ([c.ref] if c.ref is not None else []) + list(c.syncs)
        if c.kind != "synchronize":
            assert c.ref is not None
            order_rules += [(c.kind, c.ref, s) for s in c.syncs]
            continue
        resolved = [(r, known(r, "", f"<synchronize> {r}")) for r in refs]
        usable = [(r, k) for r, k in resolved if k is None or k[0]]
        if len(usable) < 2:
            continue
        first, key = usable[0]
        for ref, other in usable[1:]:
            what = f"<synchronize> {first} = {ref}"
            if key is None and other is None:
                if abs(first.offset - ref.offset) > EPS:
                    _warn(
                        out, "IMPOSSIBLE_TO_SCHEDULE", block_id, "", f"{what}: two different times"
                    )
            elif key is None:
                assert other is not None
                anchors.append(_Anchor(other[0], other[1], first.offset - ref.offset, what))
            elif other is None:
                anchors.append(_Anchor(key[0], key[1], ref.offset - first.offset, what))
            else:
                links.append(
                    _Link(other[0], other[1], ref.offset, key[0], key[1], first.offset, what)
                )
    return links, anchors, order_rules


def _point(shape: Shape, name: str) -> str | None:
    if name in shape.points:
        return name
    from .reader import canonical_sync

    canonical = canonical_sync(name)
    return canonical if canonical in shape.points else None


def _groups(ids: list[str], links: list[_Link]) -> list[list[str]]:
    parent = {i: i for i in ids}

    def find(i: str) -> str:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for link in links:
        parent[find(link.a)] = find(link.b)
    groups: dict[str, list[str]] = {}
    for i in ids:
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())


def _place_group(
    block_id: str,
    group: list[str],
    shapes: Mapping[str, Shape],
    links: list[_Link],
    anchors: list[_Anchor],
    out: Schedule,
) -> None:
    anchored = [i for i in group if any(a.id == i for a in anchors)]
    todo = list(group)
    while todo:
        # the next: one the clock anchors, else one linked to a placed one, else the
        # first; of those, the least free (a speech before a wait), whose times the
        # others can then stretch to
        def score(i: str) -> tuple[int, int, int]:
            placed_links = sum(
                (lk.a == i and lk.b in out.times) or (lk.b == i and lk.a in out.times)
                for lk in links
            )
            free = sum(g.high > g.low for g in shapes[i].gaps)
            return (i in anchored, placed_links, -free)

        best = max(todo, key=score)
        todo.remove(best)
        required: list[tuple[str, float, str]] = [
            (a.point, a.t, a.what) for a in anchors if a.id == best
        ]
        for lk in links:
            if lk.a == best and lk.b in out.times and lk.b != best:
                required.append((lk.pa, out.times[lk.b][lk.pb] + lk.db - lk.da, lk.what))
            elif lk.b == best and lk.a in out.times and lk.a != best:
                required.append((lk.pb, out.times[lk.a][lk.pa] + lk.da - lk.db, lk.what))
        out.times[best] = _place(block_id, best, shapes[best], required, out)
        own = [lk for lk in links if lk.a == best and lk.b == best]
        if own:  # a time of its own (end="g1:start+3"): again, that point held where it is
            times = out.times[best]
            for lk in own:
                required += [
                    (lk.pb, times[lk.pb], lk.what),
                    (lk.pa, times[lk.pb] + lk.db - lk.da, lk.what),
                ]
            out.times[best] = _place(block_id, best, shapes[best], required, out)
    if anchored:
        out.anchored.update(group)
        for i in group:
            early = out.times[i][shapes[i].points[0]]
            if early < -EPS:
                _warn(
                    out,
                    "IMPOSSIBLE_TO_SCHEDULE",
                    block_id,
                    i,
                    f"it would start {-early:.3f} s before the block: it starts with it",
                )
                _shift(out.times[i], -early)
    else:
        early = min(out.times[i][shapes[i].points[0]] for i in group)
        for i in group:
            _shift(out.times[i], -early)


def _shift(times: dict[str, float], by: float) -> None:
    for k in times:
        times[k] = round(times[k] + by, 6)


def _place(
    block_id: str, bid: str, shape: Shape, required: list[tuple[str, float, str]], out: Schedule
) -> dict[str, float]:
    """One behaviour's times meeting as many of its required times as its shape allows."""
    rank = {p: i for i, p in enumerate(PRIORITY)}
    accepted: list[tuple[int, float]] = []
    for point, t, what in sorted(required, key=lambda r: rank.get(r[0], len(rank))):
        i = shape.index(point)
        assert i is not None
        clash = next((a for a in accepted if not _fits(shape, i, t, *a)), None)
        if clash is None:
            accepted.append((i, t))
            continue
        j, tj = clash
        _warn(
            out,
            "IMPOSSIBLE_TO_SCHEDULE",
            block_id,
            bid,
            f"{what}: {point} at {t:.3f} s cannot be met with {shape.points[j]} at {tj:.3f} s "
            f"({_between(shape, i, j)}): {point} at {_nearest(shape, i, j, tj):.3f} s",
        )
    if not accepted:
        accepted = [(0, 0.0)]
    accepted.sort()
    times = [0.0] * len(shape.points)
    i0, t0 = accepted[0]
    times[i0] = t0
    for k in range(i0 - 1, -1, -1):
        times[k] = times[k + 1] - shape.gaps[k].nominal
    for (i, ti), (j, tj) in pairwise(accepted):
        lengths = _spread(shape.gaps[i:j], tj - ti)
        for k, length in enumerate(lengths):
            times[i + k + 1] = times[i + k] + length
        times[j] = tj
    last = accepted[-1][0]
    for k in range(last + 1, len(shape.points)):
        times[k] = times[k - 1] + shape.gaps[k - 1].nominal
    return {p: round(t, 6) for p, t in zip(shape.points, times, strict=True)}


def _fits(shape: Shape, i: int, t: float, j: int, tj: float) -> bool:
    lo, hi = shape.span(min(i, j), max(i, j))
    gap = (tj - t) if i <= j else (t - tj)
    return lo - EPS <= gap <= hi + EPS


def _between(shape: Shape, i: int, j: int) -> str:
    lo, hi = shape.span(min(i, j), max(i, j))
    a, b = shape.points[min(i, j)], shape.points[max(i, j)]
    if hi == lo:
        return f"{a} to {b} lasts {lo:.3f} s"
    return f"{a} to {b} lasts {lo:.3f} s at least" + (
        "" if math.isinf(hi) else f", {hi:.3f} s at most"
    )


def _nearest(shape: Shape, i: int, j: int, tj: float) -> float:
    lo, _ = shape.span(min(i, j), max(i, j))
    return tj - lo if i < j else tj + lo


def _spread(gaps: Sequence[Gap], total: float) -> list[float]:
    """Lengths for ``gaps`` adding up to ``total``: the nominal ones, the difference
    taken by the gaps that can stretch (the last first) or shrink."""
    lengths = [g.nominal for g in gaps]
    extra = total - sum(lengths)
    for k in reversed(range(len(gaps))):
        if abs(extra) <= EPS:
            break
        room = (gaps[k].high - lengths[k]) if extra > 0 else (gaps[k].low - lengths[k])
        step = min(extra, room) if extra > 0 else max(extra, room)
        lengths[k] += step
        extra -= step
    return lengths


def _orders(
    block_id: str,
    rules: list[tuple[str, SyncRef, SyncRef]],
    shapes: Mapping[str, Shape],
    links: list[_Link],
    out: Schedule,
) -> None:
    """``<before>`` and ``<after>``: a listed time on the wrong side of the reference
    moves its behaviour (and what is linked to it) when nothing anchors it."""
    groups = _groups(list(out.times), links)
    group_of = {i: g for g in groups for i in g}
    for kind, ref, sync in rules:
        a = _time(block_id, ref, shapes, out)
        b = _time(block_id, sync, shapes, out)
        if a is None or b is None:
            continue
        t_ref, _ = a
        t_sync, bid = b
        wrong = t_sync < t_ref - EPS if kind == "after" else t_sync > t_ref + EPS
        if not wrong:
            continue
        what = f"<{kind} ref={ref}> {sync}"
        # move the listed time's group to the reference, else the reference's group
        # the other way
        for mover, by in ((bid, t_ref - t_sync), (a[1], t_sync - t_ref)):
            if mover is None or mover in out.anchored:
                continue
            members = group_of[mover]
            if min(out.times[i][shapes[i].points[0]] for i in members) + by >= -EPS:
                for i in members:
                    _shift(out.times[i], by)
                break
        else:
            message = f"{what}: at {t_sync:.3f} s, the reference at {t_ref:.3f} s"
            _warn(out, "IMPOSSIBLE_TO_SCHEDULE", block_id, bid or "", message)


def _time(
    block_id: str, ref: SyncRef, shapes: Mapping[str, Shape], out: Schedule
) -> tuple[float, str | None] | None:
    if ref.behaviour is None:
        return ref.offset, None
    bid = ref.behaviour.removeprefix(block_id + ":")
    if bid not in out.times:
        _warn(out, "NO_SUCH_TARGET", block_id, "", f"{ref}: no behaviour {bid!r}")
        return None
    point = _point(shapes[bid], ref.sync)
    if point is None:
        _warn(out, "NO_SUCH_TARGET", block_id, bid, f"{ref}: no sync point {ref.sync!r}")
        return None
    return out.times[bid][point] + ref.offset, bid


def _warn(out: Schedule, kind: str, block_id: str, about: str, message: str) -> None:
    target = f"{block_id}:{about}" if about else block_id
    out.warnings.append(BmlWarning(kind, target, message))  # type: ignore[arg-type]
