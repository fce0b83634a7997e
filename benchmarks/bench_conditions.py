"""The attention-framework paper's (n.d.) four conditions over many seeds: the core result with its intervals.

Runs ``cup-seriation`` (or ``--scenario``, e.g. ``cup-seriation-drawn``) for every condition
and seed (no recording), then measures each run
(:func:`gazesim.agents.interaction.claims.run_measures`) and evaluates the paper's claims
(:func:`gazesim.agents.interaction.claims.claims`; for ``cup-seriation``, whose four
conditions they are about). For a scenario that draws its demonstrated programs it also prints
the baselines' chance levels (:func:`gazesim.agents.interaction.chance.chance_levels`) as
``chance.<baseline>.<measure>``. Prints JSON lines: per condition and measure
``{"name": "<condition>.<measure>", "value": mean, "lo": .., "hi": .., "n": .., "unit": ..}``,
then one line per claim (``"name": "claim.<k>"``, ``"value"``: 1 holds, 0 does not), and the
claims as a Markdown table on stderr.

Usage: ``python benchmarks/bench_conditions.py [--scenario NAME] [--seeds 50] [--workers 2]
[--out DIR] [--physics-hz HZ] [--solver-iterations N] [--set PATH=VALUE ...]``
(about 4 s a run on one core; 200 runs).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import yaml

from gazesim.agents.interaction.chance import chance_levels
from gazesim.agents.interaction.claims import claims, run_measures
from gazesim.analysis import bootstrap_ci, load_runs
from gazesim.runner import run_one
from gazesim.scenarios import apply_overrides, load_scenario, resolve
from gazesim.sweep.paths import nested_overrides

CONDITIONS = ("gaze", "low-gain", "no-gaze", "scan")
MEASURES = {
    "imitation_nested": "share of seeds",
    "recovered_equal": "share of seeds",
    "recovered_agreement": "1 - normalised edit distance",
    "joint_share": "share of demonstration ticks",
    "joint_p95": "share (circular-shift p95)",
    "cup_entropy": "normalised entropy",
    "hand_share": "share of demonstration ticks",
    "max_cup_share": "share of demonstration ticks",
    "cups_fixated": "cups",
    "demo_nested": "share of seeds",
}


def _one(job: tuple[str, str, int, str, dict]) -> str:
    scenario, condition, seed, out, settings = job
    base = load_scenario(scenario)
    if settings:  # a trial: the same scenario with other settings (engine, perception, ...)
        base = apply_overrides(base, nested_overrides(settings, base.model_dump(mode="json")))
    result = run_one(resolve(base, condition, seed), Path(out), record=False)
    return f"{condition} s{seed}: {result.headline}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="cup-seriation", help="a built-in seriation scenario")
    parser.add_argument("--seeds", type=int, default=50)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--conditions", nargs="*", default=None, help="default: the scenario's own")
    parser.add_argument("--out", type=Path, default=None, help="keep the run folders here")
    parser.add_argument("--physics-hz", type=int, default=None, help="another physics rate (a trial)")
    parser.add_argument("--solver-iterations", type=int, default=None, help="other solver iterations (a trial)")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        help="a scenario setting by its dotted path, the value read as YAML "
        "(e.g. agents.imitator.perception=acuity); repeatable",
    )
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    conditions = args.conditions or scenario.condition_names()
    settings = {
        f"world.{k}": v
        for k, v in (("physics_hz", args.physics_hz), ("solver_iterations", args.solver_iterations))
        if v is not None
    }
    for item in args.set:
        path, sep, value = item.partition("=")
        if not sep or not path:
            parser.error(f"--set {item!r}: expected PATH=VALUE")
        settings[path] = yaml.safe_load(value)
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        jobs = [
            (args.scenario, c, s, str(out), settings)
            for c in conditions
            for s in range(args.first_seed, args.first_seed + args.seeds)
        ]
        with ProcessPoolExecutor(args.workers) as pool:
            for line in pool.map(_one, jobs):
                print(line, file=sys.stderr, flush=True)
        runs = load_runs([out / args.scenario])
        summaries = {r: run.summary for r, run in runs.runs.items()}
        measures = run_measures(runs.timeline, summaries)
    for condition, group in measures.groupby("condition"):
        for measure, unit in MEASURES.items():
            mean, lo, hi = bootstrap_ci(group[measure].to_numpy(float), rng=0)
            print(
                json.dumps(
                    {
                        "name": f"{condition}.{measure}",
                        "value": round(mean, 4),
                        "lo": round(lo, 4),
                        "hi": round(hi, 4),
                        "n": int(group[measure].notna().sum()),
                        "unit": unit,
                    }
                )
            )
    if getattr(scenario.task, "draw_program", False):
        n_steps = len(scenario.task.steps)
        for baseline, levels in chance_levels(n_steps).items():
            for measure, value in levels.items():
                unit = MEASURES[measure]
                print(json.dumps({"name": f"chance.{baseline}.{measure}", "value": round(value, 4), "unit": unit}))
    if args.scenario != "cup-seriation":  # the claims are about its four conditions
        return
    found = claims(measures, rng=0)
    for k, claim in enumerate(found, 1):
        print(
            json.dumps(
                {
                    "name": f"claim.{k}",
                    "value": None if claim.holds is None else int(claim.holds),
                    "unit": "holds",
                    "claim": claim.claim,
                    "measured": claim.figure,
                    "contrast": claim.contrast,
                }
            )
        )
    print(
        "| claim | condition | measured | n | contrast / baseline | holds |\n| --- | --- | --- | ---: | --- | --- |",
        file=sys.stderr,
    )
    for c in found:
        print(
            f"| {c.claim} | {c.condition} | {c.figure} | {c.n} | {c.contrast} | {'—' if c.holds is None else ('yes' if c.holds else 'no')} |",
            file=sys.stderr,
        )


if __name__ == "__main__":
    main()
