"""The sweep report: measures as functions of each swept parameter, and the attention-framework paper's (n.d.) claims at
every grid point.

A sweep folder (``gazesim sweep``) holds ``sweep.yaml``, ``index.parquet`` (one row per run:
its folder below ``runs/``, grid point, condition, seed, one column per swept path, status)
and the run folders. Here the complete runs' timelines are read as one dataset
(:mod:`~gazesim.agents.interaction.sweep_measures`), and:

* **curves** — each measure's mean over seeds with its 95 % percentile-bootstrap interval, at
  every grid point and condition, drawn against each numeric swept parameter (one line per
  setting of the others and per condition);
* **claims** — :func:`~gazesim.agents.interaction.claims.claims` over the runs of each grid point (all
  its conditions together), so a claim holds, fails or cannot be measured (its conditions are
  not in the sweep) point by point.

Randomness: grid point ``g`` (in the order of the sorted point ids) draws its surrogate
shifts from ``numpy.random.default_rng([seed, g])`` and its claims' resamples from
``default_rng([seed, g, 1])``; the curves' resamples come from ``default_rng([seed, 2**31])``.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import yaml

from gazesim.analysis.errors import AnalysisError
from gazesim.analysis.stats import summarise
from gazesim.analysis.tables import Table, fmt_ci, num, pct

from .claims import claims
from .sweep_measures import read_timeline_codes, sweep_run_measures

__all__ = ["CURVE_MEASURES", "SweepMeasures", "falls_to", "sweep_measures", "write_sweep_report"]

log = logging.getLogger(__name__)

CURVE_MEASURES: list[tuple[str, str, Callable[[float], str]]] = [
    ("recovered_agreement", "recovered agreement", num),
    ("joint_share", "joint attention (share of the demonstration)", pct),
    ("cup_entropy", "cup-dwell entropy (normalised)", num),
    ("every_cup", "every cup fixated (share of seeds)", pct),
    ("imitation_nested", "imitation nested in order (share of seeds)", pct),
    ("hand_share", "imitator's dwell on the hands", pct),
]
"""(column, name, format) of the measures drawn as curves."""

SHORT_CLAIMS = [
    "gaze imitates",
    "gaze recovers sequence",
    "gaze joint attention > chance",
    "JA: gaze > low-gain > no-gaze",
    "low-gain spreads evenly",
    "low-gain recovers ≤ ½",
    "no-gaze: hands > cups",
    "no-gaze recovers less",
    "scan visits every cup",
]


@dataclass(frozen=True)
class SweepMeasures:
    """What the sweep report shows, as tables.

    Attributes
    ----------
    per_run
        One row per complete run: its index row (point, condition, seed, swept columns) and the
        measures of :func:`~gazesim.agents.interaction.claims.run_measures`, plus ``every_cup``.
    curves
        :func:`~gazesim.analysis.stats.summarise` of the curve measures by point, swept
        parameters and condition.
    claims
        One row per grid point and claim: the point, swept parameters, ``claim`` (its
        sentence), ``short``, ``holds`` (True, False or None), ``figure``, ``n``.
    params
        The swept paths, condition excluded.
    labels
        A display name per swept path.
    """

    per_run: pd.DataFrame
    curves: pd.DataFrame
    claims: pd.DataFrame
    params: list[str]
    labels: dict[str, str]
    name: str
    n_planned: int


def _sweep_file(folder: Path) -> dict:
    path = folder / "sweep.yaml"
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise AnalysisError(f"{path}: cannot read the sweep file ({exc})") from exc
    if not isinstance(data, dict):
        raise AnalysisError(f"{path}: not a sweep file")
    return data


def _params(spec: dict) -> list[str]:
    paths = [p for p in (spec.get("grid") or {}) if p != "condition"]
    for point in spec.get("points") or []:
        paths += [p for p in point if p != "condition" and p not in paths]
    return paths


def _label(path: str, labels: dict) -> str:
    return labels.get(path) or ".".join(path.split(".")[-2:])


def sweep_measures(folder: Path | str, *, n_surrogates: int = 200, n_boot: int = 1000, seed: int = 0) -> SweepMeasures:
    """Read a sweep folder's complete runs and compute the report's measures (module notes).

    Raises
    ------
    AnalysisError
        No index, no complete run, or a run folder that cannot be read.
    """
    folder = Path(folder)
    spec = _sweep_file(folder)
    try:
        index = pq.read_table(folder / "index.parquet").to_pandas()
    except (OSError, ValueError) as exc:
        raise AnalysisError(f"{folder}: no readable index.parquet ({exc})") from exc
    params = [p for p in _params(spec) if p in index.columns]
    labels = {p: _label(p, spec.get("labels") or {}) for p in params}
    done = index[index["status"] == "ok"].sort_values("run", kind="stable").reset_index(drop=True)
    if done.empty:
        raise AnalysisError(f"{folder}: no complete run to report on")
    runs = [folder / "runs" / r for r in done["run"]]
    summaries = []
    for run in runs:
        try:
            summaries.append(json.loads((run / "summary.json").read_text(encoding="utf-8")))
        except (OSError, ValueError) as exc:
            raise AnalysisError(f"{run / 'summary.json'}: cannot read it ({exc})") from exc
    codes = read_timeline_codes([r / "timeline.parquet" for r in runs])
    points = sorted(done["point"].unique())
    group = done["point"].map({p: i for i, p in enumerate(points)}).to_numpy()
    per = sweep_run_measures(codes, summaries, groups=group, n_surrogates=n_surrogates, seed=seed)
    per["every_cup"] = (per["cups_fixated"] == per["n_cups"]).astype(float)
    keys = done[["run", "point", *params]].rename(columns={"run": "run_key"})
    per = pd.concat([keys.iloc[per["run"].to_numpy()].reset_index(drop=True), per.drop(columns="run")], axis=1)
    by = ["point", *params, "condition"]
    curves = summarise(
        per, [m for m, _, _ in CURVE_MEASURES], by=by, n_boot=n_boot, rng=np.random.default_rng([seed, 2**31])
    )
    rows = []
    for g, point in enumerate(points):
        part = per[per["point"] == point]
        values = {p: part[p].iloc[0] for p in params}
        gen = np.random.default_rng([seed, g, 1])
        for i, c in enumerate(claims(part, n_boot=n_boot, rng=gen)):
            rows.append(
                {
                    "point": point,
                    **values,
                    "claim": c.claim,
                    "short": SHORT_CLAIMS[i] if i < len(SHORT_CLAIMS) else c.claim[:30],
                    "condition": c.condition,
                    "holds": c.holds,
                    "figure": c.figure,
                    "n": c.n,
                }
            )
    return SweepMeasures(
        per_run=per,
        curves=curves,
        claims=pd.DataFrame(rows),
        params=params,
        labels=labels,
        name=str(spec.get("name", folder.name)),
        n_planned=len(index),
    )


def falls_to(
    curves: pd.DataFrame, param: str, measure: str, condition: str = "gaze", floor: str = "no-gaze"
) -> float | None:
    """The smallest setting of ``param`` at which ``condition``'s curve of ``measure`` has
    fallen to ``floor``'s: its 95 % interval reaches the floor's (``lo`` at most the floor's
    ``hi``) there and at every larger setting. None when it never does within the grid, or
    when either condition is missing. ``curves`` has :attr:`SweepMeasures.curves`' columns."""
    part = curves[curves["measure"] == measure]
    mine = part[part["condition"] == condition].set_index(param)
    base = part[part["condition"] == floor].set_index(param)
    xs = sorted(set(mine.index) & set(base.index))
    if not xs or not _numeric(xs):
        return None
    fallen = [float(mine.loc[x, "lo"]) <= float(base.loc[x, "hi"]) for x in xs]
    for k, x in enumerate(xs):
        if all(fallen[k:]):
            return float(x)
    return None


def _falls_text(sm: SweepMeasures, param: str) -> str | None:
    """Where the gaze condition falls to the no-gaze level along ``param`` (the sweep's only
    parameter), for recovered agreement and joint attention."""
    conditions = set(sm.curves["condition"])
    if len(sm.params) != 1 or not {"gaze", "no-gaze"} <= conditions:
        return None
    parts = []
    for measure, name in (("recovered_agreement", "recovered agreement"), ("joint_share", "joint attention")):
        x = falls_to(sm.curves, param, measure)
        parts.append(f"{name}: at {sm.labels[param]} {x:g}" if x is not None else f"{name}: not within the grid")
    return (
        "Where the gaze condition falls to the no-gaze level (its 95 % interval reaches no-gaze's "
        "there and at every larger setting) — " + "; ".join(parts) + "."
    )


def _numeric(values: Sequence) -> bool:
    return all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in values)


def _cell(value) -> str:
    return f"{value:g}" if _numeric([value]) else str(value)


def _sort_key(values: Sequence) -> tuple:
    """Numbers by value, then text: a grid's points in the order of their settings."""
    return tuple((0, float(v), "") if _numeric([v]) else (1, 0.0, str(v)) for v in values)


def _curve_figure(sm: SweepMeasures, param: str):
    from gazesim.analysis import figures as F

    others = [p for p in sm.params if p != param]
    cv = sm.curves
    measures = [(m, name) for m, name, _ in CURVE_MEASURES if (cv["measure"] == m).any()]
    fig = F.Figure(figsize=(4.2 * min(3, len(measures)), 3.3 * -(-len(measures) // 3)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(-(-len(measures) // 3), min(3, len(measures)))).ravel()
    for ax in axes[len(measures) :]:
        ax.set_visible(False)
    conditions = sorted(cv["condition"].unique())
    styles = ["-", "--", ":", "-."]
    combos = cv[others].drop_duplicates().sort_values(others).to_dict("records") if others else [{}]
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
    xs = sorted(cv[param].dropna().unique())
    log_x = _numeric(xs) and min(xs) > 0 and max(xs) / min(xs) >= 4
    for ax, (m, name) in zip(axes, measures):
        part = cv[cv["measure"] == m]
        for ci, cond in enumerate(conditions):
            for k, combo in enumerate(combos):
                sel = part[part["condition"] == cond]
                for p, v in combo.items():
                    sel = sel[sel[p] == v]
                sel = sel.sort_values(param)
                if sel.empty:
                    continue
                x = sel[param].to_numpy(float) if _numeric(xs) else np.array([xs.index(v) for v in sel[param]])
                label = ", ".join(
                    [
                        cond,
                        *(
                            f"{sm.labels[p]} {v:g}" if _numeric([v]) else f"{sm.labels[p]} {v}"
                            for p, v in combo.items()
                        ),
                    ]
                )
                colour = palette[(k if len(combos) > 1 else ci) % len(palette)]
                ax.plot(x, sel["mean"], styles[ci % len(styles)], color=colour, marker="o", ms=3, label=label)
                ax.fill_between(x, sel["lo"], sel["hi"], color=colour, alpha=0.12, lw=0)
        if log_x:
            ax.set_xscale("log", base=2)
            ax.set_xticks(xs, [f"{v:g}" for v in xs])
        elif not _numeric(xs):
            ax.set_xticks(range(len(xs)), [str(v) for v in xs])
        ax.set_xlabel(sm.labels[param])
        ax.set_ylim(-0.03, 1.03)  # every curve measure is a share or a normalised figure in [0, 1]
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
    if len(measures):
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=min(4, max(1, len(labels))), fontsize=7)
    return fig


def _claims_matrix(sm: SweepMeasures) -> Table:
    cl = sm.claims
    shorts = list(dict.fromkeys(cl["short"]))
    measurable = [s for s in shorts if cl.loc[cl["short"] == s, "holds"].notna().any()]
    rows, keys = [], []
    for _point, part in cl.groupby("point", sort=False):
        first = part.iloc[0]
        cells = [_cell(first[p]) for p in sm.params]
        holds = {r["short"]: r["holds"] for _, r in part.iterrows()}
        cells += ["—" if holds.get(s) is None else ("yes" if holds[s] else "no") for s in measurable]
        rows.append(cells)
        keys.append(_sort_key([first[p] for p in sm.params]))
    order = sorted(range(len(rows)), key=lambda i: keys[i])
    left_out = [s for s in shorts if s not in measurable]
    note = (
        "Each claim evaluated over the seeds of one grid point (all its conditions together); "
        'see docs/analysis.md ("Claims") for the sentences and their tests.'
    )
    if left_out:
        note += f" Not measurable in this sweep (its conditions are not swept): {', '.join(left_out)}."
    return Table(
        title="Claims of the attention-framework paper (n.d.) at every grid point",
        columns=[sm.labels[p] for p in sm.params] + measurable,
        rows=[rows[i] for i in order],
        note=note,
    )


def _claims_figure(sm: SweepMeasures):
    """Where each claim holds, on the plane of the first two numeric parameters."""
    from gazesim.analysis import figures as F

    numeric = [p for p in sm.params if _numeric(sm.claims[p].dropna().unique())]
    if len(numeric) != 2 or len(sm.params) != 2:
        return None
    px, py = numeric
    cl = sm.claims[sm.claims["holds"].notna()]
    shorts = list(dict.fromkeys(cl["short"]))
    if not shorts:
        return None
    xs, ys = sorted(cl[px].unique()), sorted(cl[py].unique())
    ncols = min(3, len(shorts))
    fig = F.Figure(figsize=(3.2 * ncols, 2.9 * -(-len(shorts) // ncols)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(-(-len(shorts) // ncols), ncols)).ravel()
    for ax in axes[len(shorts) :]:
        ax.set_visible(False)
    for ax, short in zip(axes, shorts):
        grid = np.full((len(ys), len(xs)), np.nan)
        for _, r in cl[cl["short"] == short].iterrows():
            grid[ys.index(r[py]), xs.index(r[px])] = float(bool(r["holds"]))
        ax.imshow(grid, origin="lower", cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
        ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs])
        ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
        ax.set_xlabel(sm.labels[px], fontsize=8)
        ax.set_ylabel(sm.labels[py], fontsize=8)
        ax.set_title(short, fontsize=9)
    return fig


def _curve_table(sm: SweepMeasures) -> Table:
    cv = sm.curves
    fmts = {m: f for m, _, f in CURVE_MEASURES}
    names = {m: n for m, n, _ in CURVE_MEASURES}
    measures = [m for m, _, _ in CURVE_MEASURES if (cv["measure"] == m).any()]
    rows, keys = [], []
    for _, part in cv.groupby(["point", "condition"], sort=False):
        first = part.iloc[0]
        cells = [_cell(first[p]) for p in sm.params] + [str(first["condition"])]
        keys.append(_sort_key([*(first[p] for p in sm.params), first["condition"]]))
        by_m = part.set_index("measure")
        cells.append(str(int(by_m["n"].max())))
        for m in measures:
            r = by_m.loc[m] if m in by_m.index else None
            cells.append("—" if r is None else fmt_ci(r["mean"], r["lo"], r["hi"], int(r["n"]), fmts[m]))
        rows.append(cells)
    rows = [rows[i] for i in sorted(range(len(rows)), key=lambda i: keys[i])]
    return Table(
        title="Measures at every grid point",
        columns=[sm.labels[p] for p in sm.params] + ["condition", "seeds"] + [names[m] for m in measures],
        rows=rows,
        details=len(rows) > 40,
        note="Mean over seeds [95 % percentile-bootstrap interval]; shares in %. Measured over the demonstration.",
    )


def write_sweep_report(
    folder: Path | str, out: Path | str | None = None, *, n_boot: int = 1000, n_surrogates: int = 200, seed: int = 0
) -> tuple[Path, Path]:
    """Write the sweep report (HTML and Markdown) for a sweep folder; default
    ``<folder>/report.html``."""
    from gazesim.analysis import figures as F
    from gazesim.analysis.report import ReportFigure, Section, Text, render_report

    folder = Path(folder)
    sm = sweep_measures(folder, n_surrogates=n_surrogates, n_boot=n_boot, seed=seed)
    sec = Section(scenario=sm.name, anchor="sweep", heading=f"Sweep: {sm.name}")
    n_ok = len(sm.per_run)
    sec.blocks.append(
        Text(
            f"{n_ok} of {sm.n_planned} planned runs complete, over "
            f"{sm.per_run['point'].nunique()} grid points; swept: "
            + (", ".join(sm.labels[p] for p in sm.params) or "nothing but the condition")
            + "."
        )
    )
    for param in sm.params:
        falls = _falls_text(sm, param)
        if falls is not None:
            sec.blocks.append(Text(falls))
        fig = _curve_figure(sm, param)
        sec.blocks.append(
            ReportFigure(
                title=f"Measures against {sm.labels[param]}",
                name=f"curves-{len(sec.blocks)}",
                png=F.to_png(fig),
                caption="Mean over seeds with its 95 % bootstrap band; "
                "line style: condition; colour: the other parameters' setting (or the condition, when none).",
            )
        )
    if not sm.params:
        sec.blocks.append(Text("No parameter is swept besides the condition: the table below has the measures."))
    sec.blocks.append(_claims_matrix(sm))
    fig = _claims_figure(sm)
    if fig is not None:
        sec.blocks.append(
            ReportFigure(
                title="Where each claim holds",
                name="claims-map",
                png=F.to_png(fig),
                caption="Green: holds at that grid point; red: does not.",
            )
        )
    sec.blocks.append(_curve_table(sm))
    target = Path(out) if out is not None else folder / "report.html"
    return render_report([sec], target, title=f"gazesim sweep report: {sm.name}", n_runs=n_ok, n_boot=n_boot)
