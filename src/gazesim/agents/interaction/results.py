"""What a demonstrator–imitator episode produced: its outcome, its summary, its recording scene.

The attention figures come from :mod:`gazesim.analysis` (joint attention, dwell shares) and
from the timeline alone (:func:`gaze_leads`); the outcome reads the world at the episode's end.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from gazesim.agents.interaction.program import arrangement, nested_in_order
from gazesim.agents.interaction.strategy import classify_strategy
from gazesim.analysis import edit_distance, joint_attention
from gazesim.spaces import Part

__all__ = ["demonstration_rows", "gaze_leads", "headline", "outcome", "sequence_agreement", "summarise"]


def sequence_agreement(recovered: list, demonstrated: list) -> float:
    """1 − normalised edit distance between two action sequences (1 = identical).

    Examples
    --------
    >>> sequence_agreement([("cup1", "cup2")], [("cup1", "cup2"), ("cup2", "cup3")])
    0.5
    """

    def keys(actions: list) -> list[str]:
        return ["\x1f".join(map(str, x)) for x in actions]  # one hashable symbol per action

    return 1.0 - edit_distance(keys(recovered), keys(demonstrated))


def demonstration_rows(timeline: pd.DataFrame) -> pd.DataFrame:
    """The rows of the demonstration part (its phases are the task steps' labels)."""
    phase = timeline["phase"].astype(str)
    return timeline[~(phase.isin(["settle", "done"]) | phase.str.startswith("imitation:"))]


def outcome(task: Any, world: Any) -> dict[str, Any]:
    """What the episode record keeps of the task: the outcome read from the world at the
    episode's end (``outcome``), each agent's gaze frame (``agents``) and the utterances."""
    demo_state = task.agents[task.demonstrator]
    demonstrated = [[a["acting"], a["target"]] for a in demo_state.actions]
    out: dict[str, Any] = {
        "demonstration": {**task.demonstration, "actions": demonstrated},
        "imitated": task.current_part is Part.IMITATION,
    }
    if task.reproducer is not None:
        state = task.agents[task.reproducer]
        out["imitation"] = {
            "actions": [{**a, "structure": list(a["structure"])} for a in state.actions],
            "n_actions": len(state.actions),
            "failed_grasps": state.failed_grasps,
            "strategy_shown": classify_strategy(state.actions),
            "final_arrangement": arrangement(world),
            "nested_in_order": nested_in_order(world, task.program.cups or None),
        }
    out["task"] = task_results(task, world)
    facing = {h.name: float(h.yaw_deg) for h in task.scenario.world.humanoids}
    return {
        "outcome": out,
        # the eye at rest and the body's facing: the frame of head-centred gaze angles
        "agents": {
            name: {"eye": [round(float(v), 6) for v in task.rest_eyes[name]], "yaw_deg": facing[name]}
            for name in task.agents
        },
        "utterances": [(round(t, 4), who, obj) for t, who, obj in task.utterances],
    }


def task_results(task: Any, world: Any) -> list[dict[str, Any]]:
    """Per step of a translation, push or hit task: where the object went in the
    demonstration and in the imitation (mirrored through x = 0, as the layout is)."""
    layouts = task.layouts
    end = {o: world.position(o) for o in task.objects}
    rows: list[dict[str, Any]] = []
    for step in task.scenario.task.steps:
        if step.action not in ("move", "push", "hit"):
            continue
        row: dict[str, Any] = {"action": step.action, "object": step.object}
        demo_end = layouts.get("demonstration_end", end)[step.object][:2]
        imitated = "imitation_start" in layouts
        if step.action == "move":
            goal = np.asarray(step.to, float)
            row["demonstration_error_m"] = round(float(np.hypot(*(demo_end - goal))), 4)
            if imitated:
                mirrored = goal * np.array([-1.0, 1.0])
                row["imitation_error_m"] = round(float(np.hypot(*(end[step.object][:2] - mirrored))), 4)
        else:
            direction = np.asarray(step.direction, float) / np.hypot(*step.direction)
            start = layouts["start"][step.object][:2]
            row["demonstration_displacement_m"] = round(float((demo_end - start) @ direction), 4)
            if imitated:
                shift = end[step.object][:2] - layouts["imitation_start"][step.object][:2]
                row["imitation_displacement_m"] = round(float(shift @ (direction * np.array([-1.0, 1.0]))), 4)
        rows.append(row)
    return rows


def _dwell_top(timeline: pd.DataFrame, agent: str, n: int = 3) -> dict[str, float]:
    targets = timeline.loc[timeline["agent"] == agent, "target"].to_numpy()
    if not len(targets):
        return {}
    ids, counts = np.unique(targets, return_counts=True)
    order = np.argsort(-counts, kind="stable")[:n]
    return {str(ids[i]): round(float(counts[i] / len(targets)), 4) for i in order}


def _joint_share(timeline: pd.DataFrame, demonstrator: str, imitator: str) -> float | None:
    """Share of demonstration ticks on which the imitator attends the demonstrator's target
    (:func:`gazesim.analysis.joint_attention` over the demonstration)."""
    rows = demonstration_rows(timeline)
    try:
        table = joint_attention(rows, agents=(demonstrator, imitator), by=())
    except ValueError:  # no shared tick
        return None
    return float(table["share"].iloc[0])


def summarise(task: Any, record: Any, reports: Mapping[str, Any]) -> dict[str, Any]:
    """``summary.json``'s task parts for an interaction episode."""
    scenario = task.scenario
    demonstrator, reproducer = scenario.demonstrator, (scenario.imitators or [None])[0]
    found = record.task["outcome"]
    out: dict[str, Any] = {k: v for k, v in found.items() if k != "imitation"}
    timeline = record.timeline_frame()
    if "imitation" in found:
        report = reports.get(reproducer, {}) or {}
        imitation = found["imitation"]
        demonstrated = found["demonstration"]["actions"]
        executed = [[a["acting"], a["target"]] for a in imitation["actions"]]
        recovered = report.get("recovered_sequence", [])
        out["imitation"] = {
            **report,
            **imitation,
            "recovered_agreement": round(sequence_agreement(recovered, demonstrated), 4),
            "executed_agreement": round(sequence_agreement(executed, demonstrated), 4),
        }
        out = {**{k: v for k, v in out.items() if k != "task"}, "imitation": out["imitation"], "task": out["task"]}
    attention: dict[str, Any] = {"dwell_top": {a: _dwell_top(timeline, a) for a in scenario.agents}}
    if task.kind == "seriation":
        leads = gaze_leads(timeline, demonstrator)
        values = [x["lead_s"] for x in leads if x["lead_s"] is not None]
        rule = scenario.agents[demonstrator]
        attention["demonstrator_gaze_lead"] = {
            # scripted: the lead is the scenario's gaze_lead_s, an input; emergent: no time is given
            "rule": rule.gaze_lead,
            "input_lead_s": rule.gaze_lead_s if rule.gaze_lead == "scripted" else None,
            "per_movement": leads,
            "mean_s": round(float(np.mean(values)), 4) if values else None,
            "on_goal_share": round(len(values) / len(leads), 4) if leads else None,
        }
    for imitator in scenario.imitators:
        attention.setdefault("joint_attention", {})[imitator] = _joint_share(timeline, demonstrator, imitator)
    if "imitation" in found:
        out["seats"] = _seats(scenario, reports, found["demonstration"]["actions"], attention["joint_attention"])
    said = {step.object: step.utterance for step in scenario.task.steps if step.action == "say" and step.utterance}
    return {
        "outcome": out,
        "attention": attention,
        "agents": record.task["agents"],
        "utterances": [
            {"t": t, "speaker": who, "object": obj, "text": said.get(obj, obj)}
            for t, who, obj in record.task["utterances"]
        ],
    }


def _seats(
    scenario: Any, reports: Mapping[str, Any], demonstrated: list, joint: Mapping[str, float | None]
) -> dict[str, dict[str, Any]]:
    """Every imitator's own recovery, from its own seat: what it recovered, its agreement with
    the demonstration, its joint attention, and whether it is the one that reproduced."""
    seats = {}
    for k, name in enumerate(scenario.imitators):
        recovered = (reports.get(name) or {}).get("recovered_sequence", [])
        shared = joint.get(name)
        seats[name] = {
            "reproduces": k == 0,
            "recovered_sequence": recovered,
            "recovered_agreement": round(sequence_agreement(recovered, demonstrated), 4),
            "joint_attention": None if shared is None else round(float(shared), 4),
        }
    return seats


def headline(summary: Mapping[str, Any]) -> str:
    """One line for the runner's table."""
    found = summary["outcome"]
    demo = found["demonstration"]
    seriation = summary["task"] == "seriation"
    parts = [f"demo {'done' if demo.get('completed') else 'incomplete'}"]
    if seriation and demo.get("nested_in_order") is not None:
        parts[-1] += f" (nested: {'yes' if demo['nested_in_order'] else 'no'})"
    imitation = found.get("imitation")
    if imitation and found.get("imitated"):
        if seriation:
            nested = imitation.get("nested_in_order")
            parts.append(f"imitation {imitation['strategy_shown']}, nested: {'yes' if nested else 'no'}")
        else:
            parts.append(f"imitation: {len(imitation.get('executed_goals', []))} action(s)")
    for row in found.get("task", []):
        if "imitation_error_m" in row:
            parts.append(f"{row['object']} placed within {100 * row['imitation_error_m']:.1f} cm")
        elif "imitation_displacement_m" in row:
            parts.append(f"{row['object']} {row['action']} {100 * row['imitation_displacement_m']:.1f} cm")
    for name, share in summary["attention"].get("joint_attention", {}).items():
        if share is not None:
            parts.append(f"joint attention {name} {share:.0%}")
    return "; ".join(parts)


def gaze_leads(timeline: pd.DataFrame, agent: str) -> list[dict[str, Any]]:
    """How long the agent's gaze reached each movement's goal before its hand did.

    Read from the timeline alone: within one task step (``"1→2: reach"``, ``"1→2: grasp"``,
    ``"1→2: transport"``, ``"1→2: place_into"`` …), the hand reaches the acting object when
    ``reach`` gives way to ``grasp`` and the target when ``transport`` gives way to
    ``place_into``. The gaze arrives at the first tick of that movement phase on which the
    agent attends the goal (and keeps it until the hand arrives). Lead = hand arrival − gaze
    arrival, in seconds; None when the gaze was not on the goal as the hand arrived.
    ``goal_share`` is the share of the movement's ticks on which the agent attended the goal
    (how much of the movement the eyes spent at its end, breaks and all).
    """
    mine = timeline[timeline["agent"] == agent].sort_values("step", kind="stable")
    phases = mine["phase"].astype(str).tolist()
    targets = mine["target"].astype(str).tolist()
    times = mine["t"].astype(float).tolist()
    out: list[dict[str, Any]] = []
    for i in range(1, len(phases)):
        label, _, phase = phases[i].rpartition(": ")
        before_label, _, before = phases[i - 1].rpartition(": ")
        if label != before_label or (before, phase) not in (("reach", "grasp"), ("transport", "place_into")):
            continue
        goal = _goal_of(label, before)
        start = i - 1
        while start > 0 and phases[start - 1] == phases[i - 1] and targets[start - 1] == goal:
            start -= 1
        on_goal = targets[i - 1] == goal
        first = start
        while first > 0 and phases[first - 1] == phases[i - 1]:
            first -= 1
        on_goal_ticks = sum(1 for k in range(first, i) if targets[k] == goal)
        out.append(
            {
                "step": label,
                "movement": before,
                "goal": goal,
                "hand_arrives": times[i],
                "lead_s": round(times[i] - times[start], 6) if on_goal else None,
                "goal_share": round(on_goal_ticks / (i - first), 6),
            }
        )
    return out


def _goal_of(label: str, movement: str) -> str:
    """``"(1,2)→3"`` → ``cup2`` for the reach (the outer cup grasped), ``cup3`` for the transport."""
    acting, _, target = label.partition("→")
    acting = acting.strip("()").split(",")[-1]
    return f"cup{acting}" if movement == "reach" else f"cup{target}"


# the recording's scene --------------------------------------------------------------------


def scene_saliency(task: Any) -> dict[str, np.ndarray]:
    """Each agent's per-stimulus saliency now, for the recording (zeros before its first look)."""
    return {
        name: state.fixation.saliencies if state.fixation is not None else np.zeros(len(state.spaces.stimuli))
        for name, state in task.agents.items()
    }
