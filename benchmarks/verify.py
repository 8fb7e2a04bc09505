"""`verify`: what checking costs beside performing, and what it finds.

Prints the figures and writes them as JSON (``--out``, default benchmarks/results/verify.json):
- per example description: compile and simulate time, then the checks' time on the motion
  (the figure the checks add beyond simulate);
- over every `--every`-th sign of the shipped NGT dictionary: signs performed as written,
  and per kind of check how many were measured and how many failed.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import time
from collections import Counter
from pathlib import Path

from reactive_gest.avatar import load_avatar
from reactive_gest.compiler.avatar_geometry import AvatarGeometry
from reactive_gest.compiler.compile import compile_description
from reactive_gest.compiler.sms_timing import SmsTiming
from reactive_gest.modules.assembly import simulate
from reactive_gest.qsl.loading import load_files
from reactive_gest.verify.performance import Performance, items_by_place
from reactive_gest.verify.run import checks_of, chosen, verify_files

ROOT = Path(__file__).resolve().parents[1]


def _timed_examples() -> list[dict[str, object]]:
    avatar = load_avatar()
    rows: list[dict[str, object]] = []
    for path in sorted((ROOT / "examples").glob("*.qsl")):
        loaded = load_files([str(path)], [])
        items = items_by_place(tuple(loaded.documents.values()))
        for desc in chosen(loaded, [str(path)], None):
            start = time.perf_counter()
            geometry, timing = AvatarGeometry(avatar), SmsTiming(avatar)
            compiled = compile_description(desc, loaded.lexicon, geometry, timing)
            assert compiled.score is not None
            motion = asyncio.run(simulate(compiled.score, avatar, 100.0))
            performed = time.perf_counter() - start
            start = time.perf_counter()
            checks = checks_of(Performance(motion, compiled.score, items), avatar, set())
            checked = time.perf_counter() - start
            rows.append(
                {
                    "description": desc.id,
                    "perform_s": round(performed, 3),
                    "checks_s": round(checked, 3),
                    "checks": len(checks),
                }
            )
    return rows


def _dictionary(every: int) -> dict[str, object]:
    signs = sorted((ROOT / "reactive_gest/dictionaries/ngt").glob("*.qsl"))[::every]
    start = time.perf_counter()
    results = verify_files([str(p) for p in signs]).results
    wall = time.perf_counter() - start
    measured: Counter[str] = Counter()
    failed: Counter[str] = Counter()
    for r in results:
        for c in r.checks:
            measured[c.what] += 1
            failed[c.what] += not c.ok
    return {
        "signs": len(results),
        "performed_as_written": sum(r.ok for r in results),
        "seconds_per_sign": round(wall / max(len(results), 1), 3),
        "checks": {k: {"measured": measured[k], "failed": failed[k]} for k in sorted(measured)},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/verify.json")
    parser.add_argument("--every", type=int, default=7, help="every n-th dictionary sign")
    args = parser.parse_args()
    examples = _timed_examples()
    for row in examples:
        print(
            f"{row['description']!s:<14} perform {row['perform_s']:.2f} s, "
            f"checks {row['checks_s']:.3f} s ({row['checks']} checks)"
        )
    dictionary = _dictionary(args.every)
    print(
        f"NGT, every {args.every}th sign: {dictionary['performed_as_written']} of "
        f"{dictionary['signs']} performed as written, {dictionary['seconds_per_sign']} s a sign"
    )
    for kind, n in dictionary["checks"].items():  # type: ignore[union-attr]
        print(f"  {kind:<12} {n['measured']:>5} measured, {n['failed']:>5} failed")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"examples": examples, "dictionary": dictionary}, indent=1))


if __name__ == "__main__":
    main()
