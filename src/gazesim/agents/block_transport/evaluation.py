"""Jeong et al. (2010), section III.B: closed-loop trials, the success table, the PCA of the context units.

:func:`run_trial` builds the trial's world and runs a :class:`~.controller.TransportController`
over it; :func:`evaluate` runs every trained action on its trained and untrained position
combinations (as the model's training report records them) and the basic actions at
intermediate positions drawn from a seeded generator, and puts the success rates beside the
paper's; :func:`context_pca` projects the
fast and slow units' activity on their principal components (figs. 6 (g, h) and 7).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from gazesim.agents.block_transport.controller import TransportController
from gazesim.agents.block_transport.experiment import ModelSet
from gazesim.agents.block_transport.model import TrainedModel
from gazesim.agents.block_transport.workbench import Action, Trial, intermediate_trials, workbench_config
from gazesim.agents.controller import drive
from gazesim.tasks import GazeSample
from gazesim.world import World

log = logging.getLogger(__name__)

PAPER = {
    "I": {"intermediate": "> 95%"},
    "II": {"intermediate": "> 95%"},
    "III": {"intermediate": "> 95%"},
    "IV": {"trained": "6 of 6", "untrained": "3 of 3"},
    "V": {"trained": "8 of 8", "untrained": "15 of 19"},
}
"""Jeong et al. (2010), section III.B's success figures. For I-III at the trained positions it
says only that the robot "could efficiently reproduce the whole learned basic actions"; its
"more than 95 percentage" is of the trials at intermediate positions."""
SPLITS = ("trained", "untrained", "intermediate")
INTERMEDIATE_TRIALS = 20
"""Intermediate-position trials per basic action (the paper: "several trials")."""
PAPER_LEARNING_ERROR = {"basic": 0.003631, "IV": 0.003689, "V": 0.003678}


@dataclass
class TrialRun:
    """One closed-loop trial: its outcome, the gaze record per tick, the activity per step."""

    results: dict
    records: list[GazeSample]
    activity: dict[str, np.ndarray]


def run_trial(model: TrainedModel, trial: Trial, *, seed: int = 0) -> TrialRun:
    """Generate ``trial`` in closed loop in a fresh world."""
    with World(workbench_config(trial)) as world:
        controller = TransportController(model, trial)
        records = drive(world, controller, np.random.default_rng(seed), max_ticks=100_000)
        results = controller.results()
    return TrialRun(results, records, controller.activity.arrays())


def _rate(runs: list[dict]) -> dict:
    n, ok = len(runs), sum(r["success"] for r in runs)
    return {"success": ok, "trials": n, "rate": ok / n if n else None}


def evaluate(
    models: ModelSet,
    *,
    positions: tuple[str, ...] | None = None,
    intermediate: int = INTERMEDIATE_TRIALS,
    rng: np.random.Generator | None = None,
) -> dict:
    """Run every trained action on its position combinations; the success table.

    Trained and untrained positions are those of the model's training report
    (:meth:`ModelSet.splits`); ``positions`` restricts both to these position strings. Each
    basic action is also run at ``intermediate`` positions (:func:`intermediate_trials`, drawn
    from ``rng``, default ``default_rng(0)``, in the order I, II, III).

    Returns a JSON-able dict: ``table`` (per action: each split's success beside the paper's),
    ``learning_error`` (per stage, beside the paper's), ``trials`` (every trial's results), and
    ``pca`` (:func:`context_pca` of the basic actions' runs at named positions).
    """
    rng = np.random.default_rng(0) if rng is None else rng
    table, trials, basic_runs = {}, [], {}
    for action in Action:
        try:
            chosen_by_split = models.splits(action)
        except KeyError:
            continue
        model = models.model_for(action)
        if positions is not None:
            chosen_by_split = {k: [t for t in v if t.label in positions] for k, v in chosen_by_split.items()}
        if action in (Action.I, Action.II, Action.III):
            chosen_by_split["intermediate"] = intermediate_trials(action, intermediate, rng)
        row = {}
        for split, chosen in chosen_by_split.items():
            runs = []
            for trial in chosen:
                run = run_trial(model, trial)
                log.info("%s (%s): error %.1f cm", trial.name, split, 100 * run.results["error_m"])
                runs.append({**run.results, "split": split})
                if action in (Action.I, Action.II, Action.III) and split != "intermediate":
                    basic_runs[trial.name] = run.activity
            trials += runs
            if chosen:
                row[split] = _rate(runs)
        row["paper"] = PAPER[action.value]
        table[action.value] = row
    errors = {s: e["learning_error"] for s, e in models.report["stages"].items()}
    return {
        "table": table,
        "trials": trials,
        "learning_error": {"ours": errors, "paper": PAPER_LEARNING_ERROR},
        "pca": context_pca(basic_runs) if basic_runs else {},
    }


def principal_components(data: np.ndarray, n: int = 4) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean, the first ``n`` principal axes (n, d) and their explained-variance ratios of
    ``data`` (N, d), by SVD."""
    x = np.asarray(data, dtype=float)
    if x.ndim != 2 or len(x) < 2:
        raise ValueError(f"data: expected an (N, d) array with N >= 2, got shape {x.shape}")
    mean = x.mean(axis=0)
    _, s, vt = np.linalg.svd(x - mean, full_matrices=False)
    var = s**2
    n = min(n, len(var))
    return mean, vt[:n], var[:n] / max(float(var.sum()), 1e-30)


def context_pca(activity: dict[str, dict[str, np.ndarray]], *, n: int = 4) -> dict:
    """PCA of the fast and of the slow units' activations over all given runs (Jeong et al. 2010
    figs. 6-7): each run's trajectory on the first ``n`` components.

    ``activity`` maps a trial name to :attr:`TrialRun.activity`. Returns, per group
    ("fast", "slow"), the explained-variance ratios and the projected trajectories by trial.
    """
    out = {}
    for group in ("fast", "slow"):
        stacked = np.concatenate([a[group] for a in activity.values()])
        mean, axes, ratio = principal_components(stacked, n)
        out[group] = {
            "explained": ratio.tolist(),
            "trajectories": {k: ((a[group] - mean) @ axes.T).tolist() for k, a in activity.items()},
        }
    return out


def success_table_markdown(evaluation: dict) -> str:
    """The success table of :func:`evaluate` as Markdown, ours beside Jeong et al.'s (2010)."""
    lines = [
        "| action | trained positions | untrained positions | intermediate positions | Jeong et al. (2010) |",
        "| --- | --- | --- | --- | --- |",
    ]
    for action, row in evaluation["table"].items():
        cells = []
        for split in SPLITS:
            r = row.get(split)
            cells.append("—" if r is None else f"{r['success']} of {r['trials']} ({100 * r['rate']:.0f}%)")
        paper = "; ".join(f"{k}: {v}" for k, v in row["paper"].items())
        lines.append(f"| {action} | {' | '.join(cells)} | {paper} |")
    errors = evaluation["learning_error"]
    lines.append("")
    lines.append("| stage | learning error (KL per unit per step) | Jeong et al. (2010) |")
    lines.append("| --- | --- | --- |")
    for stage, value in errors["ours"].items():
        lines.append(f"| {stage} | {value:.6f} | {errors['paper'].get(stage, float('nan')):.6f} |")
    return "\n".join(lines)


def _spread(values: list[float]) -> dict:
    return {"mean": float(np.mean(values)), "min": float(np.min(values)), "max": float(np.max(values))}


def summarise_seeds(evaluations: dict[str, dict]) -> dict:
    """Mean and range over training seeds of each cell of :func:`evaluate`'s table.

    ``evaluations`` maps a seed (as a string) to its :func:`evaluate` table. Returns, per
    action and split present at every seed: ``trials`` (per seed; it may differ when seeds
    were trained on other positions), ``success`` and ``rate`` as ``{"mean", "min", "max"}``,
    and ``per_seed`` success counts.

    Raises
    ------
    ValueError
        When ``evaluations`` is empty.
    """
    if not evaluations:
        raise ValueError("evaluations: expected at least one seed")
    tables = list(evaluations.values())
    out: dict[str, dict] = {}
    for action in tables[0]:
        if not all(action in t for t in tables):
            continue
        row: dict[str, dict] = {}
        for split in SPLITS:
            cells = [t[action].get(split) for t in tables]
            if any(c is None for c in cells):
                continue
            row[split] = {
                "trials": [c["trials"] for c in cells],
                "success": _spread([c["success"] for c in cells]),
                "rate": _spread([c["rate"] for c in cells]),
                "per_seed": dict(zip(evaluations, (c["success"] for c in cells), strict=True)),
            }
        row["paper"] = tables[0][action].get("paper", {})
        out[action] = row
    return out


def seeds_table_markdown(summary: dict) -> str:
    """:func:`summarise_seeds`'s table as Markdown: per cell the mean success over seeds and its
    range, beside Jeong et al.'s (2010) figures."""

    def cell(c: dict | None) -> str:
        if c is None:
            return "—"
        n = c["trials"][0] if len(set(c["trials"])) == 1 else "/".join(map(str, c["trials"]))
        s = c["success"]
        if s["min"] == s["max"]:
            return f"{s['min']:.0f} of {n}"
        return f"{s['mean']:.1f} of {n} ({s['min']:.0f}–{s['max']:.0f})"

    lines = [
        "| action | trained positions | untrained positions | intermediate positions | Jeong et al. (2010) |",
        "| --- | --- | --- | --- | --- |",
    ]
    for action, row in summary.items():
        paper = "; ".join(f"{k} {v}" for k, v in row.get("paper", {}).items())
        lines.append(f"| {action} | {' | '.join(cell(row.get(s)) for s in SPLITS)} | {paper} |")
    return "\n".join(lines)
