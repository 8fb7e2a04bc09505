"""The QSL hierarchy to the Score's timing tree (design decisions 11 to 13).

A phrase runs its gestures in sequence; a gesture runs elementary gestures of different
arms in parallel and those of one arm in sequence; an elementary gesture runs its
seq-gestems in parallel on one arm. Synchro rules then replace the start trigger of the
part they name, and `repeat` sets its run count (or adds a lexicon seq-gestem to an
elementary gesture, as in the crowd example).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..qsl import ast
from ..qsl.lexicon import CHILD_LEVEL, Lexicon
from ..score.model import (
    AfterEnd,
    AfterStart,
    AtProgress,
    AtTime,
    Level,
    Origin,
    Side,
    Track,
    Trigger,
    WithParent,
)
from .targets import TrackBuilder, origin_of


@dataclass
class Node:
    """A part under construction (the Score's `Part` is frozen)."""

    key: str
    level: Level
    arm: Side
    name: str | None
    origin: Origin | None
    parent: str | None
    start: Trigger = field(default_factory=WithParent)
    children: list[str] = field(default_factory=list)
    track: Track | None = None
    repeat: int = 1


def _side(arm: ast.Arm | None) -> Side | None:
    if arm is None:
        return None
    return "left" if arm == "left-arm" else "right"


class Assembler:
    """Walks one performed description and its references into nodes, parents first."""

    def __init__(self, lexicon: Lexicon, tracks: TrackBuilder, dominant: Side) -> None:
        self.lexicon, self.tracks, self.dominant = lexicon, tracks, dominant
        self.nodes: dict[str, Node] = {}
        self._unrolled_rules: set[int] = set()  # repeat rules done by unrolling (by id())

    def build(self, desc: ast.Description) -> str:
        root = desc.id or "performance"
        self._node(desc, root, desc.id, None, None, desc.span)
        return root

    # ---- the walk ---------------------------------------------------------------------

    def _node(
        self,
        desc: ast.Description,
        key: str,
        name: str | None,
        parent: str | None,
        hint: Side | None,
        span: ast.Span,
    ) -> Node:
        arm = self._arm_of(desc, hint)
        level: Level = ast.LEVEL[type(desc)]  # type: ignore[assignment]
        node = Node(key, level, arm, name, origin_of(span), parent)
        self.nodes[key] = node
        if isinstance(desc, ast.SeqGestem):
            node.track = self.tracks.track(desc.items, arm, key)
            return node
        children = self._unrolled(desc, self._children(desc, arm))
        labels = _labels([name for _, name, _, _ in children])
        for (child, child_name, child_hint, span_), label in zip(children, labels, strict=True):
            child_key = self._unique(f"{key}/{label}")
            node.children.append(child_key)
            self._node(child, child_key, child_name, key, child_hint, span_)
        self._sequence(node)
        self._apply_rules(desc, node)
        return node

    def _children(
        self, desc: ast.Phrase | ast.Gesture | ast.ElementaryGesture, hint: Side | None
    ) -> list[tuple[ast.Description, str | None, Side | None, ast.Span]]:
        level = CHILD_LEVEL[type(desc)]
        out: list[tuple[ast.Description, str | None, Side | None, ast.Span]] = []
        for child in desc.children:
            if isinstance(child, ast.Reference):
                found = self.lexicon.get(child.id)
                if found is None or level is None or not isinstance(found, level):
                    continue  # reported by the checks; the compiler never runs on errors
                out.append((found, child.id, _side(child.arm) or hint, child.span))
            else:
                out.append((child, child.id, hint, child.span))
        if isinstance(desc, ast.ElementaryGesture):
            out += self._repeated_seq_gestems(desc, {n for _, n, _, _ in out}, hint)
        return out

    def _unrolled(
        self,
        desc: ast.Phrase | ast.Gesture | ast.ElementaryGesture,
        children: list[tuple[ast.Description, str | None, Side | None, ast.Span]],
    ) -> list[tuple[ast.Description, str | None, Side | None, ast.Span]]:
        """`repeat(n) A B ...` over parts that run in sequence (a phrase's, or one arm's
        elementary gestures in a gesture): the run of children from the first named to
        the last, n times over (A B A B, the paper's repeated sequence; a part named alone
        is repeated by its run count instead)."""
        if isinstance(desc, ast.ElementaryGesture):
            return children  # its seq-gestems run in parallel
        out = list(children)
        for rule in desc.rules:
            if not isinstance(rule, ast.Repeat) or len(set(rule.ids)) < 2:
                continue
            named = [i for i, (_, name, _, _) in enumerate(out) if name in rule.ids]
            if len({out[i][1] for i in named}) < len(set(rule.ids)):
                continue  # not all among the children: each part repeated on its own
            first, last = named[0], named[-1]
            run = out[first : last + 1]
            out[first : last + 1] = run * rule.count
            self._unrolled_rules.add(id(rule))
        return out

    def _repeated_seq_gestems(
        self, eg: ast.ElementaryGesture, present: set[str | None], hint: Side | None
    ) -> list[tuple[ast.Description, str | None, Side | None, ast.Span]]:
        """`repeat(n) X` in an elementary gesture's header, X a lexicon seq-gestem."""
        out: list[tuple[ast.Description, str | None, Side | None, ast.Span]] = []
        for rule in eg.rules:
            if not isinstance(rule, ast.Repeat):
                continue
            for name in rule.ids:
                found = self.lexicon.get(name)
                if name not in present and isinstance(found, ast.SeqGestem):
                    out.append((found, name, hint, rule.span))
                    present.add(name)
        return out

    def _arm_of(self, desc: ast.Description, hint: Side | None) -> Side:
        explicit = _side(desc.arm)
        if explicit is None and isinstance(desc, ast.ElementaryGesture):
            for child in desc.children:
                found = self.lexicon.get(child.id) if isinstance(child, ast.Reference) else child
                if isinstance(child, ast.Reference) and child.arm is not None:
                    explicit = _side(child.arm)
                elif isinstance(found, ast.SeqGestem) and found.arm is not None:
                    explicit = _side(found.arm)
                if explicit is not None:
                    break
        return explicit or hint or self.dominant

    def _unique(self, key: str) -> str:
        if key not in self.nodes:
            return key
        n = 2
        while f"{key}#{n}" in self.nodes:
            n += 1
        return f"{key}#{n}"

    # ---- composition and rules ---------------------------------------------------------

    def _sequence(self, node: Node) -> None:
        """Sequential starts: every gesture of a phrase, elementary gestures per arm."""
        if node.level == "elementary-gesture":
            return
        last: dict[Side | None, str] = {}
        for key in node.children:
            child = self.nodes[key]
            lane = child.arm if node.level == "gesture" else None
            if lane in last:
                child.start = AfterEnd(last[lane])
            last[lane] = key

    def _apply_rules(self, desc: ast.Description, node: Node) -> None:
        if not desc.rules:
            return
        scope = self._scope(node)
        for rule in desc.rules:
            if isinstance(rule, ast.Repeat):
                if id(rule) in self._unrolled_rules:
                    continue  # done by unrolling the sequence
                for name in rule.ids:
                    for key in scope.get(name, []):
                        self.nodes[key].repeat = rule.count
                continue
            targets = scope.get(rule.target, [])
            if not targets:
                continue
            target = self.nodes[targets[0]]
            if isinstance(rule, ast.SynchroAbs):
                target.start = AtTime(rule.delay.seconds)
            elif (ref := scope.get(rule.reference)) and ref[0] != target.key:
                if isinstance(rule, ast.Synchro1):
                    self._retime(target, AtProgress(ref[0], rule.percent / 100.0))
                else:
                    self._retime(target, AfterStart(ref[0], rule.delay.seconds))

    def _retime(self, node: Node, trigger: AfterStart | AtProgress) -> None:
        """Tie `node` to the part `trigger.ref`. When that part comes after `node` in a
        sequence, `node` leaves the sequence (what followed it follows what it followed),
        so `synchro1 at (50) % from A B`, A listed before B, does not make B wait for A
        while A waits for B."""
        if node.parent is not None and self._follows(node, trigger.ref):
            for key in self.nodes[node.parent].children:
                sibling = self.nodes[key]
                if sibling.start == AfterEnd(node.key):
                    sibling.start = node.start
        node.start = trigger

    def _follows(self, node: Node, ref: str) -> bool:
        """Whether `ref` is, or lies inside, a part that waits for `node` to end."""
        assert node.parent is not None
        siblings = [self.nodes[k] for k in self.nodes[node.parent].children]
        waiting, grew = {node.key}, True
        while grew:
            grew = False
            for s in siblings:
                if (
                    isinstance(s.start, AfterEnd)
                    and s.start.ref in waiting
                    and s.key not in waiting
                ):
                    waiting.add(s.key)
                    grew = True
        waiting.discard(node.key)
        return any(ref == k or ref.startswith(k + "/") for k in waiting)

    def _scope(self, node: Node) -> dict[str, list[str]]:
        """Names of `node` and of every part inside it (the checks made them unique)."""
        out: dict[str, list[str]] = {}
        stack = [node.key]
        while stack:
            current = self.nodes[stack.pop()]
            if current.name is not None:
                out.setdefault(current.name, []).append(current.key)
            stack += reversed(current.children)
        return out


def _labels(names: list[str | None]) -> list[str]:
    """Key segments for siblings: the id when it is unique among them, else the index."""
    out = []
    for i, name in enumerate(names, start=1):
        unique = name is not None and names.count(name) == 1 and "/" not in name
        out.append(name if unique and name is not None else str(i))
    return out
