"""``reactive-gest batch``: whole lexicons to motion files (and videos), on every core or
on a Ray cluster, resumable, with a manifest (docs/batch.md)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from ..batch.jobs import RENDERS
from .render_cmd import _size


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "batch",
        help="perform (and render) every description of lexicons, in parallel",
        description="Every description of the SOURCES (QSL or SiGML files, or lexicon "
        "folders), or those named by --play, times every variation of the --vary grid: "
        "one job each, performed into DIR/<description>/<variation>.npz (and rendered with "
        "--render), with DIR/manifest.parquet and DIR/manifest.csv. A job whose inputs, "
        "variation and engine version are unchanged is skipped. Exit 1 if a job failed.",
    )
    parser.add_argument("sources", nargs="+", metavar="SOURCE")
    parser.add_argument("-o", "--output", required=True, type=Path, metavar="DIR")
    parser.add_argument(
        "--lexicon",
        action="append",
        default=[],
        metavar="DIR",
        help="a folder the sources' descriptions may name (repeatable)",
    )
    parser.add_argument(
        "--play",
        action="append",
        default=[],
        metavar="ID",
        help="perform this description only (repeatable)",
    )
    parser.add_argument(
        "--vary",
        nargs="+",
        default=[],
        metavar="KEY=V1,V2",
        help="the grid: height=1.6,1.75 dominant=right,left camera=front,side",
    )
    parser.add_argument(
        "--render", choices=RENDERS, help="a video, contact sheet or glTF scene per job too"
    )
    parser.add_argument("--size", type=_size, default=(640, 480), metavar="WxH")
    parser.add_argument("--fps", type=float, default=25.0)
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ")
    parser.add_argument("--verify", action="store_true", help="check each motion (verify)")
    parser.add_argument(
        "--keypoints",
        action="store_true",
        help="every body point in the camera's image too (.keypoints.npz)",
    )
    parser.add_argument("--workers", type=int, metavar="N", help="local processes (every core)")
    parser.add_argument(
        "--ray",
        nargs="?",
        const="",
        metavar="ADDRESS",
        help="run the jobs as Ray tasks (no address: a local Ray instance)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..batch import executors, manifest
    from ..batch.jobs import Options, PlanError, parse_grid, plan
    from ..qsl.loading import load_files

    if args.workers is not None and not 1 <= args.workers <= 256:
        print("error: --workers must be 1 to 256", file=sys.stderr)
        return 2
    out: Path = args.output.resolve()
    folders = [str(Path(s).resolve()) for s in args.sources if Path(s).is_dir()]
    files = [str(Path(s).resolve()) for s in args.sources if not Path(s).is_dir()]
    bml_files = [f for f in files if f.endswith(".bml")]
    files = [f for f in files if not f.endswith(".bml")]
    blocks = _blocks(bml_files)
    if blocks is None:
        return 1
    lexicons = [str(Path(d).resolve()) if Path(d).is_dir() else d for d in args.lexicon]
    loaded = load_files(files, [*folders, *lexicons])
    for d in loaded.errors[:20]:
        print(loaded.render(d), file=sys.stderr)
    if loaded.errors:
        print(f"failed: {len(loaded.errors)} errors in the sources", file=sys.stderr)
        return 1
    options = Options(
        sources=tuple(files) + tuple(folders),
        lexicons=tuple([*folders, *lexicons]),
        out=str(out),
        render=args.render,
        size=args.size,
        fps=args.fps,
        verify=args.verify,
        rate=args.rate,
        keypoints=args.keypoints,
    )
    try:
        grid = parse_grid(args.vary)
        jobs = plan(loaded, options, [] if blocks and not files else args.play, grid, blocks)
    except PlanError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    keys = list(grid)
    earlier = manifest.finished(out)
    rows = {j.index: _skipped(j, earlier[j.hash]) for j in jobs if j.hash in earlier}
    todo = [j for j in jobs if j.index not in rows]
    executor: executors.Executor = (
        executors.RayExecutor(args.ray or None)
        if args.ray is not None
        else executors.LocalPool(args.workers)
    )
    failed = 0
    written = 0.0

    def save() -> None:
        try:
            manifest.write(out, rows.values(), keys)
        except OSError as exc:
            raise SystemExit(f"error: cannot write the manifest in {out}: {exc}") from None

    from tqdm import tqdm

    bar = tqdm(total=len(todo), unit="job", file=sys.stderr, disable=None)
    try:
        for row in executors.run(todo, executor):
            rows[row.job] = row
            failed += row.status == "failed"
            bar.set_postfix(failed=failed, skipped=len(jobs) - len(todo))
            bar.update(1)
            if time.monotonic() - written > 1.0:
                save()
                written = time.monotonic()
    except KeyboardInterrupt:
        print("interrupted: the manifest holds the jobs that finished", file=sys.stderr)
        return 130
    finally:
        bar.close()
        save()
    done = sum(r.status == "ok" for r in rows.values())
    print(
        f"{len(jobs)} jobs: {done} performed, {len(jobs) - len(todo)} skipped (unchanged), "
        f"{failed} failed; manifest {out / manifest.PARQUET}"
    )
    return 1 if failed else 0


def _blocks(paths: list[str]) -> list[tuple[str, str, str]] | None:
    """The BML files' (path, block id, text); None, said, when one cannot be read."""
    from ..bml.reader import read_bml

    out = []
    for path in paths:
        read = read_bml(path)
        if read.block is None:
            for w in read.warnings:
                print(f"{path}: error: {w.type}: {w.description}", file=sys.stderr)
            return None
        out.append((path, read.block.id, read.text))
    ids = [block_id for _, block_id, _ in out]
    twice = sorted({i for i in ids if ids.count(i) > 1})
    if twice:
        print(f"error: block id {twice[0]!r} is used by two BML files", file=sys.stderr)
        return None
    return out


def _skipped(job: Any, record: dict[str, str]) -> Any:
    from ..batch.perform import Row

    return Row(
        job=job.index,
        description=job.description,
        variation=job.variation,
        motion=record.get("motion", ""),
        video=record.get("video", ""),
        duration_s=float(record.get("duration_s") or 0),
        frames=int(record.get("frames") or 0),
        warnings=int(record.get("warnings") or 0),
        verify=record.get("verify", ""),
        wall_s=0.0,
        status="skipped",
        error="",
        hash=job.hash,
    )
