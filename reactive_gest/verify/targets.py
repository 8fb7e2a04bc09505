"""The checks of every target: places and contacts, hand shapes, orientations.

- A **contact** (`point(contact, L)`) holds when some part of the hand touches L: the
  nearest of the palm's two faces (half the palm's thickness either side of its centre),
  the finger joints and the fingertips comes within `CONTACT_CM` of L's frame, as it is
  in that frame (a place on the other arm moves with it).
- A **near** place (`point(near, L)`) keeps that nearest part `NEAR_CM` from L: close,
  not touching.
- A **place** of the sign space (`point(direction, distance)`, `point(here, ...)`) holds
  when the palm centre enters the target's accuracy sphere there; one the compiler found
  out of reach fails.
- A **hand shape** holds when every finger's joints are within the target's accuracy of
  the shape; the worst finger is named.
- An **orientation** holds when the palm normal and the metacarpus are both within the
  target's accuracy; an absolute one must also be **held** within `HELD_DEG` until its
  elementary gesture ends.

Each is measured at the best frame of the target's hold (`performance.py`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from ..avatar import Avatar, Side
from ..avatar.hand import FINGERS
from ..avatar.space import SignSpace
from ..control.params import WristParams
from ..qsl import ast
from ..qsl.formatter import format_item, format_location
from ..score.model import ConfigurationTarget, OrientationTarget, Part, SpatialTarget
from .checks import Check
from .performance import Arr, Performance, Reached

#: A contact is made within this of the skin (cm): a finger's half-thickness, the
#: avatar's surfaces being boxes and spheres.
CONTACT_CM = 1.0
#: A near place is this far from the body (cm): not touching, within a hand's width.
NEAR_CM = (0.5, 7.0)
#: An absolute orientation is held within this while its arm moves (degrees).
HELD_DEG = 15.0


def _angles(a: Arr, b: Arr) -> Arr:
    """Angles (degrees) between the rows of a (N, 3) and of b (N, 3)."""
    cos = np.sum(a * b, axis=1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    return np.asarray(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))), dtype=np.float64)


class TargetChecks:
    """The checks of one performance's targets."""

    def __init__(self, performance: Performance, avatar: Avatar, out_of_reach: set[str]) -> None:
        self.p, self.avatar = performance, avatar
        self.space = SignSpace(avatar)
        self.out_of_reach = out_of_reach  # "source:line:column" of places found out of reach

    def all(self) -> Iterator[Check]:
        for part in self.p.score.parts:
            if part.track is None:
                continue
            kind = part.track.chain.partition("-")[2]
            if kind == "arm":
                yield from self._movements(part)
            elif kind == "hand":
                yield from self._shapes(part)
            else:
                yield from self._orientations(part)

    # ---- places ------------------------------------------------------------------------

    def _movements(self, part: Part) -> Iterator[Check]:
        assert part.track is not None
        targets = part.track.targets
        groups: list[list[int]] = []
        for i, target in enumerate(targets):
            if groups and targets[groups[-1][0]].origin == target.origin:
                groups[-1].append(i)
            else:
                groups.append([i])
        for group in groups:
            item = self.p.item(targets[group[0]].origin)
            if not isinstance(item, ast.Movement):
                continue
            for location, index in _ends(item, group):
                yield self._place(part, location, index)

    def _place(self, part: Part, location: ast.Location, index: int) -> Check:
        assert part.track is not None
        chain, side = part.track.chain, part.arm
        target = part.track.targets[index]
        assert isinstance(target, SpatialTarget)
        label = format_location(location)
        holds = self.p.reached(part.key, chain, index)
        s = location.span
        what: str = location.proximity if isinstance(location, ast.BodyPoint) else "place"
        if what == "contact":
            limit = f"<= {CONTACT_CM:g} cm"
        elif what == "near":
            limit = f"{NEAR_CM[0]:g}-{NEAR_CM[1]:g} cm"
        else:
            limit = f"<= {target.accuracy * 100:g} cm"
        if not holds:
            return Check(what, label, math.inf, "cm", limit, False, target.origin, "never reached")
        far_note = "reported out of reach" if any(h.out_of_reach for h in holds) else ""
        if isinstance(location, ast.BodyPoint):
            frame = self.space.body_frame(location, side)
            gaps = [self._gap(side, frame, h) for h in holds]
            gap = max(gaps)  # the worst run of a repeated part
            ok = gap <= CONTACT_CM if what == "contact" else NEAR_CM[0] <= gap <= NEAR_CM[1]
            detail = ", ".join(x for x in (f"to {frame}", far_note) if x)
            return Check(what, label, gap, "cm", limit, ok, target.origin, detail)
        palm = self.p.point(f"{side}_palm")
        goal = np.asarray(target.position)
        miss = max(
            float(np.min(np.linalg.norm(palm[h.first : h.stop] - goal, axis=1))) for h in holds
        )
        miss_cm = miss * 100.0
        far = f"{s.source}:{s.start.line}:{s.start.column}" in self.out_of_reach
        ok = not far and miss <= target.accuracy + 1e-4
        return Check(
            what, label, miss_cm, "cm", limit, ok, target.origin, "out of reach" if far else ""
        )

    def _gap(self, side: Side, frame: str, hold: Reached) -> float:
        """The least distance (cm) from the hand to `frame` over the hold: from either face
        of the palm or any finger joint or fingertip."""
        span = slice(hold.first, hold.stop)
        at = self.p.point(frame)[span][:, None, :]
        points = self.p.hand(side, self.avatar)[span]
        return float(np.min(np.linalg.norm(points - at, axis=2))) * 100.0

    # ---- hand shapes -------------------------------------------------------------------

    def _shapes(self, part: Part) -> Iterator[Check]:
        assert part.track is not None
        chain = part.track.chain
        columns = list(self.avatar.hand_indices(part.arm))
        q = self.p.motion.q[:, columns]
        for index, target in enumerate(part.track.targets):
            assert isinstance(target, ConfigurationTarget)
            item = self.p.item(target.origin)
            label = _label(item, "configuration")
            limit = f"<= {math.degrees(target.accuracy):.1f} deg per joint"
            holds = self.p.reached(part.key, chain, index)
            if not holds:
                yield Check(
                    "shape", label, math.inf, "deg", limit, False, target.origin, "never reached"
                )
                continue
            goal = np.asarray(target.angles)
            worst, finger = 0.0, ""
            for h in holds:
                err = np.degrees(np.abs(q[h.first : h.stop] - goal))  # (frames, 20)
                per_finger = err.reshape(len(err), 5, 4).max(axis=2)  # (frames, 5)
                best = int(np.argmin(per_finger.max(axis=1)))
                k = int(np.argmax(per_finger[best]))
                if per_finger[best, k] >= worst:
                    worst, finger = float(per_finger[best, k]), FINGERS[k]
            ok = worst <= math.degrees(target.accuracy) + 1e-6
            yield Check("shape", label, worst, "deg", limit, ok, target.origin, f"worst: {finger}")

    # ---- orientations ------------------------------------------------------------------

    def _orientations(self, part: Part) -> Iterator[Check]:
        assert part.track is not None
        chain, side = part.track.chain, part.arm
        k = 0 if side == "left" else 1
        palm = self.p.motion.palm_normal[:, k]
        meta = self.p.motion.metacarpus[:, k]
        ends = self.p.times("ended")
        parent = self._parent(part.key)
        last_index = len(part.track.targets) - 1
        for index, target in enumerate(part.track.targets):
            assert isinstance(target, OrientationTarget)
            label = _label(self.p.item(target.origin), "orientation")
            limit = f"<= {math.degrees(target.accuracy):.1f} deg"
            holds = self.p.reached(part.key, chain, index)
            if not holds:
                never = "never reached"
                yield Check(
                    "orientation", label, math.inf, "deg", limit, False, target.origin, never
                )
                continue
            worst, held = 0.0, 0.0
            for h in holds:
                stop = h.stop
                if target.frame == "absolute" and index == last_index and parent in ends:
                    stop = max(self.p.frame_at(ends[parent]), h.first + 1)
                want_palm, want_meta = self._wanted(target, side, h, stop)
                off = np.maximum(
                    _angles(palm[h.first : stop], want_palm),
                    _angles(meta[h.first : stop], want_meta),
                )
                worst = max(worst, float(np.min(off[: h.stop - h.first])))
                held = max(held, float(np.max(off)))
            ok = worst <= math.degrees(target.accuracy) + 1e-6
            far = ", reported out of reach" if any(h.out_of_reach for h in holds) else ""
            yield Check(
                "orientation", label, worst, "deg", limit, ok, target.origin, target.frame + far
            )
            if target.frame == "absolute" and index == last_index:
                limit = f"<= {HELD_DEG:g} deg"
                yield Check(
                    "held",
                    label,
                    held,
                    "deg",
                    limit,
                    held <= HELD_DEG,
                    target.origin,
                    "until its gesture ends",
                )

    def _wanted(
        self, target: OrientationTarget, side: Side, hold: Reached, stop: int
    ) -> tuple[Arr, Arr]:
        """The palm normal and metacarpus the target asks for over frames [first, stop):
        fixed in the body (absolute), or read in the forearm's frame (relative: as they
        would be with the forearm in its reference pose, turned as the arm has turned
        from there; `control/wrist.py`)."""
        frames = stop - hold.first
        palm = np.repeat(np.asarray(target.palm, dtype=np.float64)[None], frames, axis=0)
        meta = np.repeat(np.asarray(target.metacarpus, dtype=np.float64)[None], frames, axis=0)
        if target.frame == "absolute":
            return palm, meta
        reference = np.array(self.avatar.rest_q, dtype=np.float64)
        reference[list(self.avatar.arm_indices(side))[:4]] = WristParams().reference_posture
        q = np.vstack([reference, self.p.motion.q[hold.first : stop]])
        rotations, _ = self.avatar.frame_poses(q)
        elbow = rotations[:, self.avatar.frame_index(f"{side}_elbow")]  # (1 + frames, 3, 3)
        turn = elbow[1:] @ elbow[0].T  # how the arm turned from the reference
        return np.einsum("nij,nj->ni", turn, palm), np.einsum("nij,nj->ni", turn, meta)

    def _parent(self, key: str) -> str:
        for part in self.p.score.parts:
            if key in part.children:
                return part.key
        return key


def _ends(item: ast.Movement, group: list[int]) -> list[tuple[ast.Location, int]]:
    """The places a movement must pass exactly, with the target index that is there: its
    one place (pointing), its start (first target) and its end (last target)."""
    locs = item.locations
    first, last = group[0], group[-1]
    match item.primitive:
        case "pointing":
            return [(locs[0], last)]
        case "straight-line":
            return [(locs[0], first), (locs[1], last)]
        case "curve" | "spiral":
            return [(locs[0], first), (locs[-1], last)]
        case "wave" | "zigzag":
            return [(locs[0], first)]
        case _:  # an ellipse is inscribed in its corners: it passes none of them
            return []


def _label(item: ast.Item | None, kind: str) -> str:
    return kind if item is None else format_item(item)
