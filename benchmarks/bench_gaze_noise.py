"""The gaze condition with the partner's gaze read from its head, against the noise of that reading.

Runs a seriation scenario (default ``cup-seriation``) in the gaze condition with the imitator's
``gaze_estimate: head`` at each ``--noise`` (degrees per axis; ``oracle`` for the paper's cue)
(and, with ``--filters``, each ``gaze_filter_s`` of the observer's running average of its
readings), and the no-gaze condition as the floor, over ``--seeds`` seeds (no recording). Prints
JSON lines per noise level (``<noise>.filter<s>`` with a filter) and measure —
``{"name": "gaze.<noise>.<measure>", "value": mean, "lo", "hi",
"n", "unit"}`` for ``recovered_equal``, ``recovered_agreement``, ``imitation_nested`` and
``joint_share`` (95 % bootstrap intervals) — and the same for ``no-gaze.oracle``.

Usage: ``python benchmarks/bench_gaze_noise.py [--scenario NAME] [--noise oracle 0 3 6 12]
[--filters 0 0.1 0.25] [--seeds 10] [--workers 2]``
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

UNITS = {
    "recovered_equal": "share of seeds",
    "recovered_agreement": "1 - normalised edit distance",
    "imitation_nested": "share of seeds",
    "joint_share": "share of demonstration ticks",
}


def one(job: tuple[str, str, str, float, int]) -> tuple[str, str, dict[str, float]]:
    scenario, condition, noise, filter_s, seed = job
    base = load_scenario(scenario)
    if noise != "oracle":
        head = {"gaze_estimate": "head", "gaze_noise_deg": float(noise), "gaze_filter_s": filter_s}
        base = apply_overrides(base, {"conditions": {condition: {"agents": {"imitator": head}}}})
    with tempfile.TemporaryDirectory() as out:
        result = run_one(resolve(base, condition, seed), Path(out), record=False)
        summary = json.loads((result.path / "summary.json").read_text())
    imitation = summary["outcome"]["imitation"]
    joint = summary["attention"]["joint_attention"]["imitator"]
    return (
        condition,
        noise if noise == "oracle" or filter_s == 0 else f"{noise}.filter{filter_s:g}",
        {
            "recovered_equal": float(imitation["recovered_agreement"] == 1.0),
            "recovered_agreement": float(imitation["recovered_agreement"]),
            "imitation_nested": float(bool(imitation["nested_in_order"])),
            "joint_share": float("nan") if joint is None else float(joint),
        },
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="cup-seriation")
    parser.add_argument("--noise", nargs="*", default=["oracle", "0", "3", "6", "12"])
    parser.add_argument(
        "--filters",
        nargs="*",
        type=float,
        default=[0.0],
        help="the head readings' gaze_filter_s values (s; 0: none) at each noise level",
    )
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    jobs = [
        (args.scenario, "gaze", noise, filter_s, seed)
        for noise in args.noise
        for filter_s in ([0.0] if noise == "oracle" else args.filters)
        for seed in range(args.seeds)
    ]
    jobs += [(args.scenario, "no-gaze", "oracle", 0.0, seed) for seed in range(args.seeds)]
    rows: dict[tuple[str, str], list[dict[str, float]]] = {}
    with ProcessPoolExecutor(args.workers) as pool:
        for condition, noise, measures in pool.map(one, jobs):
            rows.setdefault((condition, noise), []).append(measures)
    for (condition, noise), runs in rows.items():
        for measure, unit in UNITS.items():
            values = np.array([r[measure] for r in runs])
            values = values[np.isfinite(values)]
            mean, lo, hi = bootstrap_ci(values, rng=0)
            print(
                json.dumps(
                    {
                        "name": f"{condition}.{noise}.{measure}",
                        "value": round(mean, 4),
                        "lo": round(lo, 4),
                        "hi": round(hi, 4),
                        "n": int(len(values)),
                        "unit": unit,
                    }
                ),
                flush=True,
            )


if __name__ == "__main__":
    main()
