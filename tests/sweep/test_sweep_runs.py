"""Sweeps that really run: the same timelines on every backend and worker count, an index with
one row per run, failures recorded while the sweep goes on, and resuming after a kill."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from sweep_helpers import TINY, write_sweep
from sweep_workers import die_on_key

from gazesim.sweep import INDEX_FILE, LocalBackend, read_index, run_sweep
from gazesim.sweep.worker import RunTask


def _timelines(folder: Path) -> dict[str, bytes]:
    runs = folder / "runs"
    return {str(p.parent.relative_to(runs)): p.read_bytes() for p in sorted(runs.rglob("timeline.parquet"))}


def test_a_local_sweep_writes_every_run_and_an_index(local_sweep):
    folder = local_sweep.folder
    assert local_sweep.complete and local_sweep.ran == 8 and local_sweep.workers == 2
    index = read_index(folder)
    assert len(index) == 8 and set(index["status"]) == {"ok"}
    assert set(index["agents.imitator.attention.inhibition_half_life_s"]) == {0.25, 1.0}
    assert (index["duration_s"] > 0).all()
    for _, row in index.iterrows():  # each row names its own folder, which holds that run
        summary = json.loads((folder / "runs" / row["run"] / "summary.json").read_text())
        assert (summary["condition"], summary["seed"]) == (row["condition"], row["seed"])
        assert row["attention.joint_attention.imitator"] == summary["attention"]["joint_attention"]["imitator"]
    assert sorted(p.name for p in folder.iterdir()) == ["index.parquet", "runs", "scenario.yaml", "sweep.yaml"]
    assert len(_timelines(folder)) == 8


def test_one_worker_gives_the_same_timelines_as_two(local_sweep, tiny_file, tmp_path):
    again = run_sweep(tiny_file, tmp_path / "one", backend="local", workers=1)
    assert again.complete
    assert _timelines(again.folder) == _timelines(local_sweep.folder)


@pytest.mark.slow
def test_ray_gives_the_same_timelines_as_the_local_pool(local_sweep, tiny_file, tmp_path):
    pytest.importorskip("ray", reason="Ray is not installed (pip install 'gazesim[ray]')")
    on_ray = run_sweep(tiny_file, tmp_path / "ray", backend="ray", workers=2)
    assert on_ray.complete and on_ray.backend == "ray" and on_ray.workers == 2
    assert _timelines(on_ray.folder) == _timelines(local_sweep.folder)
    ray_index = read_index(on_ray.folder).drop(columns=["duration_s", "host"])
    local_index = read_index(local_sweep.folder).drop(columns=["duration_s", "host"])
    pd.testing.assert_frame_equal(ray_index, local_index)


def test_ray_missing_says_how_to_install_it(monkeypatch):
    import builtins

    from gazesim.sweep import RayMissing, make_backend

    real = builtins.__import__

    def no_ray(name, *args, **kwargs):
        if name == "ray" or name.startswith("ray."):
            raise ImportError("No module named 'ray'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ray)
    with pytest.raises(RayMissing, match=r"pip install 'gazesim\[ray\]'"):
        make_backend("ray")


def test_a_run_that_raises_is_recorded_and_the_sweep_goes_on(local_sweep, tmp_path):
    from gazesim.sweep import load_sweep, plan_sweep

    plan = plan_sweep(*load_sweep(local_sweep.folder)[:2])
    good = plan.runs[0]
    bad = RunTask(
        key="pbad/describe/gaze-s0",
        point="pbad",
        scenario={**good.scenario, "timing": {"settle_s": -1}},
        runs_root=str(tmp_path),
    )
    outcomes = []
    LocalBackend(1).run(
        [bad, RunTask(key=good.key, point=good.point, scenario=good.scenario, runs_root=str(tmp_path))], outcomes.append
    )
    first, second = outcomes
    assert not first.ok and "ScenarioError" in first.error
    error = json.loads((tmp_path / bad.key / "error.json").read_text())
    assert error["error"] == "ScenarioError" and "settle_s" in error["message"]
    assert second.ok and (tmp_path / good.key / "summary.json").is_file()


def test_a_killed_worker_loses_only_its_run(local_sweep, tmp_path):
    from gazesim.sweep import load_sweep, plan_sweep

    plan = plan_sweep(*load_sweep(local_sweep.folder)[:2])
    tasks = [
        RunTask(
            key=r.key.replace("gaze-s0", "die-s0") if i == 0 else r.key,
            point=r.point,
            scenario=r.scenario,
            runs_root=str(tmp_path),
        )
        for i, r in enumerate(plan.runs[:3])
    ]
    outcomes = {}
    LocalBackend(1, fn=die_on_key).run(tasks, lambda o: outcomes.__setitem__(o.key, o))
    assert set(outcomes) == {t.key for t in tasks}
    assert not outcomes[tasks[0].key].ok and "worker process died" in outcomes[tasks[0].key].error
    assert json.loads((tmp_path / tasks[0].key / "error.json").read_text())["error"] == "WorkerDied"
    assert all(outcomes[t.key].ok for t in tasks[1:])  # a new pool ran the rest


def _count_complete(folder: Path) -> int:
    """Runs renamed into place with their summary (a run still being written, under its
    temporary name, does not count)."""
    if not (folder / "runs").exists():
        return 0
    return sum(1 for p in (folder / "runs").rglob("summary.json") if ".tmp" not in str(p.relative_to(folder)))


def _interactive() -> None:
    """In the child before it starts: Ctrl-C's default action, as a terminal's foreground job
    has it (a process started with SIGINT ignored keeps ignoring it, and the test process may
    have inherited that)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(args, cwd):
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(Path(__file__).parents[2] / "src"), os.environ.get("PYTHONPATH", "")]),
    }
    return subprocess.Popen(
        [sys.executable, "-m", "gazesim", "sweep", *args],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=_interactive,
    )


def _wait_for(folder: Path, n: int, proc, timeout: float = 240) -> None:
    end = time.monotonic() + timeout
    while _count_complete(folder) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < end, "the sweep made no progress"
        time.sleep(0.1)


def _stamps(folder: Path) -> dict[str, tuple[int, int]]:
    """Inode and mtime of every file of the run folders (not the hidden locks and temporaries
    beside them, which a killed writer leaves behind)."""
    return {
        str(p.relative_to(folder)): (p.stat().st_ino, p.stat().st_mtime_ns)
        for p in (folder / "runs").rglob("*")
        if p.is_file() and not any(part.startswith(".") for part in p.relative_to(folder).parts)
    }


@pytest.mark.slow
@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGINT], ids=["killed", "ctrl-c"])
def test_an_interrupted_sweep_resumes_without_rerunning_finished_runs(tmp_path, how):
    ref = write_sweep(tmp_path, TINY)
    folder = tmp_path / "out"
    proc = _start([str(ref), "--out", str(folder), "--workers", "1", "--no-report"], tmp_path)
    try:
        _wait_for(folder, 2, proc)
        if how == signal.SIGKILL:
            os.killpg(proc.pid, signal.SIGKILL)  # the driver and its workers, at once
        else:
            os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C reaches the whole foreground group
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    if how == signal.SIGINT:
        assert proc.returncode == 130, (out, err)
        assert "--resume" in err and "interrupted" in err
        assert not list((folder / "runs").rglob(".*.tmp"))  # the run in flight cleaned up after itself
    finished = _stamps(folder)
    n_done = _count_complete(folder)
    assert 2 <= n_done < 8
    refused = _start([str(ref), "--out", str(folder)], tmp_path)
    _, err = refused.communicate(timeout=120)
    assert refused.returncode == 2 and "--resume" in err
    # resumed from the file, or from the folder alone (its sweep.yaml and scenario.yaml), in place
    if how == signal.SIGINT:
        result = run_sweep(folder, backend="local", workers=1, resume=True)
    else:
        result = run_sweep(ref, folder, backend="local", workers=1, resume=True)
    assert result.folder == folder
    assert result.complete and result.skipped == n_done and result.ran == 8 - n_done
    after = _stamps(folder)
    assert {k: after[k] for k in finished} == finished  # not one finished file was rewritten
    assert set(read_index(folder)["status"]) == {"ok"}
    assert (folder / INDEX_FILE).is_file()


HEAD = """
import sys
import ray
ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
print(ray.get_runtime_context().gcs_address, flush=True)
sys.stdin.readline()
ray.shutdown()
"""


@pytest.mark.slow
def test_ray_on_a_cluster_given_by_its_address(local_sweep, tiny_file, tmp_path):
    pytest.importorskip("ray", reason="Ray is not installed (pip install 'gazesim[ray]')")
    src = str(Path(__file__).parents[2] / "src")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([src, os.environ.get("PYTHONPATH", "")])}
    head = subprocess.Popen(
        [sys.executable, "-c", HEAD],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env=env,
    )
    try:
        address = head.stdout.readline().strip()
        assert address, "the Ray head did not start"
        result = run_sweep(tiny_file, tmp_path / "cluster", backend="ray", address=address)
        assert result.complete and result.workers == 2  # the cluster's CPUs
        assert _timelines(result.folder) == _timelines(local_sweep.folder)
    finally:
        head.communicate("stop\n", timeout=60)


def test_a_folder_of_other_files_is_not_taken_for_a_sweep(tiny_file, tmp_path):
    from gazesim.sweep import SweepError, prepare_sweep

    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    with pytest.raises(SweepError, match="holds other files and no sweep"):
        prepare_sweep(tiny_file, tmp_path / "busy")
    assert sorted(p.name for p in (tmp_path / "busy").iterdir()) == ["notes.txt"]


def test_every_file_of_a_sweep_folder_has_the_usual_mode(local_sweep):
    import stat

    umask = os.umask(0)
    os.umask(umask)
    files = [p for p in local_sweep.folder.rglob("*") if p.is_file()]
    assert any(p.name == INDEX_FILE for p in files)
    assert {p.name: stat.S_IMODE(p.stat().st_mode) for p in files} == {p.name: 0o666 & ~umask for p in files}
