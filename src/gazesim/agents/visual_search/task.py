"""Natale et al.'s (2007; 2005) Babybot as a task: learning the hand and the reach, object models,
visual search through a log-polar camera, and grasping.

One episode is the robot's life (:class:`gazesim.agents.visual_search.VisualSearchController`):
it learns its hand by waving it and its reach by tracking it, then, session after session, a
toy is put in its hand, explored and released, the table laid out anew among distractors, and
the robot searches for the toy with saccades to the best-matching blobs, reaches for it,
grasps it and checks by its weight that it holds it. The gaze timeline is what its camera
fixates (a toy, a block, its own hand, or ``none``) with the program's phase. The summary holds
the Table 1 analogue (recognition rate and saccades to the target per toy) beside Natale et al.'s (2007), the
grasp rate and the learning curves of the hand model and the reaching map.

The robot runs its own programs: its only action is 0 (carry on), and its observation is the
program's phase, the session it is in and the fixated point.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from pydantic import Field

from gazesim.tasks import NO_GAZE, EpisodeStreams, GazeSample, Task, TaskSpec
from gazesim.tasks.base import check_single_robot
from gazesim.tasks.registry import register_task

__all__ = ["PHASES", "VisualSearchSpec", "VisualSearchTask"]

PHASES = (
    "start",
    "hand-learning",
    "reach-learning",
    "placed",
    "explore",
    "release",
    "search",
    "reach",
    "grasp",
    "done",
)


class VisualSearchSpec(TaskSpec):
    """The ``task:`` block of a visual-search scenario."""

    targets: list[str] = Field(default_factory=lambda: ["toy-car", "toy-airplane"], min_length=1)
    sessions_per_target: int = Field(
        50, ge=1, le=1000, description="sessions per toy (Natale et al. 2007, Table 1: 50)"
    )
    top_down_weight: float = Field(1.0, ge=0.0, description="a of S = a S_td + b S_bu (Natale et al. 2007)")
    hand_samples: int = Field(150, ge=5, description="hand segmentations the hand model learns from")
    reach_samples: int = Field(250, ge=5, description="samples the reaching map learns from")


@register_task
class VisualSearchTask(Task):
    """The visual-search robot (see the module docstring)."""

    kind = "visual-search"
    Spec = VisualSearchSpec
    spec: VisualSearchSpec
    parts = ("life",)

    @classmethod
    def check_scenario(cls, scenario: Any) -> None:
        world = scenario.world
        names = [h.name for h in world.humanoids]
        if len(scenario.agents) != 1 or list(scenario.agents) != names[:1] or len(names) != 1:
            raise ValueError(f"agents: one agent, the humanoid of world.humanoids (have {names})")
        ((name, agent),) = scenario.agents.items()
        check_single_robot(name, agent)
        toys = {t.id for t in world.toys}
        for target in scenario.task.targets:
            if target not in toys:
                raise ValueError(f"task.targets: no toy '{target}' in world.toys (have {sorted(toys)})")

    def setup(self, world: Any) -> None:
        self.world = world
        self.robot = next(iter(self.scenario.agents))
        self._observation = spaces.Dict(
            {
                "phase": spaces.Discrete(len(PHASES)),
                "session": spaces.Discrete(len(self.spec.targets) * self.spec.sessions_per_target + 1),
                "fixation": spaces.Box(-5.0, 5.0, (3,), np.float32),
            }
        )
        self._action = spaces.Discrete(1)

    def _config(self):
        from gazesim.agents.visual_search.controller import VisualSearchConfig
        from gazesim.agents.visual_search.development import DevelopmentConfig

        base = VisualSearchConfig()
        pipeline = dataclasses.replace(base.session.pipeline, top_down_weight=self.spec.top_down_weight)
        return dataclasses.replace(
            base,
            targets=tuple(self.spec.targets),
            sessions_per_target=self.spec.sessions_per_target,
            development=DevelopmentConfig(hand_samples=self.spec.hand_samples, reach_samples=self.spec.reach_samples),
            session=dataclasses.replace(base.session, pipeline=pipeline),
        )

    def observation_space(self, agent: str) -> spaces.Dict:
        return self._observation

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action

    def stimuli(self, agent: str) -> tuple[str, ...]:
        return tuple(self.world.object_ids)

    def state_space(self) -> spaces.Box:
        return spaces.Box(-5.0, 5.0, (3 * len(self.world.object_ids),), np.float32)

    def max_duration_s(self) -> float:
        sessions = len(self.spec.targets) * self.spec.sessions_per_target
        return 60.0 + 0.6 * (self.spec.hand_samples + self.spec.reach_samples) + 40.0 * sessions

    def check_action(self, agent: str, action: Any) -> None:
        from gazesim.spaces import ActionError

        if agent != self.robot or isinstance(action, bool) or not self._action.contains(action):
            raise ActionError(f"agent {agent!r}: action {action!r} is outside {self._action} (0: carry on)")

    def initialize_episode(self, world: Any, streams: EpisodeStreams) -> None:
        from gazesim.agents.visual_search.controller import VisualSearchController

        self.controller = VisualSearchController(self._config(), agent=self.robot)
        self.controller.reset(world, streams.layout)
        self.gaze, self.phase_label = NO_GAZE, "start"

    def after_step(self, world: Any, t: float) -> None:
        if self.controller.done:
            return
        record = self.controller.step(world, t)
        self.phase_label = record.phase
        if record.target == "none":
            self.gaze = NO_GAZE
        else:
            x, y, z = record.point
            point = (float(x), float(y), float(z))
            self.gaze = GazeSample(record.target, record.kind, float(record.saliency), point)

    def attend(self, world: Any, t: float) -> dict[str, GazeSample]:
        return {self.robot: self.gaze}

    def phase(self) -> str:
        return self.phase_label

    def observation(self, world: Any, agent: str) -> dict[str, Any]:
        point = np.nan_to_num(np.array(self.gaze.point, np.float32))
        sessions = self._observation["session"]
        assert isinstance(sessions, spaces.Discrete)
        return {
            "phase": PHASES.index(self.phase_label) if self.phase_label in PHASES else 0,
            "session": min(len(self.controller.sessions), sessions.n - 1),
            "fixation": np.clip(point, -5.0, 5.0),
        }

    def reward(self, agent: str) -> float:
        return 0.0

    def termination(self) -> bool:
        return self.controller.done

    def info(self, world: Any, agent: str, t: float) -> dict[str, Any]:
        return {"t": t, "phase": self.phase_label, "part": 0, "sessions_done": len(self.controller.sessions)}

    def state(self, world: Any) -> np.ndarray:
        return np.clip(np.concatenate([world.position(o) for o in world.object_ids]), -5, 5).astype(np.float32)

    def outcome(self, world: Any) -> dict[str, Any]:
        return self.controller.results()

    def summarise(self, record: Any, reports: Mapping[str, Any]) -> dict[str, Any]:
        return summarise(record)

    def write_run_files(self, folder: Any, record: Any) -> list[Any]:
        """Write the task's own run files into ``folder``: the per-fixation traces of every
        search, ``search_traces.parquet`` (:mod:`gazesim.agents.visual_search.traces`, through
        :func:`gazesim.storage.atomic_write_with`). Returns the paths written."""
        from gazesim.agents.visual_search.traces import write_traces

        return [write_traces(folder, record.task.get("sessions", ()))]

    def headline(self, summary: Mapping[str, Any]) -> str:
        rows = summary["outcome"]["table1"]
        return (
            "; ".join(
                f"{t}: recognised {r['recognition_rate']:.0%}, grasped {r['grasp_rate']:.0%}"
                for t, r in rows.items()
                if r["recognition_rate"] is not None
            )
            or "no session"
        )

    def scripted_policies(self, env: Any) -> dict[str, Any]:
        return {self.robot: _CarryOn()}

    def scene(self, world: Any):
        moving = [
            {
                "id": o,
                "shape": "sphere",
                "size": [max(world.object_body(o).radius, 0.01)],
                "colour": list(world.object_body(o).colour),
                "moves": True,
            }
            for o in world.object_ids
        ]
        return [], moving

    def scene_frame(self, world: Any, objects: tuple[str, ...], others: tuple[str, ...]):
        points = np.array([world.position(o) for o in objects])
        quats = np.array([world.orientation(o) for o in objects])
        eye = world.humanoid(self.robot).eye_pose()[0]
        ids = list(world.object_ids)
        saliency = np.zeros(len(ids))  # the fixated blob's saliency on the object it was matched to
        if self.gaze.target in ids:
            saliency[ids.index(self.gaze.target)] = self.gaze.saliency
        return points, quats, {self.robot: eye}, {self.robot: saliency}


class _CarryOn:
    def reset(self, rng: np.random.Generator | None = None) -> None:
        pass

    def act(self, observation: Any, info: Any) -> int:
        return 0


def summarise(record: Any) -> dict[str, Any]:
    """Outcome (sessions in brief, Table 1 analogue, development), attention figures, and the
    report's Table 1 and learning-curve figure."""
    found = dict(record.task)
    table = found["table1"]
    paper = found["paper_table1"]
    sessions = found["sessions"]
    brief = [
        {k: s.get(k) for k in ("target", "detected", "recognised", "saccades", "grasped", "trials")} for s in sessions
    ]
    rows = []
    for target, r in table.items():
        p = paper.get(target, {})
        sd = f" ± {r['saccades_sd']:.2f}" if r.get("saccades_sd") is not None else ""
        psd = f" ± {p['saccades_sd']:.2f}" if p.get("saccades_sd") is not None else ""
        rows.append(
            [
                target,
                str(r["sessions"]),
                _pct(r["recognition_rate"]),
                _pct(p.get("recognition_rate")),
                (f"{r['saccades_mean']:.2f}{sd}" if r.get("saccades_mean") is not None else "—"),
                (f"{p['saccades_mean']:.2f}{psd}" if p.get("saccades_mean") is not None else "—"),
                _pct(r["grasp_rate"]),
                str(r["false_detections"]),
                str(r["not_found"]),
            ]
        )
    curves = found.get("learning_curves") or {}
    figures = []
    for name, ylabel in (
        ("hand_position_error", "hand model position error (image units)"),
        ("reach_position_error_m", "reaching error (m)"),
    ):
        values = curves.get(name) or []
        if values:
            figures.append(
                {
                    "kind": "lines",
                    "title": f"Learning curve: {name.replace('_', ' ')}",
                    "caption": "One value per learning sample, in the order learned (Natale et al. 2007: "
                    "the hand model and the motor-motor reaching map learned online).",
                    "data": {
                        "x": list(range(1, len(values) + 1)),
                        "series": {name: values},
                        "xlabel": "sample",
                        "ylabel": ylabel,
                    },
                }
            )
    timeline = record.timeline_frame()
    search = timeline[timeline["phase"] == "search"]
    return {
        "outcome": {
            "table1": table,
            "paper_table1": paper,
            "sessions": brief,
            "development": found.get("development", {}),
            "learning": found.get("learning", {}),
        },
        "attention": {
            "search_fixations_on_targets": float(search["target"].isin(list(table)).mean()) if len(search) else None
        },
        "report": {
            "tables": [
                {
                    "title": "Visual search, Table 1 analogue (Natale et al. 2007)",
                    "columns": [
                        "toy",
                        "sessions",
                        "recognised, %",
                        "paper, %",
                        "saccades when recognised",
                        "paper saccades",
                        "grasped, %",
                        "false detections",
                        "nothing detected",
                    ],
                    "rows": rows,
                    "note": "Recognition: the toy was detected (object model P(O|M) above the threshold) "
                    "where it was; saccades to find it, mean ± s.d. over the sessions that found it.",
                }
            ],
            "figures": figures,
        },
    }


def _pct(v: Any) -> str:
    return "—" if v is None else f"{100 * float(v):.0f}"
