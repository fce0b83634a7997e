"""Run one scenario condition and seed through the env with the scripted policies.

The runner is a user of :mod:`gazesim.env` like any other: it builds the env, plugs in one
policy per agent (from its task's ``scripted_policies``) and steps it to the end. What it
adds is the run folder (docs/architecture.md, "Timeline rows"): written, under the run's lock
(:func:`gazesim.storage.lock_run`), into a temporary folder unique to the process, closed by
``manifest.json`` (every file's size and sha256) and renamed into place only when complete. A
failure leaves ``error.json`` alone, except where a complete run is already in place: that one
is kept.
"""

from __future__ import annotations

import json
import shutil
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import pyarrow as pa
import pyarrow.parquet as pq

from gazesim.analysis.fixations import fixation_table
from gazesim.analysis.schema import FIXATION_SCHEMA, TIMELINE_SCHEMA, timeline_table
from gazesim.env import GazeSimEnv
from gazesim.outcome import summarise
from gazesim.scenarios import Scenario, to_yaml
from gazesim.scene_log import write_recording
from gazesim.storage import (
    FolderBusy,
    clean_temporaries,
    lock_run,
    replace_folder,
    temp_sibling,
    verify_manifest,
    write_manifest,
)

__all__ = [
    "ABSENT",
    "COMPLETE",
    "DAMAGED",
    "DIFFERENT",
    "FAILED",
    "FIXATION_SCHEMA",
    "RunExists",
    "RunRefused",
    "RunResult",
    "TIMELINE_SCHEMA",
    "UnsafeRunFolder",
    "record_failure",
    "run_folder",
    "run_folder_name",
    "run_one",
    "run_status",
    "simulate",
]

ABSENT, COMPLETE, DAMAGED, DIFFERENT, FAILED = "absent", "complete", "damaged", "different", "failed"
IfExists = Literal["replace", "refuse"]


class RunRefused(Exception):
    """A run that was not attempted, and whose folder was left untouched."""


class RunExists(RunRefused):
    """The run folder already holds that run from a different (or unverifiable) scenario."""


class UnsafeRunFolder(RunRefused, ValueError):
    """The run folder would resolve outside the output folder (a symbolic link, say)."""


@dataclass(frozen=True)
class RunResult:
    """What one run produced: its folder and its headline outcome (or its error).

    ``skipped``: the folder already held this very run, complete; nothing was written.
    """

    scenario: str
    condition: str
    seed: int
    path: Path
    ok: bool
    headline: str
    skipped: bool = False


def run_folder_name(scenario: Scenario) -> str:
    return f"{scenario.condition}-s{scenario.seed}"


def run_folder(scenario: Scenario, out_root: Path) -> Path:
    """``out_root/<scenario>/<condition>-s<seed>``, refused when it resolves outside ``out_root``.

    Raises
    ------
    UnsafeRunFolder
        The path (or a symbolic link on it) leads outside ``out_root``.
    """
    final = Path(out_root) / scenario.name / run_folder_name(scenario)
    root = Path(out_root).resolve()
    if root not in final.resolve().parents:
        raise UnsafeRunFolder(f"run folder {final} resolves outside the output folder {out_root}; refusing to write it")
    return final


def run_status(folder: Path, expected_yaml: str | None = None) -> tuple[str, str]:
    """What ``folder`` holds, and why: ``absent``, ``failed`` (``error.json``), ``complete``
    (its manifest verifies and, when ``expected_yaml`` is given, its ``scenario.yaml`` is that
    text), ``damaged`` (that scenario, but files missing, truncated or altered) or ``different``
    (another scenario, or no readable ``scenario.yaml``)."""
    folder = Path(folder)
    if not folder.exists():
        return ABSENT, "no run folder"
    if (folder / "error.json").is_file():
        return FAILED, "error.json"
    if expected_yaml is not None:
        try:
            same = (folder / "scenario.yaml").read_text(encoding="utf-8") == expected_yaml
        except (OSError, UnicodeDecodeError):
            same = False
        if not same:
            return DIFFERENT, "its scenario.yaml is not the one asked for"
    problem = verify_manifest(folder)
    return (COMPLETE, "") if problem is None else (DAMAGED, problem)


def _write_parquet(table: pa.Table, path: Path) -> None:
    pq.write_table(table, path, compression="zstd", write_statistics=False)


def _existing(scenario: Scenario, final: Path) -> RunResult:
    assert scenario.condition is not None and scenario.seed is not None
    try:
        headline = json.loads((final / "summary.json").read_text(encoding="utf-8")).get("headline", "")
    except (OSError, ValueError):
        headline = ""
    return RunResult(
        scenario.name,
        scenario.condition,
        scenario.seed,
        final,
        True,
        f"already complete: {headline}".rstrip(": "),
        skipped=True,
    )


def run_one(
    scenario: Scenario,
    out_root: Path,
    *,
    on_tick: Callable[[int, int], None] | None = None,
    record: bool = True,
    if_exists: IfExists = "replace",
) -> RunResult:
    """Run a resolved scenario and write its run folder under ``out_root/<scenario>/``.

    The folder is written under a temporary name unique to the process, holding the run's lock
    (a second writer of the same run gets :class:`~gazesim.storage.FolderBusy` at once), and
    renamed when complete; on failure it holds only ``error.json`` with the reason, unless a
    complete run is in place, which is kept. ``on_tick(tick, max_ticks)`` reports progress.

    Parameters
    ----------
    if_exists
        ``replace`` (the default): write the run whatever the folder holds. ``refuse``: a
        folder holding this very run, complete, is kept and the run skipped; one holding
        another scenario's run raises :class:`RunExists`; a failed or damaged copy of this
        run is rerun.

    Raises
    ------
    UnsafeRunFolder, RunExists, FolderBusy
        Nothing was written.
    """
    final = run_folder(scenario, out_root)
    with lock_run(final):
        if if_exists == "refuse":
            state, why = run_status(final, to_yaml(scenario))
            if state == COMPLETE:
                return _existing(scenario, final)
            if state == DIFFERENT:
                raise RunExists(
                    f"{final} already holds a run of another scenario ({why}): pass --overwrite to "
                    "replace it, or --out for another folder"
                )
        clean_temporaries(final)
        return _run_locked(scenario, final, on_tick, record)


def _run_locked(scenario: Scenario, final: Path, on_tick, record: bool) -> RunResult:
    assert scenario.condition is not None and scenario.seed is not None
    tmp = temp_sibling(final)
    env = None
    try:
        tmp.mkdir(parents=True)
        env = GazeSimEnv(scenario, capture_scene=record)
        summary = _write_run(env, scenario, tmp, on_tick, record)
        write_manifest(tmp)
    except KeyboardInterrupt:
        if env is not None:
            env.close()
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    except Exception as exc:  # a failed run says why instead of leaving files that look complete
        if env is not None:
            env.close()
        shutil.rmtree(tmp, ignore_errors=True)
        _record_locked(final, {"error": type(exc).__name__, "message": str(exc), "traceback": traceback.format_exc()})
        return RunResult(scenario.name, scenario.condition, scenario.seed, final, False, f"failed: {exc}")
    env.close()
    try:
        replace_folder(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return RunResult(scenario.name, scenario.condition, scenario.seed, final, True, summary["headline"])


def record_failure(final: Path, error: dict[str, Any]) -> bool:
    """Make ``final`` a failed run folder holding only ``error.json`` (atomically), taking the
    run's lock; a complete run in place is kept. Returns whether ``error.json`` was written
    (not when the run is complete, another process holds its lock, or it cannot be written:
    a full disk, say)."""
    final = Path(final)
    try:
        with lock_run(final):
            return _record_locked(final, error)
    except FolderBusy:
        return False


def _record_locked(final: Path, error: dict[str, Any]) -> bool:
    if run_status(final)[0] == COMPLETE:
        return False
    tmp = temp_sibling(final)
    try:
        tmp.mkdir(parents=True)
        (tmp / "error.json").write_text(json.dumps(error, indent=2), encoding="utf-8")
        replace_folder(tmp, final)
    except OSError:  # the failure stays in the outcome; the folder is left as it was
        shutil.rmtree(tmp, ignore_errors=True)
        return False
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return True


def simulate(env: GazeSimEnv, seed: int, on_tick: Callable[[int, int], None] | None = None):
    """Step ``env`` from ``reset(seed)`` to its end with its task's scripted policies.

    Returns the episode record and the policies' reports (by agent, for those that report).
    """
    policies = env.scripted_policies()
    observations, infos = env.reset(seed=seed)
    for name, policy in policies.items():
        policy.reset(env.policy_rng(name))
    while env.agents:
        actions = {a: policies[a].act(observations[a], infos[a]) for a in env.agents}
        observations, _rewards, _terms, _truncs, infos = env.step(actions)
        if on_tick is not None:
            on_tick(env.tick, env.max_cycles)
    reports = {name: p.report() for name, p in policies.items() if hasattr(p, "report")}
    return env.record(), reports


def _write_run(env: GazeSimEnv, scenario: Scenario, folder: Path, on_tick, record: bool) -> dict[str, Any]:
    assert scenario.seed is not None
    episode, reports = simulate(env, scenario.seed, on_tick)
    timeline = timeline_table(episode.rows)
    _write_parquet(timeline, folder / "timeline.parquet")
    _write_parquet(fixation_table(timeline), folder / "fixations.parquet")
    summary = summarise(episode, reports)
    (folder / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True), encoding="utf-8")
    (folder / "scenario.yaml").write_text(to_yaml(scenario), encoding="utf-8")
    env.task.write_run_files(folder, episode)  # the task's own files (e.g. visual search's traces)
    if record:
        write_recording(episode, folder / "recording.rrd")
    return summary
