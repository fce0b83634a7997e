"""Two writers on one folder: the second is refused at once (exit 2, naming the folder and the
holder's pid), and no finished run is destroyed or silently replaced."""

from __future__ import annotations

import fcntl
import json
import os
import re
import shutil
import threading
import time

import pytest
from fault_helpers import gazesim, stamps, start, timelines, write_sweep

from gazesim.storage import FolderBusy, lock_folder, verify_manifest
from gazesim.sweep import read_index, run_sweep

BUSY = re.compile(r"error: (?P<folder>\S+) is being written by another gazesim process \(pid (?P<pid>\d+) on ")


def _seed0(reference) -> dict[str, bytes]:
    return {k: v for k, v in timelines(reference.folder).items() if k.endswith("-s0")}


@pytest.mark.parametrize("delay_s", [0.0, 0.8])
def test_two_sweeps_on_one_folder_one_is_refused(reference, tmp_path, delay_s):
    ref = write_sweep(tmp_path, seeds=1)  # the reference's seed-0 runs
    folder = tmp_path / "out"
    first = start("sweep", str(ref), "--out", str(folder), "-w", "2", "--no-report", cwd=tmp_path)
    time.sleep(delay_s)
    second = start("sweep", str(ref), "--out", str(folder), "-w", "2", "--resume", "--no-report", cwd=tmp_path)
    outcomes = [(p, *p.communicate(timeout=180)) for p in (first, second)]
    assert sorted(p.returncode for p, _, _ in outcomes) == [0, 2], [(p.returncode, e) for p, _, e in outcomes]
    ((winner, _, _),) = [o for o in outcomes if o[0].returncode == 0]
    ((_, _, refusal),) = [o for o in outcomes if o[0].returncode == 2]
    match = BUSY.search(refusal)
    assert match and match["folder"] == str(folder) and int(match["pid"]) == winner.pid, refusal
    assert len(refusal.strip().splitlines()) == 1 and "Traceback" not in refusal
    assert not list(folder.rglob("error.json"))
    assert set(read_index(folder)["status"]) == {"ok"}
    assert timelines(folder) == _seed0(reference)
    assert not list(folder.rglob(".*")), "a lock or temporary left behind"


def test_a_held_sweep_folder_is_refused_before_anything_is_written(reference, tmp_path):
    folder = tmp_path / "copy"
    shutil.copytree(reference.folder, folder)
    before = stamps(folder)
    for resume in (False, True):  # a fresh sweep and a resume alike
        with (
            lock_folder(folder),
            pytest.raises(
                FolderBusy,
                match=rf"{folder} is being written by another gazesim "
                rf"process \(pid {os.getpid()} on ",
            ),
        ):
            run_sweep(reference.folder / "sweep.yaml", folder, workers=1, resume=resume)
    assert stamps(folder) == before and not (folder / ".gazesim.lock").exists()


def test_two_runs_of_one_run_never_lose_the_finished_one(tmp_path, describe_file):
    out = tmp_path / "out"
    first = start("run", str(describe_file), "-o", str(out), "--no-report", cwd=tmp_path)
    time.sleep(0.4)
    second = start("run", str(describe_file), "-o", str(out), "--no-report", cwd=tmp_path)
    results = [(p.wait(timeout=180), p.communicate()[1]) for p in (first, second)]
    run = out / "describe" / "gaze-s0"
    assert verify_manifest(run) is None
    for code, err in results:  # each either wrote it, found it complete, or was refused by the lock
        assert code in (0, 2) and "Traceback" not in err, err
        assert code == 0 or f"{run} is being written by another gazesim process (pid" in err, err
    stamp = (run / "timeline.parquet").stat().st_ino
    third = gazesim("run", str(describe_file), "-o", str(out), "--no-report", cwd=tmp_path)
    assert third.returncode == 0 and "already holds this run, complete (the same scenario): skipped" in third.stdout
    assert (run / "timeline.parquet").stat().st_ino == stamp


def test_a_refusal_waits_for_the_new_holder_to_write_its_pid(tmp_path):
    """The holder takes the lock, then writes its pid: a writer refused in between still names it."""
    lock = lock_folder(tmp_path)
    fd = os.open(lock.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # held, its record not yet written
    writer = threading.Timer(0.1, lambda: os.pwrite(fd, json.dumps({"pid": 4242, "host": "h"}).encode(), 0))
    writer.start()
    try:
        with pytest.raises(FolderBusy, match="pid 4242 on h"):
            lock_folder(tmp_path).acquire()
    finally:
        writer.join()
        os.close(fd)
