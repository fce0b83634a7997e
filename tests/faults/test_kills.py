"""A sweep killed outright or stopped by SIGTERM at random points: no process outlives the
driver, the interrupted sweep says what is complete on disk, and the resumed sweep's timelines
are byte-identical to an uninterrupted one."""

from __future__ import annotations

import os
import random
import re
import signal
import time

import pytest
from fault_helpers import complete_runs, gazesim, session_pids, start, timelines, wait_for_runs, wait_gone, write_sweep

from gazesim.sweep import read_index, run_sweep


def _workers_up(sid: int, n: int, timeout: float = 60) -> None:
    """Wait for the driver, its forkserver and ``n`` workers (and the resource tracker)."""
    end = time.monotonic() + timeout
    while len(session_pids(sid)) < n + 2 and time.monotonic() < end:
        time.sleep(0.05)


def _seed0(reference) -> dict[str, bytes]:
    return {k: v for k, v in timelines(reference.folder).items() if k.endswith("-s0")}


@pytest.mark.parametrize("seed", [1, 2])
def test_kill_9_of_the_driver_leaves_no_process_and_resumes_byte_identical(reference, tmp_path, seed):
    ref = write_sweep(tmp_path, seeds=1)  # 4 runs: the reference's seed-0 runs
    folder = tmp_path / "out"
    driver = start("sweep", str(ref), "--out", str(folder), "-w", "2", "--no-report", cwd=tmp_path)
    try:
        _workers_up(driver.pid, 2)
        wait_for_runs(folder, random.Random(seed).randint(0, 2), driver)
        time.sleep(random.Random(seed).uniform(0, 0.8))  # a random point in a run
        assert len(session_pids(driver.pid)) >= 3, "the pool was not up"
        os.kill(driver.pid, signal.SIGKILL)  # the driver alone, not its group
        driver.communicate(timeout=30)
        survivors = wait_gone(driver.pid, timeout=15)
    finally:
        for pid in session_pids(driver.pid):
            os.kill(pid, signal.SIGKILL)
    assert not survivors, f"processes outlived their killed driver: {sorted(survivors)}"
    done = len(complete_runs(folder))
    result = run_sweep(ref, folder, workers=2, resume=True)
    assert result.complete and result.skipped == done and result.ran == 4 - done
    assert timelines(folder) == _seed0(reference)
    assert not list((folder / "runs").rglob(".*.tmp"))  # the killed run's temporary is gone


INTERRUPTED = re.compile(r"interrupted: (\d+) of 8 runs complete")


@pytest.mark.parametrize("seed", [3])
def test_sigterm_says_what_is_complete_on_disk_and_resumes_byte_identical(sweep_file, reference, tmp_path, seed):
    folder = tmp_path / "out"
    driver = start("sweep", str(sweep_file), "--out", str(folder), "-w", "2", "--no-report", cwd=tmp_path)
    wait_for_runs(folder, random.Random(seed).randint(1, 5), driver)
    time.sleep(random.Random(seed).uniform(0, 0.8))
    os.kill(driver.pid, signal.SIGTERM)  # the driver alone, as a scheduler would
    _, err = driver.communicate(timeout=60)
    assert driver.returncode == 130 and "Traceback" not in err, err
    said = INTERRUPTED.search(err)
    on_disk = len(complete_runs(folder))
    assert said and int(said[1]) == on_disk, err
    assert (read_index(folder)["status"] == "ok").sum() == on_disk
    assert not wait_gone(driver.pid, timeout=15)
    result = run_sweep(folder, workers=2, resume=True)
    assert result.complete and result.skipped == on_disk
    assert timelines(folder) == timelines(reference.folder)


def test_sigterm_before_the_folder_exists_then_resume_from_the_file(reference, tmp_path):
    ref = write_sweep(tmp_path, seeds=1)
    folder = tmp_path / "out"
    driver = start("sweep", str(ref), "--out", str(folder), "--no-report", cwd=tmp_path)
    time.sleep(0.6)
    os.kill(driver.pid, signal.SIGTERM)
    _, err = driver.communicate(timeout=60)
    # killed by the signal before the driver holds it; 130 once it does
    assert driver.returncode in (130, -signal.SIGTERM) and "Traceback" not in err, err
    if not folder.exists():  # nothing to resume from the folder: the message says to start again
        missing = gazesim("sweep", str(folder), "--resume", cwd=tmp_path)
        assert missing.returncode == 2 and "no such sweep folder" in missing.stderr, missing.stderr
    result = run_sweep(ref, folder, workers=2, resume=True)  # --resume from the file starts or continues it
    assert result.complete
    assert timelines(folder) == {k: v for k, v in timelines(reference.folder).items() if k.endswith("-s0")}


@pytest.mark.parametrize("delay_s", [0.3, 0.9, 1.5])
def test_sigterm_while_the_driver_starts_is_never_lost(tmp_path, delay_s):
    """A signal during the driver's imports is held, not raised inside them (where a library
    could swallow it and the sweep run on, or turn it into an ImportError), and stops the sweep
    once its folder is open."""
    ref = write_sweep(tmp_path, seeds=1)
    folder = tmp_path / "out"
    driver = start("sweep", str(ref), "--out", str(folder), "--no-report", cwd=tmp_path)
    time.sleep(delay_s)
    os.kill(driver.pid, signal.SIGTERM)
    _, err = driver.communicate(timeout=60)
    assert driver.returncode in (130, -signal.SIGTERM) and "Traceback" not in err, err
    if driver.returncode == 130:
        said = INTERRUPTED_SHORT.search(err)
        assert said and int(said[1]) == len(complete_runs(folder)) < 4, err
        assert f"gazesim sweep {folder} --resume" in err


INTERRUPTED_SHORT = re.compile(r"interrupted: (\d+) of 4 runs complete")
