"""The demonstrator's gaze lead, scripted against emergent, and what the imitator makes of each.

Runs a seriation scenario (default ``cup-seriation``) in the gaze condition with the
demonstrator's ``gaze_lead`` ``scripted`` (its cue leaves the hand ``gaze_lead_s`` before the hand
is due; an input) and ``emergent`` (the cue is the grasp site until the grasp has closed, then the
cup's goal; no time in it) over ``--seeds`` seeds (no recording). The leads are those of the run's
summary (``attention.demonstrator_gaze_lead.per_movement``: per reach and per transport, the
uninterrupted look at the movement's goal before the hand gets there, and the share of the
movement's ticks spent on its goal). Prints JSON lines
``{"name": "<lead>.<measure>", "value", "lo", "hi", "n", "unit"}``: both figures' mean, median and
10th / 90th percentiles per movement kind (over all movements of all seeds), the share of
movements with the gaze on the goal as the hand arrives, and per seed (95 % bootstrap intervals)
``recovered_equal``, ``imitation_nested`` and ``joint_share``. Land, Mennie & Rusted (1999) report
gaze reaching the next object about half a second before the hand acts on it, Johansson et al.
(2001) gaze leaving each landmark for the next as the hand completes its action there.

Usage: ``python benchmarks/bench_gaze_lead.py [--scenario NAME] [--seeds 10] [--workers 2]``
"""

from __future__ import annotations

import argparse
import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from gazesim.analysis import bootstrap_ci
from gazesim.runner import run_one
from gazesim.scenarios import apply_overrides, load_scenario, resolve

Movement = tuple[str, float | None, float | None]


def one(job: tuple[str, str, int]) -> tuple[str, list[Movement], dict[str, float]]:
    scenario, lead, seed = job
    base = apply_overrides(load_scenario(scenario), {"agents": {"demonstrator": {"gaze_lead": lead}}})
    with tempfile.TemporaryDirectory() as out:
        result = run_one(resolve(base, "gaze", seed), Path(out), record=False)
        summary = json.loads((result.path / "summary.json").read_text())
    imitation = summary["outcome"]["imitation"]
    joint = summary["attention"]["joint_attention"]["imitator"]
    per_movement = summary["attention"]["demonstrator_gaze_lead"]["per_movement"]
    movements = [(m["movement"], m["lead_s"], m["goal_share"]) for m in per_movement]
    return (
        lead,
        movements,
        {
            "recovered_equal": float(imitation["recovered_agreement"] == 1.0),
            "imitation_nested": float(bool(imitation["nested_in_order"])),
            "joint_share": float("nan") if joint is None else float(joint),
        },
    )


def emit(name: str, value: float, unit: str, **extra: float) -> None:
    print(json.dumps({"name": name, "value": round(float(value), 4), **extra, "unit": unit}), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="cup-seriation")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    jobs = [(args.scenario, lead, seed) for lead in ("scripted", "emergent") for seed in range(args.seeds)]
    moves: dict[str, list[Movement]] = {}
    runs: dict[str, list[dict[str, float]]] = {}
    with ProcessPoolExecutor(args.workers) as pool:
        for lead, movements, measures in pool.map(one, jobs):
            moves.setdefault(lead, []).extend(movements)
            runs.setdefault(lead, []).append(measures)
    for lead in ("scripted", "emergent"):
        for kind in ("reach", "transport"):
            n = len([1 for k, _, _ in moves[lead] if k == kind])
            for column, prefix in ((1, "lead"), (2, "goal_share")):  # unbroken look / time on the goal
                leads = np.array([m[column] for m in moves[lead] if m[0] == kind and m[column] is not None])
                if column == 1:
                    emit(f"{lead}.{kind}.on_goal_share", len(leads) / n if n else float("nan"), "share", n=n)
                if len(leads):
                    unit = "s" if column == 1 else "share of the movement's ticks"
                    emit(f"{lead}.{kind}.{prefix}_mean", leads.mean(), unit, n=len(leads))
                    emit(f"{lead}.{kind}.{prefix}_median", np.median(leads), unit, n=len(leads))
                    emit(f"{lead}.{kind}.{prefix}_p10", np.percentile(leads, 10), unit, n=len(leads))
                    emit(f"{lead}.{kind}.{prefix}_p90", np.percentile(leads, 90), unit, n=len(leads))
        for measure in ("recovered_equal", "imitation_nested", "joint_share"):
            values = np.array([r[measure] for r in runs[lead]])
            values = values[np.isfinite(values)]
            mean, lo, hi = bootstrap_ci(values, rng=0)
            emit(f"{lead}.{measure}", mean, "share (of seeds, or of demonstration ticks)", lo=lo, hi=hi, n=len(values))


if __name__ == "__main__":
    main()
