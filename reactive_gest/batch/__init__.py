"""Batch runs: every description of lexicons, under a grid of variations, performed (and
rendered) on every core or on Ray, with a manifest (docs/batch.md).

    from reactive_gest.batch import LocalPool, Options, plan, run
    for row in run(plan(loaded, Options(...), [], {"height": ["1.6", "1.9"]}), LocalPool(2)):
        print(row.description, row.status, row.motion)
"""

from __future__ import annotations

from .executors import Executor, LocalPool, RayExecutor, run
from .jobs import Job, Options, PlanError, parse_grid, plan
from .perform import Row, perform_job

__all__ = [
    "Executor",
    "Job",
    "LocalPool",
    "Options",
    "PlanError",
    "RayExecutor",
    "Row",
    "parse_grid",
    "perform_job",
    "plan",
    "run",
]
