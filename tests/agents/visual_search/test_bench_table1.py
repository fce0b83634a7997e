"""The Table 1 benchmark's figures from sessions (benchmarks/bench_visual_search.py): the
recognition rate over all sessions with its Wilson interval, the saccades when recognised beside
Natale et al.'s (2007), false detections and searches that found nothing."""

import importlib.util
import json
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[3] / "benchmarks" / "bench_visual_search.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_visual_search", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_wilson_interval_worked_example(bench):
    lo, hi = bench.wilson(45, 50)  # 90 % of 50: the interval is not symmetric about 0.9
    assert round(lo, 3) == 0.786 and round(hi, 3) == 0.957
    assert bench.wilson(50, 50)[1] == pytest.approx(1.0) and bench.wilson(50, 50)[0] < 1.0


def test_seeds_argument(bench):
    assert bench.seeds_arg("0-4") == [0, 1, 2, 3, 4]
    assert bench.seeds_arg("100-101,7") == [100, 101, 7]


def _session(recognised: bool, detected: bool, saccades: int) -> dict:
    return {
        "target": "toy-car",
        "recognised": recognised,
        "detected": detected,
        "saccades": saccades,
        "background_similarity": 0.8,
        "parts_per_frame": 3.0,
    }


def test_per_toy_figures(bench, capsys):
    """Two seeds of two sessions: 3 of 4 recognised (2 and 4 saccades, and 3), one false detection."""
    by_seed = {
        0: [_session(True, True, 2), _session(False, True, 1)],
        1: [_session(True, True, 4), _session(True, True, 3)],
    }
    bench.per_toy(by_seed, "toy-car", "t")
    lines = {d["name"]: d["value"] for d in map(json.loads, capsys.readouterr().out.splitlines())}
    assert lines["t/toy-car/recognition"] == 0.75
    assert lines["t/toy-car/recognition_seed_range"] == [0.5, 1.0]
    lo, hi = lines["t/toy-car/recognition_wilson95"]
    assert lo < 0.75 < hi
    sacc = lines["t/toy-car/saccades_when_recognised"]
    assert sacc["mean"] == 3.0 and sacc["sd"] == pytest.approx(1.0)
    assert (sacc["paper_mean"], sacc["paper_sd"]) == (3.19, 2.17)
    assert lines["t/toy-car/false_detections"] == 1 and lines["t/toy-car/nothing_detected"] == 0
