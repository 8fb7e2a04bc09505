"""How fast the quantitative language reads and writes: a generated 10,000-target score.

Prints the figures and writes them as JSON (``--out``, default
benchmarks/results/score.json). Printing, parsing (with validation), validation alone and
the JSON round trip are timed in one run, so their ratios can be compared across machines.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from reactive_gest.score import (
    format_score,
    parse_score,
    score_from_json,
    score_to_json,
    validate_score,
)
from reactive_gest.score import model as m
from reactive_gest.score.parser import _lark


def phrase(targets: int) -> m.Score:
    """Signs of one elementary gesture each: 6 arm targets, 2 wrist, 2 hand per sign."""
    parts: list[m.Part] = []
    signs = max(1, targets // 10)
    keys = [f"Phrase/{n}" for n in range(signs)]
    parts.append(m.Part("Phrase", "phrase", "right", children=tuple(keys)))
    for n, key in enumerate(keys):
        here = m.Origin("bench.qsl", 10 * n + 1, 3)
        start = m.AfterEnd(keys[n - 1]) if n else m.WithParent()
        leaves = (f"{key}/move", f"{key}/wrist", f"{key}/hand")
        parts.append(m.Part(key, "elementary-gesture", "right", start, leaves, origin=here))
        arm = tuple(
            m.SpatialTarget((0.1 + 0.01 * i, 0.3, 1.2 - 0.003 * n), 0.02, 0.1, here)
            for i in range(6)
        )
        wrist = tuple(m.OrientationTarget((0.0, 0.0, 1.0), (0.0, 1.0, 0.1 * i)) for i in range(2))
        hand = tuple(m.ConfigurationTarget(tuple(0.05 * j for j in range(20))) for _ in range(2))
        estimate = m.Estimate(0.5 * n, 0.5)
        tracks = (
            m.Track("right-arm", arm, True),
            m.Track("right-wrist", wrist),
            m.Track("right-hand", hand),
        )
        for leaf, track in zip(leaves, tracks, strict=True):
            parts.append(m.Part(leaf, "seq-gestem", "right", track=track, estimate=estimate))
    return m.Score("Phrase", tuple(parts))


def best_of(repeats: int, fn: Callable[[], object]) -> tuple[float, float, float]:
    """Best and median wall time, and best CPU time (steadier on a busy machine)."""
    times, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        fn()
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return min(times), statistics.median(times), min(cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--targets", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/score.json"))
    args = parser.parse_args()

    start = time.perf_counter()
    _lark()
    build = time.perf_counter() - start
    score = phrase(args.targets)
    text = format_score(score)
    assert parse_score(text, "bench.score") == score
    wire = json.dumps(score_to_json(score))
    n_targets = sum(len(p.track.targets) for p in score.parts if p.track)
    figures = {
        "print": best_of(args.repeats, lambda: format_score(score)),
        "parse": best_of(args.repeats, lambda: parse_score(text, "bench.score")),
        "validate": best_of(args.repeats, lambda: validate_score(score)),
        "json_out": best_of(args.repeats, lambda: json.dumps(score_to_json(score))),
        "json_in": best_of(args.repeats, lambda: score_from_json(json.loads(wire))),
    }
    result = {
        "targets": n_targets,
        "parts": len(score.parts),
        "text_bytes": len(text.encode()),
        "json_bytes": len(wire),
        "grammar_build_s": round(build, 4),
        **{
            f"{k}_s": {"min": round(a, 4), "median": round(b, 4), "cpu_min": round(c, 4)}
            for k, (a, b, c) in figures.items()
        },
        "parse_targets_per_s": round(n_targets / figures["parse"][0]),
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    print(f"score: {n_targets} targets, {len(score.parts)} parts, {len(text) / 1e6:.2f} MB text")
    print(f"grammar build (once per process): {build * 1e3:.1f} ms")
    for name, (best, median, cpu) in figures.items():
        print(f"{name:9s} {best * 1e3:8.1f} ms  (median {median * 1e3:.1f}, cpu {cpu * 1e3:.1f})")
    print(f"parse + validate: {n_targets / figures['parse'][0]:,.0f} targets/s")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
