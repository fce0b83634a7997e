"""Section III's tests as gazesim runs them: intermediate positions, trained/untrained labels from
the training report, the mean and range over seeds, deterministic training, and the saved
evaluation (``benchmarks/results/block_transport_eval.json``)."""

from __future__ import annotations

import argparse
import importlib.util
import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from mtrnn_helpers import one_torch_thread  # noqa: F401 (fixtures)

from gazesim.agents.block_transport.evaluation import SPLITS, seeds_table_markdown, summarise_seeds
from gazesim.agents.block_transport.experiment import ModelSet, train, weights_digest
from gazesim.agents.block_transport.settings import TransportSettings
from gazesim.agents.block_transport.task import BlockTransportSpec, BlockTransportTask
from gazesim.agents.block_transport.workbench import (
    BLUE,
    POSITION_Y,
    POSITIONS,
    RED,
    Action,
    Trial,
    all_trials,
    intermediate_trials,
    trained_trials,
    workbench_config,
)

ROOT = Path(__file__).resolve().parents[3]
SAVED = ROOT / "benchmarks" / "results" / "block_transport_eval.json"
BASIC = (Action.I, Action.II, Action.III)


@pytest.mark.parametrize("action", BASIC)
def test_intermediate_positions_lie_between_the_trained_ones(action: Action) -> None:
    trials = intermediate_trials(action, 200, np.random.default_rng(3))
    named = sorted(POSITION_Y.values())
    ys = np.array([t.positions[0] for t in trials], dtype=float)
    assert len(trials) == 200 and all(t.action is action for t in trials)
    assert np.all((ys > named[0]) & (ys < named[-1]))
    assert np.min(np.abs(ys[:, None] - np.array(named)[None]), axis=1).min() >= 0.005 - 1e-9
    assert (ys < 0).any() and (ys > 0).any()  # both gaps between the trained positions are drawn
    assert {t.positions[1] for t in trials} == set(POSITIONS)
    again = intermediate_trials(action, 200, np.random.default_rng(3))
    assert again == trials
    assert intermediate_trials(action, 200, np.random.default_rng(4)) != trials


def test_intermediate_positions_only_for_basic_actions_and_validated() -> None:
    with pytest.raises(ValueError, match="basic actions"):
        intermediate_trials(Action.IV, 3, np.random.default_rng(0))
    with pytest.raises(ValueError, match="positions"):
        Trial(Action.II, (0.05, "C"))  # outside the 8 cm range
    trial = Trial(Action.II, (0.0123, "L"))
    assert trial.name == "II[+1.2cm,L]"
    with pytest.raises(ValueError, match="no position string"):
        _ = trial.label


@pytest.mark.parametrize(("action", "moved"), [(Action.I, BLUE), (Action.II, BLUE), (Action.III, RED)])
def test_intermediate_trial_puts_the_moved_object_at_its_y(action: Action, moved: str) -> None:
    config = workbench_config(Trial(action, (-0.017, "R")))
    block = next(b for b in config.blocks if b.id == moved)
    assert block.position[1] == pytest.approx(-0.017)


def _models(stages: dict[str, list[str]], programs: dict[str, list[str]]) -> ModelSet:
    models = {s: SimpleNamespace(programs=dict.fromkeys(p, 0)) for s, p in programs.items()}
    report = {"stages": {s: {"trials": t, "learning_error": 0.0} for s, t in stages.items()}}
    return ModelSet(models, report)  # type: ignore[arg-type]  # stand-ins: only programs are read


def test_splits_come_from_what_the_model_was_trained_on() -> None:
    tiny = _models({"basic": ["II[CC]"]}, {"basic": ["II"]})
    splits = tiny.splits("II")
    assert [t.name for t in splits["trained"]] == ["II[CC]"]
    assert len(splits["untrained"]) == 8 and Trial(Action.II, ("C", "C")) not in splits["untrained"]
    with pytest.raises(KeyError, match="action I was not trained"):
        tiny.splits("I")
    paper = _models({"basic": [], "IV": [t.name for t in trained_trials(Action.IV)]}, {"basic": [], "IV": ["IV"]})
    assert paper.splits(Action.IV)["trained"] == trained_trials(Action.IV)
    assert {t.positions[0] for t in paper.splits(Action.IV)["untrained"]} == {"C"}


def test_the_task_labels_positions_from_the_training_report() -> None:
    tiny = _models({"basic": ["II[CC]"]}, {"basic": ["II"]})
    task = SimpleNamespace(spec=BlockTransportSpec(kind="block-transport"))
    trials = BlockTransportTask._trials(task, tiny)  # type: ignore[arg-type]  # only .spec is read
    assert [(t.name, s) for t, s in trials if s == "trained"] == [("II[CC]", "trained")]
    assert sum(s == "untrained" for _, s in trials) == 8
    assert {t.action for t, _ in trials} == {Action.II}


def test_summary_over_seeds_gives_mean_and_range() -> None:
    def table(v: int) -> dict:
        return {"V": {"untrained": {"success": v, "trials": 19, "rate": v / 19}, "paper": {"untrained": "15 of 19"}}}

    summary = summarise_seeds({"0": table(10), "1": table(19), "2": table(16)})
    cell = summary["V"]["untrained"]
    assert cell["success"] == {"mean": 15.0, "min": 10.0, "max": 19.0}
    assert cell["per_seed"] == {"0": 10, "1": 19, "2": 16} and cell["trials"] == [19, 19, 19]
    assert summary["V"]["paper"] == {"untrained": "15 of 19"}
    assert "| V | — | 15.0 of 19 (10–19) | — | untrained 15 of 19 |" in seeds_table_markdown(summary)
    with pytest.raises(ValueError, match="at least one seed"):
        summarise_seeds({})


def _quick(seed: int) -> TransportSettings:
    return TransportSettings.tiny().model_copy(update={"seed": seed, "epochs": 60, "som_presentations": 5000})


def test_training_is_deterministic_for_a_seed(tmp_path) -> None:
    a = train(_quick(0), tmp_path / "a").models["basic"]
    b = train(_quick(0), tmp_path / "b").models["basic"]
    c = train(_quick(1), tmp_path / "c").models["basic"]
    assert weights_digest(a.network) == weights_digest(b.network)
    assert np.array_equal(a.codec.maps["proprioception"].prototypes, b.codec.maps["proprioception"].prototypes)
    assert weights_digest(a.network) != weights_digest(c.network)


def _bench():
    spec = importlib.util.spec_from_file_location("bench_mtrnn", ROOT / "benchmarks" / "bench_mtrnn.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _check_schema(doc: dict) -> None:
    assert doc["schema"] == "gazesim/block-transport-evaluation/1"
    assert {"settings", "protocol", "paper", "machine", "seeds", "summary", "complete"} <= set(doc)
    for seed, entry in doc["seeds"].items():
        assert {"table", "learning_error", "training_seconds", "weights_sha256", "trials"} <= set(entry)
        for action, row in entry["table"].items():
            for split in SPLITS:
                if split not in row:
                    continue
                runs = [t for t in entry["trials"] if t["action"] == action and t["split"] == split]
                # every figure is recomputable from the trials it counts
                assert row[split]["trials"] == len(runs)
                assert row[split]["success"] == sum(t["success"] for t in runs)
                assert all(t["success"] == (t["error_m"] <= 0.02) for t in runs)
                assert doc["summary"][action][split]["per_seed"][seed] == row[split]["success"]


def test_bench_writes_the_evaluation_file(tmp_path) -> None:
    args = argparse.Namespace(
        settings="tiny",
        seeds=[0],
        positions=["CC"],
        intermediate=1,
        models=str(tmp_path / "m"),
        out=str(tmp_path / "e.json"),
    )
    bench = _bench()
    bench.run_evaluation(args)
    doc = json.loads((tmp_path / "e.json").read_text())
    _check_schema(doc)
    assert doc["complete"] and list(doc["seeds"]) == ["0"]
    assert doc["seeds"]["0"]["table"]["II"]["trained"]["trials"] == 1
    assert [t["split"] for t in doc["seeds"]["0"]["trials"]] == ["trained", "intermediate"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e.json", "m"]  # no temporary left
    models, trained_now = bench.train_or_load(TransportSettings.tiny(), tmp_path / "m" / "seed-0")
    assert not trained_now  # a model trained with the same settings is loaded, not retrained


@pytest.mark.skipif(not SAVED.is_file(), reason="no saved evaluation yet")
def test_saved_evaluation_covers_three_seeds_and_is_consistent() -> None:
    doc = json.loads(SAVED.read_text())
    _check_schema(doc)
    assert doc["complete"] and len(doc["seeds"]) >= 3
    assert doc["settings_name"] == "paper" and doc["settings"] == {
        **TransportSettings.paper().model_dump(mode="json"),
        "seed": None,
    }
    for entry in doc["seeds"].values():
        table = entry["table"]
        assert {a: table[a]["intermediate"]["trials"] for a in ("I", "II", "III")} == {"I": 20, "II": 20, "III": 20}
        assert table["IV"]["untrained"]["trials"] == 3 and table["V"]["untrained"]["trials"] == 19
        assert len(all_trials(Action.V)) == table["V"]["trained"]["trials"] + table["V"]["untrained"]["trials"]
