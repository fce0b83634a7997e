"""The interaction tasks' parts of the report (registered with
:mod:`gazesim.analysis.extensions`; imports the analysis only): how their phases read, the
claims of the attention-framework paper (n.d.) over the cup-seriation conditions, and the sweep report."""

from __future__ import annotations

from typing import Any

import numpy as np

from gazesim.analysis.extensions import register_section, register_sweep_report
from gazesim.analysis.load import RunSet
from gazesim.analysis.report import Text
from gazesim.analysis.tables import Table, pct

from .claims import claims_table
from .sweep_report import write_sweep_report

__all__ = ["CLAIM_CONDITIONS", "claims_applicable", "interaction_blocks", "seats_table"]

TASK_KINDS = ("seriation", "translation", "push-hit", "describe")
CLAIM_CONDITIONS = frozenset({"gaze", "low-gain", "no-gaze", "scan"})
"""The conditions of the attention-framework paper (n.d.), fig. 3 that the claims compare."""


def claims_applicable(rs: RunSet, scenario: str) -> bool:
    """True for seriation runs with at least one of the claims' conditions."""
    sm = rs.summaries[rs.summaries["scenario"] == scenario]
    tasks = {str(rs.runs[r].summary.get("task")) for r in sm["run_id"] if r in rs.runs}
    return tasks == {"seriation"} and bool(set(map(str, sm["condition"])) & CLAIM_CONDITIONS)


def interaction_blocks(
    rs: RunSet, scenario: str, *, n_boot: int, n_surrogates: int, rng: np.random.Generator
) -> list[Any]:
    """The phases' note, and the claims table where the conditions allow it."""
    blocks: list[Any] = [
        Text(
            "Phases are task steps: a step such as (1,2)→3 joins its reach, grasp, "
            "transport, place and release; the imitation is one phase. The "
            "timelines keep the full labels."
        )
    ]
    seats = seats_table(rs, scenario)
    if seats is not None:
        blocks.append(seats)
    if claims_applicable(rs, scenario):
        tl = rs.timeline[rs.timeline["scenario"] == scenario]
        summaries = {r: run.summary for r, run in rs.runs.items() if run.summary.get("scenario") == scenario}
        blocks.append(claims_table(tl, summaries, n_boot=n_boot, n_surrogates=n_surrogates, rng=rng))
    return blocks


def seats_table(rs: RunSet, scenario: str) -> Table | None:
    """Each imitator's own recovery, by condition and seat (mean over seeds), where a
    scenario has more than one imitator; None otherwise."""
    rows: dict[tuple[str, str], list[tuple[bool, float, float | None]]] = {}
    for run in rs.runs.values():
        summary = run.summary
        if summary.get("scenario") != scenario:
            continue
        for seat, found in (summary.get("outcome", {}).get("seats") or {}).items():
            rows.setdefault((str(summary.get("condition")), seat), []).append(
                (bool(found["reproduces"]), float(found["recovered_agreement"]), found["joint_attention"])
            )
    if len({seat for _, seat in rows}) < 2:
        return None
    out = []
    for (condition, seat), values in sorted(rows.items()):
        joint = [j for *_, j in values if j is not None]
        out.append(
            [
                condition,
                seat,
                "yes" if values[0][0] else "no",
                str(len(values)),
                f"{np.mean([a for _, a, _ in values]):.2f}",
                pct(float(np.mean(joint))) if joint else "—",
            ]
        )
    return Table(
        title="Each imitator, from its own seat",
        columns=["condition", "imitator", "reproduces", "runs", "recovered agreement", "joint attention, %"],
        rows=out,
        note="Every imitator segments what it sees from its seat and recovers a sequence; only the first "
        "reproduces it. Recovered agreement: 1 − normalised edit distance to the demonstrated sequence; "
        "means over the runs.",
    )


for _kind in TASK_KINDS:
    register_section(_kind, interaction_blocks)
register_sweep_report("seriation", write_sweep_report)
