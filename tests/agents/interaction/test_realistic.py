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


SEEDS = [100, 104]  # validation seeds: two drawn orders, neither the size prior's


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
def test_gaze_recovers_a_drawn_program_from_what_it_sees_and_no_gaze_does_not(seed):
    gaze, no_gaze = _outcome("gaze", seed), _outcome("no-gaze", seed)
    demonstrated = [list(a) for a in gaze["demonstration"]["actions"]]
    assert demonstrated != [["cup1", "cup2"], ["cup2", "cup3"], ["cup3", "cup4"], ["cup4", "cup5"]]
    assert gaze["imitation"]["recovered_sequence"] == demonstrated
    assert gaze["imitation"]["nested_in_order"]
    # the contrast: the same demonstration watched without the gaze signal
    assert no_gaze["imitation"]["recovered_sequence"] != demonstrated
    assert no_gaze["imitation"]["recovered_agreement"] < gaze["imitation"]["recovered_agreement"]


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
def test_the_size_prior_baseline_under_acuity_nests_by_stable_sizes(seed):
    imitation = _outcome("size-prior", seed)["imitation"]
    assert imitation["nested_in_order"]
    assert len(imitation["recovered_sequence"]) == 4
