"""The batch's manifest: one row per job, as ``manifest.parquet`` (pyarrow) and
``manifest.csv`` beside it, rewritten whole (through temporary files) as jobs finish, so
that an interrupted batch leaves a consistent manifest of what finished."""

from __future__ import annotations

import csv
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from .perform import Row

PARQUET = "manifest.parquet"
CSV = "manifest.csv"
#: The columns before and after the varied keys.
HEAD = ("job", "description")
TAIL = (
    "motion",
    "video",
    "duration_s",
    "frames",
    "warnings",
    "verify",
    "wall_s",
    "status",
    "error",
    "hash",
)


def columns(keys: Sequence[str]) -> list[str]:
    return [*HEAD, *keys, *TAIL]


def records(rows: Iterable[Row], keys: Sequence[str]) -> list[dict[str, object]]:
    out = []
    for row in sorted(rows, key=lambda r: r.job):
        varied = dict(row.variation)
        record: dict[str, object] = {"job": row.job, "description": row.description}
        for key in keys:
            value = varied.get(key, "")
            record[key] = float(value) if key in ("height", "tempo") and value else value
        for name in TAIL:
            record[name] = getattr(row, name)
        out.append(record)
    return out


def write(folder: Path, rows: Iterable[Row], keys: Sequence[str]) -> None:
    """Both files, each replaced at once."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    found = records(rows, keys)
    names = columns(keys)
    types = {
        "job": pa.int64(),
        "height": pa.float64(),
        "tempo": pa.float64(),
        "duration_s": pa.float64(),
        "frames": pa.int64(),
        "warnings": pa.int64(),
        "wall_s": pa.float64(),
    }
    schema = pa.schema([(n, types.get(n, pa.string())) for n in names])
    table = pa.Table.from_pylist(found, schema=schema)
    tmp = folder / f".{PARQUET}.{os.getpid()}.tmp"
    pq.write_table(table, tmp)
    tmp.replace(folder / PARQUET)
    tmp = folder / f".{CSV}.{os.getpid()}.tmp"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=names)
        writer.writeheader()
        writer.writerows(found)
    tmp.replace(folder / CSV)


def finished(folder: Path) -> dict[str, dict[str, str]]:
    """The rows of an earlier run that finished well, by hash, whose files are still
    there (what a resumed batch skips)."""
    path = folder / CSV
    if not path.is_file():
        return {}
    out = {}
    try:
        with open(path, newline="", encoding="utf-8") as f:
            for record in csv.DictReader(f):
                if record.get("status") not in ("ok", "skipped"):
                    continue
                wanted = [record.get("motion", ""), record.get("video", "")]
                if all((folder / w).is_file() for w in wanted if w):
                    out[record.get("hash", "")] = record
    except (OSError, csv.Error, UnicodeDecodeError):
        return {}
    return out
