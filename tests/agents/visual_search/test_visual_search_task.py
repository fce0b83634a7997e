"""Natale et al.'s (2007; 2005) visual search as a task: a short life through ``gazesim run`` writes the
common timeline (toys, blocks, the hand, or none), the Table 1 analogue and the report table."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from pettingzoo.test import parallel_api_test

from gazesim import env as gazesim_env
from gazesim.analysis import write_report
from gazesim.runner import run_one
from gazesim.scenarios import ScenarioError, load_scenario, resolve
from gazesim.scenarios.loader import apply_overrides

SHORT = {"task": {"kind": "visual-search", "sessions_per_target": 1, "hand_samples": 12, "reach_samples": 20}}


def test_a_target_that_is_not_a_toy_is_refused():
    with pytest.raises(ScenarioError, match="task.targets: no toy 'toy-boat'"):
        apply_overrides(load_scenario("visual-search"), {"task": {"kind": "visual-search", "targets": ["toy-boat"]}})


def test_pettingzoo_parallel_api_in_the_first_seconds_of_its_life():
    parallel_api_test(gazesim_env.parallel_env("visual-search", **SHORT), num_cycles=120)


@pytest.mark.slow
def test_a_short_life_writes_the_table1_analogue(tmp_path):
    result = run_one(resolve(apply_overrides(load_scenario("visual-search"), SHORT), "balanced", 0), tmp_path)
    assert result.ok, result.headline
    summary = json.loads((result.path / "summary.json").read_text())
    table = summary["outcome"]["table1"]
    assert set(table) == {"toy-car", "toy-airplane"} and all(r["sessions"] == 1 for r in table.values())
    assert summary["outcome"]["development"]["hand_samples"] >= 12
    timeline = pd.read_parquet(result.path / "timeline.parquet")
    assert {"hand-learning", "reach-learning", "explore", "search"} <= set(timeline["phase"])
    assert {"toy-car", "toy-airplane"} <= set(timeline["target"])
    searching = timeline[timeline["phase"] == "search"]
    assert (
        searching["target"]
        .isin(["toy-car", "toy-airplane", "block-red", "block-blue", "block-green", "block-yellow", "none"])
        .all()
    )
    traces = pd.read_parquet(result.path / "search_traces.parquet")  # the per-fixation traces
    assert len(traces) >= 1 and set(traces["target"]) <= {"toy-car", "toy-airplane"}
    manifest = json.loads((result.path / "manifest.json").read_text())
    assert "search_traces.parquet" in json.dumps(manifest)  # listed, so a report can verify it
    _, md = write_report([result.path], tmp_path / "report.html")
    assert "Table 1 analogue" in md.read_text()
