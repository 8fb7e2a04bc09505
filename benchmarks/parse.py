"""How fast ``check`` reads QSL: lines per second on a generated 10,000-line lexicon.

Prints the figures and writes them as JSON (``--out``, default
benchmarks/results/parse.json). Parsing alone, checking alone and the whole ``check``
pipeline are timed in one run, so their ratios can be compared across machines.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

from reactive_gest.qsl.checks import check_lexicon
from reactive_gest.qsl.lexicon import Lexicon
from reactive_gest.qsl.loading import load_texts
from reactive_gest.qsl.parser import _lark, parse
from reactive_gest.qsl.sources import SourceText

SIGN = """\
begin gesture Sign {n}
  parbegin elementary-gesture Hand {n} right-arm
    begin seq-gestem Move {n}
      straight-line(point(right-up, medial), point(right-forward-up, distal))
      pointing(point(contact, chin))
    end seq-gestem
    begin seq-gestem
      configuration(fist, f-spread(index, middle), f-round(thumb))
    end seq-gestem
    begin seq-gestem
      orientation(up, forward, absolute)
    end seq-gestem
  parend elementary-gesture
end gesture

begin phrase Phrase {n}
  synchro1 at (50) % from "Sign {n}" "Sign {m}"
  Sign {n} left-arm
  Sign {m}
end phrase

"""


def lexicon_text(lines: int) -> str:
    chunks, count, n = [], 0, 0
    while count < lines:
        chunk = SIGN.format(n=n, m=max(0, n - 1) if n else 0)
        if n == 0:
            chunk = chunk.replace('  synchro1 at (50) % from "Sign 0" "Sign 0"\n', "")
            chunk = chunk.replace("  Sign 0\n", "")
        chunks.append(chunk)
        count += chunk.count("\n")
        n += 1
    return "".join(chunks)


def best_of(repeats: int, fn) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--lines", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/parse.json"))
    args = parser.parse_args()

    text = lexicon_text(args.lines)
    lines = text.count("\n")
    start = time.perf_counter()
    _lark()
    build = time.perf_counter() - start

    doc = parse(text, "bench.qsl")
    lexicon, _ = Lexicon.build([doc])
    parse_min, parse_med = best_of(args.repeats, lambda: parse(text, "bench.qsl"))
    checks_min, checks_med = best_of(args.repeats, lambda: check_lexicon(lexicon))
    check_min, check_med = best_of(
        args.repeats, lambda: load_texts([SourceText("bench.qsl", text)])
    )
    loaded = load_texts([SourceText("bench.qsl", text)])
    assert loaded.ok, loaded.render(loaded.errors[0])
    result = {
        "lines": lines,
        "descriptions": len(doc.descriptions),
        "grammar_build_s": round(build, 4),
        "parse_s": {"min": round(parse_min, 4), "median": round(parse_med, 4)},
        "checks_s": {"min": round(checks_min, 4), "median": round(checks_med, 4)},
        "check_s": {"min": round(check_min, 4), "median": round(check_med, 4)},
        "check_lines_per_s": round(lines / check_min),
        "check_lines_per_s_median": round(lines / check_med),
        "parse_share_of_check": round(parse_min / check_min, 3),
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    print(f"lexicon: {lines} lines, {len(doc.descriptions)} descriptions")
    print(f"grammar build (once per process): {build * 1e3:.1f} ms")
    print(f"parse:  {parse_min * 1e3:8.1f} ms  ({lines / parse_min:,.0f} lines/s)")
    print(f"checks: {checks_min * 1e3:8.1f} ms")
    print(
        f"check:  {check_min * 1e3:8.1f} ms  ({lines / check_min:,.0f} lines/s, best of "
        f"{args.repeats}; median {lines / check_med:,.0f})"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
