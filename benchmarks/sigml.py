"""SiGML import over the vendored NGT dictionary (data/ngt-sigml): speed and coverage.

Prints the figures and writes them as JSON (``--out``, default benchmarks/results/sigml.json):
- signs read, imported (exact, approximated), refused, and how many the QSL checks accept;
- import speed in signs per second in this process (reading, mapping and formatting each
  sign to its canonical text; process start and writing files apart);
- the features lost in the most signs.
"""

from __future__ import annotations

import argparse
import json
import time
from collections import Counter
from pathlib import Path

from reactive_gest.qsl.loading import load_texts
from reactive_gest.qsl.sources import SourceText
from reactive_gest.sigml.importing import import_read, sigml_files
from reactive_gest.sigml.reader import read_sigml

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/sigml.json")
    args = parser.parse_args()
    files = sigml_files([ROOT / "data/ngt-sigml"])
    status: Counter[str] = Counter()
    features: Counter[str] = Counter()
    texts: list[SourceText] = []
    taken: dict[str, int] = {}
    start = time.perf_counter()
    for path in files:
        result = import_read(read_sigml(path), str(path), taken)
        for sign in result.signs:
            status[sign.imported.status] += 1
            features.update(sign.imported.features)
            if sign.qsl is not None:
                texts.append(SourceText(f"{sign.id}.qsl", sign.qsl))
    seconds = time.perf_counter() - start
    loaded = load_texts(texts)
    read = sum(status.values())
    figures = {
        "files": len(files),
        "read": read,
        "exact": status["exact"],
        "approximated": status["approximated"],
        "refused": status["refused"],
        "checked_ok": len(texts)
        if loaded.ok
        else len(texts) - len({d.span.source for d in loaded.errors}),
        "imported_share": round((status["exact"] + status["approximated"]) / read, 4),
        "signs_per_second": round(read / seconds, 1),
        "features": dict(features.most_common(15)),
    }
    print(json.dumps(figures, indent=2))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
