"""How fast QSL becomes a Score: the latency of a live command and lexicon throughput.

Times, in one run: check + compile of the paper's four-sign phrase (what every live
`perform` pays; goal under 5 ms), with the compiler's plans kept from earlier
compiles as in a running service, and the first time (every plan made); then check +
compile of every phrase of a generated 10,000-line lexicon. Prints the figures and
writes benchmarks/results/compile.json.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from parse import lexicon_text  # type: ignore[import-not-found]

from reactive_gest.avatar import load_avatar
from reactive_gest.compiler.avatar_geometry import AvatarGeometry
from reactive_gest.compiler.compile import Models, compile_description, compile_loaded
from reactive_gest.compiler.sms_timing import SmsTiming
from reactive_gest.qsl import ast
from reactive_gest.qsl.loading import load_texts
from reactive_gest.qsl.sources import SourceText

ROOT = Path(__file__).resolve().parents[1]


def timed(repeats: int, fn: Callable[[], object]) -> tuple[float, float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--lines", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/compile.json")
    args = parser.parse_args()

    avatar = load_avatar()
    geometry, timing = AvatarGeometry(avatar), SmsTiming(avatar)
    models = Models(geometry, timing)
    phrase = (ROOT / "examples" / "thanks.qsl").read_text()

    def live_command(kept: Models) -> None:
        loaded = load_texts([SourceText("thanks.qsl", phrase)])
        result = compile_loaded(loaded, ["thanks.qsl"], None, kept)
        assert result.score is not None

    live_command(models)  # grammar built, avatar loaded: a running service has paid these
    best, median = timed(args.repeats, lambda: live_command(models))
    # the first compile of a text: the plans (the hands kept out of the body) all made
    first_best, first_median = timed(
        max(args.repeats // 5, 3),
        lambda: live_command(Models(AvatarGeometry(avatar), SmsTiming(avatar))),
    )

    text = lexicon_text(args.lines)
    lines = text.count("\n")
    start = time.perf_counter()
    loaded = load_texts([SourceText("lexicon.qsl", text)])
    checked = time.perf_counter() - start
    phrases = [d for d in loaded.lexicon.documents[0].descriptions if isinstance(d, ast.Phrase)]
    start = time.perf_counter()
    parts = 0
    for p in phrases:
        score = compile_description(p, loaded.lexicon, geometry, timing, known=models.known).score
        parts += len(score.parts) if score else 0
    compiled = time.perf_counter() - start

    figures = {
        "machine": platform.platform(),
        "python": platform.python_version(),
        "phrase_check_compile_ms": {"best": best * 1e3, "median": median * 1e3},
        "phrase_first_compile_ms": {"best": first_best * 1e3, "median": first_median * 1e3},
        "lexicon_lines": lines,
        "lexicon_check_s": checked,
        "lexicon_phrases": len(phrases),
        "lexicon_compile_s": compiled,
        "lexicon_parts": parts,
        "lexicon_lines_per_s": lines / (checked + compiled),
    }
    print(f"four-sign phrase, check + compile: {median * 1e3:.2f} ms median, {best * 1e3:.2f} best")
    print(f"  the first time: {first_median * 1e3:.1f} ms median, {first_best * 1e3:.1f} best")
    print(
        f"{lines}-line lexicon: check {checked * 1e3:.0f} ms, compile {len(phrases)} phrases "
        f"({parts} parts) {compiled * 1e3:.0f} ms, {figures['lexicon_lines_per_s']:.0f} lines/s"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
