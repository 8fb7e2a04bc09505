"""The checks of the performance as a whole: synchronisation rules, the solid body, and
human speed profiles.

- A **synchro** rule holds when its part starts within `SYNC_MS` of when the rule says,
  reckoned on what was performed (synchro1's p % of the reference's measured duration).
- The **body** holds when no point of either hand (the palm's two faces, every finger
  joint and fingertip) goes more than `INSIDE_CM` into the torso's box or the cranium's sphere
  (the avatar's collision shapes) in any frame, the return to rest included.
- A **profile** holds for every discrete movement of the palm over `MIN_MOVE_CM` (to a
  target that the hand settles on, not along a smooth path's via points): its
  speed profile correlates with minimum jerk at `MIN_CORRELATION` or better, peaks
  within `PEAK_AT` of its duration, no faster than `MAX_SPEED`, with a peak acceleration
  at most `MAX_ACCELERATION_RATIO` times that of a minimum-jerk movement of the same
  length and duration.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from ..avatar import Avatar
from ..avatar.body import Body, hand_point_names
from ..laws.measures import profile_metrics
from ..score.model import AfterStart, AtProgress, AtTime, SpatialTarget
from .checks import Check
from .performance import Arr, Performance

SYNC_MS = 20.0
INSIDE_CM = 0.5
MIN_MOVE_CM = 5.0
MIN_CORRELATION = 0.95
PEAK_AT = (0.4, 0.6)
MAX_SPEED = 2.0  # m/s
MAX_ACCELERATION_RATIO = 2.0
#: The peak acceleration of a minimum-jerk movement of length D and duration T is this
#: times D / T^2 (10 sqrt(3) / 3).
_MJ_PEAK_ACCELERATION = 10.0 * math.sqrt(3.0) / 3.0
#: A movement starts and ends where the palm's speed is under this share of its peak.
_ONSET = 0.05


def synchro_checks(p: Performance) -> Iterator[Check]:
    starts, ends = p.times("started"), p.times("ended")
    parents = {c: part.key for part in p.score.parts for c in part.children}
    for part in p.score.parts:
        trigger = part.start
        name = part.name or part.key
        if isinstance(trigger, AtProgress):
            ref = trigger.ref
            if ref not in starts or ref not in ends:
                continue
            expected = starts[ref] + trigger.fraction * (ends[ref] - starts[ref])
            label = f"{name} at {trigger.fraction * 100:g} % of {ref}"
        elif isinstance(trigger, AfterStart):
            if trigger.ref not in starts:
                continue
            expected = starts[trigger.ref] + trigger.delay
            label = f"{name} {trigger.delay * 1000:g} ms after {trigger.ref} starts"
        elif isinstance(trigger, AtTime):
            floor = starts.get(parents.get(part.key, ""), 0.0)
            expected = max(trigger.seconds, floor)
            label = f"{name} at {trigger.seconds:g} s"
        else:
            continue
        if part.key not in starts:
            yield Check(
                "synchro",
                label,
                math.inf,
                "ms",
                f"<= {SYNC_MS:g} ms",
                False,
                part.origin,
                "never started",
            )
            continue
        off = abs(starts[part.key] - expected) * 1000.0
        yield Check("synchro", label, off, "ms", f"<= {SYNC_MS:g} ms", off <= SYNC_MS, part.origin)


def body_check(p: Performance, avatar: Avatar) -> Check:
    """The deepest any hand point goes into the torso or the head, over every frame."""
    names = [
        f"{side}_{part}"
        for side in ("left", "right")
        for part in (
            "palm",
            "palm_back",
            *(n.partition("_")[2] for n in hand_point_names(side)[1:]),
        )
    ]
    hand = np.concatenate([p.hand("left", avatar), p.hand("right", avatar)], axis=1)
    depth, _, head = Body(avatar).depth(hand)
    frame, point = np.unravel_index(int(np.argmax(depth)), depth.shape)
    deepest = max(float(depth[frame, point]), 0.0) * 100.0
    where = "the head" if head[frame, point] else "the torso"
    detail = f"{names[point]} into {where} at {p.motion.t[frame]:.2f} s" if deepest > 0 else ""
    limit = f"<= {INSIDE_CM:g} cm inside"
    ok = deepest <= INSIDE_CM
    return Check("body", "the hands stay out of the body", deepest, "cm", limit, ok, None, detail)


def profile_checks(p: Performance) -> Iterator[Check]:
    """One check per discrete palm movement of every arm track."""
    t = p.motion.t
    for part in p.score.parts:
        track = part.track
        if track is None or not track.chain.endswith("-arm"):
            continue
        palm = p.point(f"{part.arm}_palm")
        for index, target in enumerate(track.targets):
            if not isinstance(target, SpatialTarget) or target.window > 0:
                continue
            before = track.targets[index - 1] if index else None
            if isinstance(before, SpatialTarget) and before.window > 0:
                continue  # the end of a smooth path: not a movement of its own
            for hold in p.reached(part.key, track.chain, index):
                start = p.previous_report(track.chain, hold.t)
                found = _movement(t, palm, p.frame_at(start), hold.first, hold.stop)
                if found is not None:
                    label = f"{part.arm} palm to target {index} of {part.name or part.key}"
                    yield _profile_check(t, palm, found, target, label)


def _movement(t: Arr, x: Arr, first: int, reached: int, stop: int) -> tuple[int, int] | None:
    """The frames [on, off] of the movement that ends in a target reached at frame
    `reached`: about its speed peak between `first` (the chain's previous report) and
    then, from where the speed rises over `_ONSET` of the peak to where it falls under it
    again (at the latest at `stop`, the end of the target's hold)."""
    if reached - first < 3:
        return None
    v = np.linalg.norm(np.diff(x[first:stop], axis=0), axis=1) / np.diff(t[first:stop])
    peak = int(np.argmax(v[: reached - first]))
    low = v < _ONSET * v[peak]
    before = np.nonzero(low[:peak])[0]
    after = np.nonzero(low[peak:])[0]
    on = int(before[-1]) if len(before) else 0
    off = peak + int(after[0]) if len(after) else len(v) - 1
    if float(np.linalg.norm(x[first + off + 1] - x[first + on])) * 100.0 < MIN_MOVE_CM:
        return None
    return first + on, first + off + 1


def _profile_check(
    t: Arr, x: Arr, frames: tuple[int, int], target: SpatialTarget, label: str
) -> Check:
    on, off = frames
    tt, xx = t[on : off + 1] - t[on], x[on : off + 1]
    v = np.linalg.norm(np.diff(xx, axis=0), axis=1) / np.diff(tt)
    tv = (tt[1:] + tt[:-1]) / 2.0
    duration = float(tt[-1])
    metrics = profile_metrics(tv, v, duration)
    length = float(np.sum(np.linalg.norm(np.diff(xx, axis=0), axis=1)))
    acc = np.abs(np.diff(v) / np.diff(tv)) if len(v) > 1 else np.zeros(1)
    ratio = float(np.max(acc)) / (_MJ_PEAK_ACCELERATION * length / duration**2)
    peak_speed = float(np.max(v))
    ok = (
        metrics.correlation >= MIN_CORRELATION
        and PEAK_AT[0] <= metrics.time_to_peak <= PEAK_AT[1]
        and peak_speed <= MAX_SPEED
        and ratio <= MAX_ACCELERATION_RATIO
    )
    detail = (
        f"peak at {metrics.time_to_peak:.2f}, {peak_speed:.2f} m/s, "
        f"acceleration {ratio:.1f}x minimum jerk, {length * 100:.0f} cm in {duration:.2f} s"
    )
    limit = (
        f">= {MIN_CORRELATION:g}, peak {PEAK_AT[0]:g}-{PEAK_AT[1]:g}, <= {MAX_SPEED:g} m/s, "
        f"<= {MAX_ACCELERATION_RATIO:g}x"
    )
    return Check("profile", label, metrics.correlation, "", limit, ok, target.origin, detail)
