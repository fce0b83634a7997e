"""Run a sweep into its folder, resumably.

The sweep folder holds ``sweep.yaml`` (the sweep, its scenario pointing at the copy beside it),
``scenario.yaml`` (the scenario as the sweep file named it, before any condition), ``runs/``
(one run folder per run, see :mod:`gazesim.sweep.plan`) and ``index.parquet``
(:mod:`gazesim.sweep.index`). Only the driver writes outside ``runs/<run>/``; each run writes
only its own folder. The driver holds the sweep folder's lock (``.gazesim.lock``) from before
its first check to its last write, so a second sweep on the folder is refused at once
(:class:`~gazesim.storage.FolderBusy`). ``resume`` skips the complete runs (their manifests
verified) and reruns failed, missing and damaged ones; without it a folder that already holds
a sweep is refused.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypedDict

import yaml

from gazesim.storage import LOCK_FILE, FolderLock, atomic_write, lock_folder
from gazesim.sweep.backends import make_backend
from gazesim.sweep.index import FAILED, OK, PENDING, RUNS_DIR, SweepIndex
from gazesim.sweep.plan import SweepPlan, plan_sweep
from gazesim.sweep.spec import SweepError, load_sweep
from gazesim.sweep.worker import RunOutcome, RunTask

__all__ = ["SweepInterrupted", "SweepProgress", "SweepResult", "prepare_sweep", "run_sweep"]

log = logging.getLogger(__name__)
INDEX_EVERY_S = 2.0


@dataclass(frozen=True)
class SweepProgress:
    """The state of a sweep after each finished run (for a progress bar)."""

    total: int
    done: int
    failed: int
    skipped: int
    elapsed_s: float
    last: RunOutcome | None = None
    incomplete: dict[str, str] = field(default_factory=dict)
    """Run folders in place that are rerun because they are not complete, with the reason."""


@dataclass(frozen=True)
class SweepResult:
    """A finished (or interrupted) sweep."""

    folder: Path
    plan: SweepPlan
    counts: dict[str, int]
    ran: int
    skipped: int
    elapsed_s: float
    backend: str
    workers: int

    @property
    def complete(self) -> bool:
        return self.counts.get(OK, 0) == len(self.plan.runs)


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep: the index is written; ``result`` says what is complete."""

    def __init__(self, result: SweepResult) -> None:
        super().__init__("sweep interrupted")
        self.result = result


def _locate(ref: str | Path, out: Path | None, resume: bool) -> tuple[SweepPlan, Path]:
    """The plan of the sweep ``ref`` names and its folder (not yet touched)."""
    given = Path(ref)
    if resume and out is None and not given.exists() and (given.suffix == "" and len(given.parts) > 1):
        raise SweepError(
            f"{ref}: no such sweep folder (a sweep stopped before it made its folder left nothing "
            "to resume: start it again from its sweep file)"
        )
    spec, scenario, label = load_sweep(ref)
    plan = plan_sweep(spec, scenario, label=label)
    if out is None and given.is_dir() and (given / "sweep.yaml").is_file():
        out = given  # a sweep folder resumes in place
    folder = Path(out) if out is not None else Path("runs") / spec.name
    if folder.exists() and not folder.is_dir():
        raise SweepError(f"{folder}: exists and is not a folder")
    return plan, folder


def _open(plan: SweepPlan, folder: Path, resume: bool) -> None:
    """Check the folder (its lock held) and write what the sweep asks for into it."""
    held = (folder / "sweep.yaml").exists() or (folder / RUNS_DIR).exists()
    if held and not resume:
        raise SweepError(f"{folder} already holds a sweep: pass --resume to continue it, or --out for a new folder")
    if not held and any(p.name != LOCK_FILE for p in folder.iterdir()):
        raise SweepError(f"{folder} holds other files and no sweep: give --out a new (or empty) folder")
    base = plan.scenario.model_dump(mode="json", exclude_unset=True)
    atomic_write(folder / "scenario.yaml", yaml.safe_dump(base, sort_keys=False, allow_unicode=True))
    saved = plan.spec.model_dump(mode="json", by_alias=True)
    saved["scenario"] = "scenario.yaml"
    atomic_write(folder / "sweep.yaml", yaml.safe_dump(saved, sort_keys=False, allow_unicode=True))
    (folder / RUNS_DIR).mkdir(exist_ok=True)


def _lock(folder: Path) -> FolderLock:
    folder.mkdir(parents=True, exist_ok=True)
    return lock_folder(folder)


def prepare_sweep(ref: str | Path, out: Path | None = None, *, resume: bool = False) -> tuple[SweepPlan, Path]:
    """Load, check and plan a sweep and make (or reopen) its folder, under its lock.

    Raises
    ------
    SweepError
        A bad sweep file, or a folder that already holds a sweep without ``resume``.
    FolderBusy
        Another process holds the folder.
    """
    plan, folder = _locate(ref, out, resume)
    with _lock(folder):
        _open(plan, folder, resume)
    return plan, folder


def run_sweep(
    ref: str | Path,
    out: Path | None = None,
    *,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    resume: bool = False,
    on_progress: Callable[[SweepProgress], None] | None = None,
    on_start: Callable[[SweepProgress], None] | None = None,
) -> SweepResult:
    """Run (or resume) a sweep; see the module notes.

    Parameters
    ----------
    ref
        A sweep file, a built-in sweep's name, or a sweep folder (its ``sweep.yaml``).
    out
        The sweep folder (default: ``ref`` itself when it is a sweep folder, else
        ``runs/<sweep name>``).
    backend, workers, address
        ``local`` or ``ray``; processes or Ray CPUs (default: the cores, or the cluster's
        CPUs); the Ray cluster's address (default: a local Ray for the sweep).
    resume
        Continue a sweep folder: complete runs are skipped, failed and missing ones run.
    on_start, on_progress
        Called once before the first run and after each run (in the driver).

    Raises
    ------
    SweepError
        A bad sweep (see :func:`prepare_sweep`).
    FolderBusy
        Another process holds the sweep folder: nothing was done.
    SweepInterrupted
        Ctrl-C or SIGTERM: the index is written first (from what is on disk); the runs in
        flight are lost, the rest kept.
    """
    plan, folder = _locate(ref, out, resume)
    with _lock(folder):
        _open(plan, folder, resume)
        executor = make_backend(backend, workers=workers, address=address)
        return _run_locked(plan, folder, executor, on_progress, on_start)


class _Counts(TypedDict):
    done: int
    failed: int
    written: float


def _run_locked(plan: SweepPlan, folder: Path, executor, on_progress, on_start) -> SweepResult:
    backend = executor.name
    index = SweepIndex(plan, folder)
    before = index.scan()
    todo = [r for r in plan.runs if index.rows[r.key]["status"] != OK]
    skipped = len(plan.runs) - len(todo)
    tasks = [
        RunTask(
            key=r.key, point=r.point, scenario=r.scenario, runs_root=str(folder / RUNS_DIR), record=plan.spec.record
        )
        for r in todo
    ]
    for r in todo:  # a failed run is rerun: until it finishes it counts as pending
        index.rows[r.key]["status"] = PENDING
    start = time.perf_counter()
    state: _Counts = {"done": 0, "failed": 0, "written": start}
    log.info(
        "sweep %s: %d runs, %d complete already, %d to run on %s",
        plan.spec.name,
        len(plan.runs),
        before[OK],
        len(todo),
        backend,
    )

    def progress(last: RunOutcome | None) -> SweepProgress:
        return SweepProgress(
            total=len(plan.runs),
            done=skipped + state["done"],
            failed=state["failed"],
            skipped=skipped,
            elapsed_s=time.perf_counter() - start,
            last=last,
            incomplete=dict(index.incomplete),
        )

    def done(outcome: RunOutcome) -> None:
        index.record(outcome)
        state["done"] += 1
        state["failed"] += 0 if outcome.ok else 1
        now = time.perf_counter()
        if now - state["written"] >= INDEX_EVERY_S:
            index.write()
            state["written"] = now
        if on_progress is not None:
            on_progress(progress(outcome))

    index.write()

    def result() -> SweepResult:
        return SweepResult(
            folder=folder,
            plan=plan,
            counts=index.counts(),
            ran=state["done"],
            skipped=skipped,
            elapsed_s=time.perf_counter() - start,
            backend=executor.name,
            workers=executor.workers,
        )

    try:
        if on_start is not None:  # inside: an interrupt it raises is reported as any other
            on_start(progress(None))
        executor.run(tasks, done)
    except KeyboardInterrupt:
        index.scan([t.key for t in tasks])  # what is on disk: a worker may have finished a run unreported
        index.write()
        raise SweepInterrupted(result()) from None
    index.write()
    out_result = result()
    log.info(
        "sweep %s: %d ok, %d failed, %d pending",
        plan.spec.name,
        out_result.counts[OK],
        out_result.counts[FAILED],
        out_result.counts[PENDING],
    )
    return out_result
