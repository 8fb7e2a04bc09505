"""Where jobs run: a local pool of processes, or Ray tasks; the same job function in both
(`perform.perform_job`), so the same job gives the same files either way. Each yields the
rows as the jobs finish."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing import get_context
from typing import Any, Protocol

from .jobs import Job
from .perform import Row, failed_row, perform_job


class Executor(Protocol):
    def run(self, jobs: Sequence[Job]) -> Iterator[Row]: ...


class LocalPool:
    """``workers`` processes on this machine (default: every core). Jobs are handed out a
    few at a time, so that an interrupted batch has little left in flight."""

    def __init__(self, workers: int | None = None) -> None:
        self.workers = max(1, workers or os.cpu_count() or 1)

    def run(self, jobs: Sequence[Job]) -> Iterator[Row]:
        if self.workers == 1:
            for job in jobs:
                yield perform_job(job)
            return
        pending = list(jobs)[::-1]
        with ProcessPoolExecutor(self.workers, mp_context=get_context("spawn")) as pool:
            running: dict[Future[Row], Job] = {}
            try:
                while pending or running:
                    while pending and len(running) < 2 * self.workers:
                        job = pending.pop()
                        running[pool.submit(perform_job, job)] = job
                    done, _ = wait(running, return_when=FIRST_COMPLETED)
                    for future in done:
                        yield _result(future.result, running.pop(future))
            finally:
                for future in running:
                    future.cancel()


class RayExecutor:
    """Ray tasks on the cluster at ``address`` (None: a local Ray instance started for the
    batch). Each task writes its job's files where it runs: the output folder must be one
    that every node sees (a shared folder), or the driver's machine for a local instance."""

    def __init__(
        self, address: str | None = None, num_cpus: int | None = None, chunk: int = 4
    ) -> None:
        """``chunk`` jobs go in one task: Ray's cost per task is paid once for them."""
        self.address, self.num_cpus, self.chunk = address, num_cpus, max(1, chunk)

    def run(self, jobs: Sequence[Job]) -> Iterator[Row]:
        import ray

        started = not ray.is_initialized()
        if started:
            kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
            if self.address:
                ray.init(address=self.address, **kwargs)
            else:
                ray.init(num_cpus=self.num_cpus, **kwargs)
        task = ray.remote(perform_jobs)
        try:
            chunks = [list(jobs[i : i + self.chunk]) for i in range(0, len(jobs), self.chunk)]
            refs = {task.remote(chunk): chunk for chunk in chunks}
            running = list(refs)
            while running:
                done, running = ray.wait(running, num_returns=1)
                for ref in done:
                    yield from _results(_getter(ray, ref), refs[ref])
        finally:
            if started:
                ray.shutdown()


def perform_jobs(jobs: list[Job]) -> list[Row]:
    """Several jobs in one task, in order."""
    return [perform_job(job) for job in jobs]


def _getter(ray: Any, ref: Any) -> Callable[[], list[Row]]:
    def get() -> list[Row]:
        rows: list[Row] = ray.get(ref)
        return rows

    return get


def _results(get: Callable[[], list[Row]], jobs: list[Job]) -> list[Row]:
    """A chunk's rows; a worker that died under it makes each of its jobs a failed row."""
    try:
        return get()
    except Exception as exc:
        return [failed_row(job, f"the worker stopped: {type(exc).__name__}: {exc}") for job in jobs]


def _result(get: Callable[[], Row], job: Job) -> Row:
    """A job's row; a worker that died under it (killed, out of memory) makes it a failed
    row, and the batch goes on."""
    try:
        return get()
    except Exception as exc:
        return failed_row(job, f"the worker stopped: {type(exc).__name__}: {exc}")


def run(jobs: Sequence[Job], executor: Executor | None = None) -> Iterator[Row]:
    """Every job's row as it finishes (in a local pool unless told otherwise)."""
    yield from (executor or LocalPool()).run(jobs)
