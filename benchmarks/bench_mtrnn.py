"""Speed of Jeong et al.'s (2010) block transport: MTRNN training and closed-loop generation.

Prints one JSON line per measure:

- ``mtrnn_training_sequences_per_s``: BPTT (forward, KL, backward, Adam step) on the basic
  stage's batch, 27 sequences of 87 steps, the paper's 116/70/30 network;
- ``mtrnn_epoch_ms_basic`` / ``_IV`` / ``_V``: one epoch of each stage (27 x 87, 6 x 87
  slow-only, 8 x 127 slow-only);
- ``mtrnn_network_steps_per_s``: one generation step of the network alone (encode 14 signals,
  eq. 2, decode);
- ``mtrnn_closed_loop_steps_per_s`` and ``..._ticks_per_s``: closed-loop generation of II[CC]
  in the simulator (physics, eye camera, saliency, Fuzzy ART, head servo, grip; one MTRNN step
  per 4 control ticks) by a trained model (``--model DIR``, else one trained at the tiny test
  settings first), and its real-time factor;
- ``demonstration_s``: one scripted teaching demonstration;
- ``full_training_estimate_s``: demonstrations + maps + the paper settings' epochs (5,000 of
  basic training, 10,000 of each slow-only stage), from the figures above (``--epochs`` and
  ``--additional-epochs`` to change).

Usage: ``python benchmarks/bench_mtrnn.py [--epochs N] [--additional-epochs N] [--repeats N] [--model DIR]``

``--evaluate`` instead trains (or loads, when ``--models DIR/seed-N`` already holds a model
trained with the same settings) one model set per ``--seeds`` and runs section III's tests on
each (:func:`~gazesim.agents.block_transport.evaluation.evaluate`: trained and untrained
positions as each model was trained, ``--intermediate`` basic trials at intermediate positions),
then writes ``--out`` (default ``benchmarks/results/block_transport_eval.json``, through a
temporary name and a rename, after every seed): the settings, the protocol, the machine, per
seed the table, learning errors, wall times, weight digests and every trial, and the mean and
range over seeds (``summary``)::

    python benchmarks/bench_mtrnn.py --evaluate --seeds 0 1 2 --models runs/bt-models

``--table FILE`` prints a saved evaluation's mean and range over seeds as Markdown.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from gazesim.agents.block_transport.codec import fit_codec
from gazesim.agents.block_transport.controller import TransportController
from gazesim.agents.block_transport.evaluation import (
    INTERMEDIATE_TRIALS,
    PAPER,
    evaluate,
    seeds_table_markdown,
    summarise_seeds,
)
from gazesim.agents.block_transport.experiment import ModelSet, load, weights_digest
from gazesim.agents.block_transport.experiment import train as train_transport
from gazesim.agents.block_transport.model import TrainedModel
from gazesim.agents.block_transport.network import MTRNN, MTRNNShape
from gazesim.agents.block_transport.settings import TransportSettings
from gazesim.agents.block_transport.teaching import demonstrate, learn_colour_categories
from gazesim.agents.block_transport.training import TeachingBatch, slow_parameters, train
from gazesim.agents.block_transport.workbench import Action, Trial, workbench_config
from gazesim.agents.controller import drive
from gazesim.storage import atomic_write, replace_folder, temp_sibling
from gazesim.world import World

SCHEMA = "gazesim/block-transport-evaluation/1"
DEFAULT_OUT = Path(__file__).parent / "results" / "block_transport_eval.json"
TRIAL_KEYS = ("trial", "action", "positions", "split", "success", "error_m")


def emit(name: str, value: float, unit: str, **extra: object) -> None:
    print(json.dumps({"name": name, "value": round(float(value), 4), "unit": unit, **extra}), flush=True)


def random_batch(rng: np.random.Generator, n: int, steps: int, programs: list[int]) -> TeachingBatch:
    codes = []
    for _ in range(n):
        parts = [rng.dirichlet(np.full(k, 0.3), size=steps) for k in (64, 36, 16)]
        codes.append(np.concatenate(parts, axis=1))
    return TeachingBatch.from_codes(codes, programs)


def epoch_seconds(net: MTRNN, batch: TeachingBatch, epochs: int, params=None) -> float:
    train(net, batch, epochs=2, parameters=params, log_every=0)  # warm-up
    t0 = time.perf_counter()
    train(net, batch, epochs=epochs, parameters=params, log_every=0)
    return (time.perf_counter() - t0) / epochs


def train_or_load(settings: TransportSettings, folder: Path) -> tuple[ModelSet, bool]:
    """The model set in ``folder`` if it was trained with ``settings``, else one trained now
    (into a temporary folder renamed when complete); and whether it was trained now."""
    try:
        models = load(folder)
        if models.report["settings"] == settings.model_dump(mode="json"):
            return models, False
    except FileNotFoundError:
        pass
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_sibling(folder)
    train_transport(settings, tmp)
    replace_folder(tmp, folder)
    return load(folder), True


def machine() -> dict:
    cpu = next(
        (line.split(":", 1)[1].strip() for line in _cpuinfo() if line.startswith("model name")),
        platform.processor(),
    )
    return {
        "python": platform.python_version(),
        "torch": torch.__version__,
        "numpy": np.__version__,
        "platform": platform.platform(),
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "torch_cpu_capability": torch.backends.cpu.get_cpu_capability(),
    }


def _cpuinfo() -> list[str]:
    try:
        return Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return []


def seed_entry(models: ModelSet, evaluation: dict, *, trained_now: bool, seconds: float) -> dict:
    report = models.report
    return {
        "table": evaluation["table"],
        "learning_error": evaluation["learning_error"]["ours"],
        "training_seconds": report.get("total_seconds"),
        "trained_in_this_run": trained_now,
        "evaluation_seconds": seconds,
        "weights_sha256": {s: weights_digest(m.network) for s, m in models.models.items()},
        "other_weights_bit_identical": {
            s: e["other_weights_bit_identical"] for s, e in report["stages"].items() if s != "basic"
        },
        "trials": [{k: t[k] for k in TRIAL_KEYS if k in t} for t in evaluation["trials"]],
    }


def run_evaluation(args: argparse.Namespace) -> dict:
    """Train or load and evaluate each seed; write the file after each; the document."""
    base = TransportSettings.paper() if args.settings == "paper" else TransportSettings.tiny()
    positions = tuple(args.positions) if args.positions else None
    doc: dict = {
        "schema": SCHEMA,
        "settings": {**base.model_dump(mode="json"), "seed": None},
        "settings_name": args.settings,
        "protocol": {
            "intermediate_trials_per_basic_action": args.intermediate,
            "intermediate_rng": "numpy default_rng(0), drawn in the order I, II, III",
            "success": "moved block's centre within 2 cm (3-D) of its goal at the end",
            "positions": positions,
        },
        "paper": PAPER,
        "machine": machine(),
        "seeds": {},
        "complete": False,
    }
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    for seed in args.seeds:
        settings = base.model_copy(update={"seed": seed})
        models, trained_now = train_or_load(settings, Path(args.models) / f"seed-{seed}")
        t0 = time.perf_counter()
        evaluation = evaluate(models, positions=positions, intermediate=args.intermediate)
        entry = seed_entry(models, evaluation, trained_now=trained_now, seconds=time.perf_counter() - t0)
        doc["seeds"][str(seed)] = entry
        doc["summary"] = summarise_seeds({k: v["table"] for k, v in doc["seeds"].items()})
        doc["complete"] = len(doc["seeds"]) == len(args.seeds)
        atomic_write(out, json.dumps(doc, indent=1) + "\n")
        emit("block_transport_evaluated_seed", seed, "seed", out=str(out), trained_now=trained_now)
    return doc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    paper = TransportSettings.paper()
    ap.add_argument("--epochs", type=int, default=paper.epochs, help="basic epochs for the estimate")
    ap.add_argument(
        "--additional-epochs",
        type=int,
        default=paper.additional_epochs,
        help="epochs of each slow-only stage for the estimate",
    )
    ap.add_argument("--repeats", type=int, default=20, help="epochs timed per stage")
    ap.add_argument("--model", default=None, help="a trained model folder (gazesim train block-transport)")
    ap.add_argument("--evaluate", action="store_true", help="train/load per seed and write the evaluation file")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="training seeds (--evaluate)")
    ap.add_argument("--models", default="runs/block-transport-seeds", help="model folders' parent (--evaluate)")
    ap.add_argument("--out", default=str(DEFAULT_OUT), help="the evaluation file (--evaluate)")
    ap.add_argument("--settings", choices=("paper", "tiny"), default="paper", help="training settings (--evaluate)")
    ap.add_argument("--positions", nargs="*", default=None, help="only these position strings (--evaluate)")
    ap.add_argument(
        "--intermediate", type=int, default=INTERMEDIATE_TRIALS, help="intermediate trials per basic action"
    )
    ap.add_argument("--table", default=None, help="print a saved evaluation's table over seeds as Markdown")
    args = ap.parse_args()
    if args.table is not None:
        print(seeds_table_markdown(json.loads(Path(args.table).read_text())["summary"]))
        return
    if args.evaluate:
        run_evaluation(args)
        return
    torch.set_num_threads(1)
    rng = np.random.default_rng(0)
    net = MTRNN(MTRNNShape(), 3, generator=torch.Generator().manual_seed(0))
    basic = random_batch(rng, 27, 87, [k % 3 for k in range(27)])
    t_basic = epoch_seconds(net, basic, args.repeats)
    emit("mtrnn_training_sequences_per_s", 27 / t_basic, "sequences/s", batch=27, steps=87)
    new = net.add_programs(1)
    t_iv = epoch_seconds(net, random_batch(rng, 6, 87, new * 6), args.repeats, slow_parameters(net, new))
    new = net.add_programs(1)
    t_v = epoch_seconds(net, random_batch(rng, 8, 127, new * 8), args.repeats, slow_parameters(net, new))
    for stage, t in (("basic", t_basic), ("IV", t_iv), ("V", t_v)):
        emit(f"mtrnn_epoch_ms_{stage}", 1000 * t, "ms")

    t0 = time.perf_counter()
    categories = learn_colour_categories([Trial(Action.II, ("C", "C")), Trial(Action.III, ("C", "C"))])
    t_categories = time.perf_counter() - t0
    trial = Trial(Action.II, ("C", "C"))
    t1 = time.perf_counter()
    sequence, _ = demonstrate(trial, categories)
    t_demo = time.perf_counter() - t1
    emit("demonstration_s", t_demo, "s", trial=trial.name, steps=len(sequence))
    t1 = time.perf_counter()
    codec = fit_codec([sequence], rng=np.random.default_rng(0), presentations=3_000_000)
    t_som = time.perf_counter() - t1
    model = TrainedModel(
        MTRNN(MTRNNShape(), 1, generator=torch.Generator().manual_seed(0)),
        codec,
        categories,
        {"II": 0},
        {"II": len(sequence)},
    )
    u = model.network.initial_state([0])
    t1 = time.perf_counter()
    with torch.no_grad():
        for k in range(len(sequence)):
            u = model.network.step(u, torch.as_tensor(codec.encode(sequence[k]), dtype=torch.float32)[None])
            codec.decode(model.network.outputs(u)[0].numpy())
    emit("mtrnn_network_steps_per_s", len(sequence) / (time.perf_counter() - t1), "steps/s")
    if args.model is not None:
        trained = load(args.model).model_for(Action.II)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            trained = train_transport(TransportSettings.tiny(), tmp).model_for(Action.II)
    with World(workbench_config(trial)) as world:
        controller = TransportController(trained, trial)
        t1 = time.perf_counter()
        records = drive(world, controller, np.random.default_rng(0), max_ticks=100_000)
        wall = time.perf_counter() - t1
        sim = world.time
    steps = len(controller.activity.predicted)
    emit("mtrnn_closed_loop_steps_per_s", steps / wall, "MTRNN steps/s", ticks=len(records))
    emit("mtrnn_closed_loop_ticks_per_s", len(records) / wall, "control ticks/s")
    emit("mtrnn_closed_loop_realtime_factor", sim / wall, "sim s / wall s", success=controller.results()["success"])
    demos = (27 + 6) * t_demo + 8 * t_demo * 127 / 87  # V's sequences are longer
    estimate = t_categories + demos + t_som + args.epochs * t_basic + args.additional_epochs * (t_iv + t_v)
    emit(
        "full_training_estimate_s",
        estimate,
        "s",
        basic_epochs=args.epochs,
        additional_epochs=args.additional_epochs,
        demonstrations=41,
    )


if __name__ == "__main__":
    main()
