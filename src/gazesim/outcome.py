"""The task outcome and headline attention figures of a finished episode (``summary.json``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from gazesim.agents.strategy import classify_strategy
from gazesim.agents.tasks import arrangement, nested_in_order
from gazesim.episode import Episode, Part

__all__ = ["gaze_leads", "sequence_agreement", "summarise"]


def _edit_distance(a: list, b: list) -> int:
    """Levenshtein distance between two sequences (unit costs)."""
    previous = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        current = [i]
        for j, y in enumerate(b, 1):
            current.append(min(previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (x != y)))
        previous = current
    return previous[-1]


def sequence_agreement(recovered: list, demonstrated: list) -> float:
    """1 − normalised edit distance between two action sequences (1 = identical).

    Examples
    --------
    >>> sequence_agreement([("cup1", "cup2")], [("cup1", "cup2"), ("cup2", "cup3")])
    0.5
    """
    longest = max(len(recovered), len(demonstrated))
    if longest == 0:
        return 1.0
    return 1.0 - _edit_distance([tuple(x) for x in recovered], [tuple(x) for x in demonstrated]) / longest


def _joint_attention(episode: Episode, imitator: str) -> float | None:
    """Share of demonstration ticks on which the imitator attends the demonstrator's target."""
    mine, theirs = {}, {}
    for row in episode.rows:
        step, agent, target, phase = row[4], row[6], row[7], row[9]
        if phase in ("settle", "done") or phase.startswith("imitation:"):
            continue
        if agent == imitator:
            mine[step] = target
        elif agent == episode.demonstrator:
            theirs[step] = target
    steps = [s for s in mine if s in theirs]
    if not steps:
        return None
    return float(np.mean([mine[s] == theirs[s] and mine[s] != "none" for s in steps]))


def _dwell_top(episode: Episode, agent: str, n: int = 3) -> dict[str, float]:
    targets = [row[7] for row in episode.rows if row[6] == agent]
    if not targets:
        return {}
    ids, counts = np.unique(targets, return_counts=True)
    order = np.argsort(-counts, kind="stable")[:n]
    return {str(ids[i]): round(float(counts[i] / len(targets)), 4) for i in order}


def summarise(episode: Episode, policies: dict[str, Any]) -> dict[str, Any]:
    """Everything ``summary.json`` holds for one run."""
    scenario = episode.scenario
    demo_state = episode.agents[episode.demonstrator]
    demonstrated = [[a["acting"], a["target"]] for a in demo_state.actions]
    outcome: dict[str, Any] = {
        "demonstration": {**episode.demonstration, "actions": demonstrated},
        "imitated": episode.part is Part.IMITATION,
    }
    reproducer = episode.reproducer
    if reproducer is not None:
        state = episode.agents[reproducer]
        report = policies[reproducer].report() if hasattr(policies[reproducer], "report") else {}
        executed = [[a["acting"], a["target"]] for a in state.actions]
        recovered = report.get("recovered_sequence", [])
        outcome["imitation"] = {
            **report,
            "actions": [{**a, "structure": list(a["structure"])} for a in state.actions],
            "n_actions": len(state.actions),
            "failed_grasps": state.failed_grasps,
            "strategy_shown": classify_strategy(state.actions),
            "final_arrangement": arrangement(episode.world),
            "nested_in_order": nested_in_order(episode.world, episode.task.cups or None),
            "recovered_agreement": round(sequence_agreement(recovered, demonstrated), 4),
            "executed_agreement": round(sequence_agreement(executed, demonstrated), 4),
        }
    outcome["task"] = task_results(episode)
    attention: dict[str, Any] = {"dwell_top": {a: _dwell_top(episode, a) for a in episode.agents}}
    if scenario.task.kind.value == "seriation":
        leads = gaze_leads(episode.rows, episode.demonstrator)
        values = [x["lead_s"] for x in leads if x["lead_s"] is not None]
        attention["demonstrator_gaze_lead"] = {
            "per_movement": leads,
            "mean_s": round(float(np.mean(values)), 4) if values else None,
            "on_goal_share": round(len(values) / len(leads), 4) if leads else None,
        }
    for imitator in scenario.imitators:
        attention.setdefault("joint_attention", {})[imitator] = _joint_attention(episode, imitator)
    agents = {}  # the eye at rest and the body's facing: the frame of head-centred gaze angles
    facing = {h.name: h.yaw_deg for h in scenario.world.humanoids}
    for name in episode.agents:
        eye = episode.rest_eyes[name]
        agents[name] = {"eye": [round(float(v), 6) for v in eye], "yaw_deg": float(facing[name])}
    said = {step.object: step.utterance for step in scenario.task.steps if step.action == "say" and step.utterance}
    summary = {
        "run_id": episode.run_id,
        "scenario": scenario.name,
        "condition": scenario.condition,
        "seed": scenario.seed,
        "task": scenario.task.kind.value,
        "outcome": outcome,
        "attention": attention,
        "agents": agents,
        "utterances": [
            {"t": round(t, 4), "speaker": who, "object": obj, "text": said.get(obj, obj)}
            for t, who, obj in episode.utterances
        ],
        "simulated_s": round(episode.t, 6),
    }
    summary["headline"] = headline(summary)
    return summary


def task_results(episode: Episode) -> list[dict[str, Any]]:
    """Per step of a translation, push or hit task: where the object went in the
    demonstration and in the imitation (mirrored through x = 0, as the layout is)."""
    layouts = episode.layouts
    end = {o: episode.world.position(o) for o in episode.objects}
    out: list[dict[str, Any]] = []
    for step in episode.scenario.task.steps:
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
        out.append(row)
    return out


def headline(summary: dict[str, Any]) -> str:
    """One line for the runner's table."""
    outcome = summary["outcome"]
    demo = outcome["demonstration"]
    seriation = summary["task"] == "seriation"
    parts = [f"demo {'done' if demo.get('completed') else 'incomplete'}"]
    if seriation and demo.get("nested_in_order") is not None:
        parts[-1] += f" (nested: {'yes' if demo['nested_in_order'] else 'no'})"
    imitation = outcome.get("imitation")
    if imitation and outcome.get("imitated"):
        if seriation:
            nested = imitation.get("nested_in_order")
            parts.append(f"imitation {imitation['strategy_shown']}, nested: {'yes' if nested else 'no'}")
        else:
            parts.append(f"imitation: {len(imitation.get('executed_goals', []))} action(s)")
    for row in outcome.get("task", []):
        if "imitation_error_m" in row:
            parts.append(f"{row['object']} placed within {100 * row['imitation_error_m']:.1f} cm")
        elif "imitation_displacement_m" in row:
            parts.append(f"{row['object']} {row['action']} {100 * row['imitation_displacement_m']:.1f} cm")
    for name, share in summary["attention"].get("joint_attention", {}).items():
        if share is not None:
            parts.append(f"joint attention {name} {share:.0%}")
    return "; ".join(parts)


def gaze_leads(rows: list[tuple], agent: str) -> list[dict[str, Any]]:
    """How long the agent's gaze reached each movement's goal before its hand did.

    Read from the timeline alone: within one task step (``"1→2: reach"``, ``"1→2: grasp"``,
    ``"1→2: transport"``, ``"1→2: place_into"`` …), the hand reaches the acting object when
    ``reach`` gives way to ``grasp`` and the target when ``transport`` gives way to
    ``place_into``. The gaze arrives at the first tick of that movement phase on which the
    agent attends the goal (and keeps it until the hand arrives). Lead = hand arrival − gaze
    arrival, in seconds; None when the gaze was not on the goal as the hand arrived.
    """
    mine = [r for r in rows if r[6] == agent]
    out: list[dict[str, Any]] = []
    for i in range(1, len(mine)):
        label, _, phase = mine[i][9].rpartition(": ")
        before_label, _, before = mine[i - 1][9].rpartition(": ")
        if label != before_label or (before, phase) not in (("reach", "grasp"), ("transport", "place_into")):
            continue
        goal = _goal_of(label, before)
        start = i - 1
        while start > 0 and mine[start - 1][9] == mine[i - 1][9] and mine[start - 1][7] == goal:
            start -= 1
        on_goal = mine[i - 1][7] == goal
        out.append({
            "step": label, "movement": before, "goal": goal, "hand_arrives": mine[i][5],
            "lead_s": round(mine[i][5] - mine[start][5], 6) if on_goal else None,
        })
    return out


def _goal_of(label: str, movement: str) -> str:
    """``"(1,2)→3"`` → ``cup2`` for the reach (the outer cup grasped), ``cup3`` for the transport."""
    acting, _, target = label.partition("→")
    acting = acting.strip("()").split(",")[-1]
    return f"cup{acting}" if movement == "reach" else f"cup{target}"
