"""The realistic set-up (``cup-seriation-realistic``) in short real runs: an imitator under
acuity that reads the partner's gaze from its head recovers a drawn program it could not guess,
and a baseline that never watches still nests the cups it sees by their stable sizes. The
many-seed figures are in ``benchmarks/bench_conditions.py --scenario cup-seriation-realistic``."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import pytest

from gazesim.runner import run_one
from gazesim.scenarios import load_scenario, resolve


def _outcome(condition: str, seed: int) -> dict:
    with tempfile.TemporaryDirectory() as out:
        result = run_one(resolve(load_scenario("cup-seriation-realistic"), condition, seed), Path(out), record=False)
        return json.loads((result.path / "summary.json").read_text())["outcome"]


@pytest.mark.slow
@pytest.mark.parametrize("seed", [100, 104])  # validation seeds (two drawn orders, neither the size prior's)
def test_the_gaze_condition_recovers_a_drawn_program_from_what_it_sees(seed):
    outcome = _outcome("gaze", seed)
    demonstrated = [list(a) for a in outcome["demonstration"]["actions"]]
    assert demonstrated != [["cup1", "cup2"], ["cup2", "cup3"], ["cup3", "cup4"], ["cup4", "cup5"]]
    imitation = outcome["imitation"]
    assert imitation["recovered_sequence"] == demonstrated
    assert imitation["nested_in_order"]


@pytest.mark.slow
def test_the_no_gaze_condition_does_not_recover_it():
    outcome = _outcome("no-gaze", 100)
    demonstrated = [list(a) for a in outcome["demonstration"]["actions"]]
    assert outcome["imitation"]["recovered_sequence"] != demonstrated


@pytest.mark.slow
def test_the_size_prior_baseline_under_acuity_nests_by_stable_sizes():
    imitation = _outcome("size-prior", 100)["imitation"]
    assert imitation["nested_in_order"]
    assert len(imitation["recovered_sequence"]) == 4
