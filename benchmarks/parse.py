"""How fast ``check`` reads QSL: lines per second on a generated 10,000-line lexicon.

Prints the figures and writes them as JSON (``--out``, default
benchmarks/results/parse.json). The whole ``check`` pipeline (fast reader, lark only
where it declines, semantic checks) and the same pipeline with lark alone are timed in
one run, interleaved, so their ratio holds on a busy machine; wall-clock and CPU times
are both given (the CPU time of this process is steadier when other processes run).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from reactive_gest.qsl.checks import check_lexicon
from reactive_gest.qsl.lexicon import Lexicon
from reactive_gest.qsl.loading import load_texts
from reactive_gest.qsl.parser import _lark, parse, parse_source_fast, parse_source_lark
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


class Timer:
    """Wall and CPU times of repeated runs of several functions, interleaved."""

    def __init__(self, fns: dict[str, Callable[[], object]]) -> None:
        self.fns = fns
        self.wall: dict[str, list[float]] = {k: [] for k in fns}
        self.cpu: dict[str, list[float]] = {k: [] for k in fns}

    def run(self, repeats: int) -> None:
        for _ in range(repeats):
            for name, fn in self.fns.items():
                wall, cpu = time.perf_counter(), time.process_time()
                fn()
                self.cpu[name].append(time.process_time() - cpu)
                self.wall[name].append(time.perf_counter() - wall)

    def figures(self, name: str) -> dict[str, float]:
        wall, cpu = self.wall[name], self.cpu[name]
        return {
            "min_s": round(min(wall), 4),
            "median_s": round(statistics.median(wall), 4),
            "cpu_min_s": round(min(cpu), 4),
        }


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
    assert parse_source_fast(text, "bench.qsl") is not None, "the fast reader declined"
    lexicon, _ = Lexicon.build([doc])
    sources = [SourceText("bench.qsl", text)]
    timer = Timer(
        {
            "check": lambda: load_texts(sources),
            "check_lark": lambda: load_texts(sources, parse=parse_source_lark),
            "parse_fast": lambda: parse_source_fast(text, "bench.qsl"),
            "parse_lark": lambda: parse_source_lark(text, "bench.qsl"),
            "checks": lambda: check_lexicon(lexicon),
        }
    )
    timer.run(args.repeats)
    loaded = load_texts(sources)
    assert loaded.ok, loaded.render(loaded.errors[0])
    figures = {name: timer.figures(name) for name in timer.fns}
    check, lark = figures["check"], figures["check_lark"]
    result = {
        "lines": lines,
        "descriptions": len(doc.descriptions),
        "grammar_build_s": round(build, 4),
        **figures,
        "check_lines_per_s": round(lines / check["min_s"]),
        "check_lines_per_s_median": round(lines / check["median_s"]),
        "check_lines_per_cpu_s": round(lines / check["cpu_min_s"]),
        "check_lark_lines_per_s": round(lines / lark["min_s"]),
        "speedup_over_lark": round(lark["min_s"] / check["min_s"], 2),
        "speedup_over_lark_cpu": round(lark["cpu_min_s"] / check["cpu_min_s"], 2),
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    print(f"lexicon: {lines} lines, {len(doc.descriptions)} descriptions")
    print(f"grammar build (once per process, only when lark is needed): {build * 1e3:.1f} ms")
    for name, fig in figures.items():
        print(
            f"{name:11} {fig['min_s'] * 1e3:8.1f} ms best, {fig['median_s'] * 1e3:8.1f} ms "
            f"median, {fig['cpu_min_s'] * 1e3:8.1f} ms CPU  ({lines / fig['min_s']:,.0f} lines/s)"
        )
    print(
        f"check: {result['check_lines_per_s']:,} lines/s (best of {args.repeats}; median "
        f"{result['check_lines_per_s_median']:,}; CPU {result['check_lines_per_cpu_s']:,}); "
        f"{result['speedup_over_lark']}x the lark-only check "
        f"({result['speedup_over_lark_cpu']}x in CPU time)"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
