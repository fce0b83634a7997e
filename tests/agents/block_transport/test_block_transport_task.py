"""Jeong et al.'s (2010) block transport as a task: `gazesim train` then `gazesim run` with a tiny model
(one action, one position pair, labelled trained; the others untrained) write the success
table and the PCA figures; without a model the run says how to train, exit 2."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pandas as pd
import pytest


def gazesim(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "gazesim", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
        timeout=600,
    )


def test_without_a_model_the_run_says_how_to_train(tmp_path):
    done = gazesim("run", "block-transport", cwd=tmp_path)
    assert done.returncode == 2
    assert "run `gazesim train block-transport` first" in done.stderr and "Traceback" not in done.stderr


@pytest.mark.slow
def test_train_then_run_writes_the_success_table(tmp_path):
    trained = gazesim("train", "block-transport", "--settings", "tiny", cwd=tmp_path)
    assert trained.returncode == 0, trained.stderr
    assert (tmp_path / "models" / "block-transport" / "basic").is_dir()
    assert not list((tmp_path / "models").glob(".*tmp"))
    done = gazesim("run", "block-transport", "-o", "out", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    run = tmp_path / "out" / "block-transport" / "default-s0"
    summary = json.loads((run / "summary.json").read_text())
    row = summary["outcome"]["table"]["II"]
    # the tiny model was taught II at CC only: that one is trained, the other 8 untrained
    assert row["trained"]["n"] == 1 and row["untrained"]["n"] == 8
    assert set(summary["outcome"]["table"]) == {"II"}
    assert any(t["trial"] == "II[CC]" and t["success"] for t in summary["outcome"]["trials"])
    timeline = pd.read_parquet(run / "timeline.parquet")
    assert {"block-red", "block-blue"} & set(timeline["target"])
    md = (tmp_path / "out" / "block-transport" / "report.md").read_text()
    assert "success per action" in md and "PCA of the slow context units" in md
