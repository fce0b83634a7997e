"""Jeong et al.'s (2010) bimanual block transport as a task: a trained MTRNN generates the looks and the
arm postures of each action in closed loop.

``gazesim train block-transport`` trains the models (:func:`gazesim.agents.block_transport.experiment.train`:
scripted demonstrations, the maps, the MTRNN on I-III, then IV and V by slow-only learning) and
saves them in the task's ``model`` folder; ``gazesim run block-transport`` loads them and one
episode runs every trial of the chosen actions on their trained and untrained position
combinations (the world rebuilt into each trial's arrangement), the robot's gaze — the colour
category its attention command selects, matched by the Fuzzy ART — as the timeline. The summary
holds the success table beside Jeong et al.'s (2010) (I-III above 95 %, IV 3 of 3, V 15 of 19 untrained), the
learning errors, and the PCA of the fast and slow units (figs. 6-7).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

import numpy as np
from gymnasium import spaces
from pydantic import Field

from gazesim.tasks import NO_GAZE, EpisodeStreams, GazeSample, Task, TaskNotReady, TaskSpec
from gazesim.tasks.base import check_single_robot
from gazesim.tasks.registry import register_task

__all__ = ["BlockTransportSpec", "BlockTransportTask", "ModelMissing"]

ActionName = Literal["I", "II", "III", "IV", "V"]


class ModelMissing(TaskNotReady):
    """No trained model where the scenario says (a user's step to take, not a crash)."""


class BlockTransportSpec(TaskSpec):
    """The ``task:`` block of a block-transport scenario."""

    model: str = Field("models/block-transport", description="the trained models' folder (gazesim train writes it)")
    actions: list[ActionName] = Field(
        default_factory=lambda: ["I", "II", "III", "IV", "V"],  # type: ignore[arg-type]  # mypy: list[str]
        min_length=1,
    )
    splits: list[Literal["trained", "untrained"]] = Field(
        default_factory=lambda: ["trained", "untrained"],  # type: ignore[arg-type]  # mypy: list[str]
        min_length=1,
    )
    positions: list[str] | None = Field(None, description="only these position strings (e.g. 'CC'); None: all")
    training: Literal["paper", "tiny"] = Field(
        "paper", description="what `gazesim train` uses: Jeong et al.'s (2010) settings or seconds-scale ones"
    )


def model_folder(scenario: Any) -> Path:
    return Path(scenario.task.model)


@register_task
class BlockTransportTask(Task):
    """The block-transport robot (see the module docstring)."""

    kind = "block-transport"
    Spec = BlockTransportSpec
    spec: BlockTransportSpec
    parts = ("transport",)

    @classmethod
    def check_scenario(cls, scenario: Any) -> None:
        names = [h.name for h in scenario.world.humanoids]
        if list(scenario.agents) != names or len(names) != 1:
            raise ValueError(f"agents: one agent, the humanoid of world.humanoids (have {names})")
        ((name, agent),) = scenario.agents.items()
        check_single_robot(name, agent)

    @classmethod
    def check_runnable(cls, scenario: Any) -> None:
        from gazesim.agents.block_transport.experiment import load

        folder = model_folder(scenario)
        try:
            load(folder)
        except FileNotFoundError:
            raise ModelMissing(
                f"no trained block-transport model in {folder}: run `gazesim train "
                f"block-transport` first (or set task.model)"
            ) from None

    @classmethod
    def train(cls, scenario: Any, out: Any = None, *, settings: str | None = None) -> Path:
        """Train every stage into ``out`` (default: the task's ``model`` folder), under a
        temporary name renamed when complete; ``settings``: "paper" or "tiny" (default: the
        task's ``training``)."""
        import shutil

        import torch

        from gazesim.agents.block_transport.experiment import train
        from gazesim.agents.block_transport.settings import TransportSettings
        from gazesim.storage import replace_folder, temp_sibling

        choice = settings or scenario.task.training
        if choice not in ("paper", "tiny"):
            raise TaskNotReady(f"--settings {choice!r}: expected 'paper' or 'tiny'")
        chosen = TransportSettings.paper() if choice == "paper" else TransportSettings.tiny()
        chosen = chosen.model_copy(update={"seed": int(scenario.seed or 0)})
        final = Path(out) if out is not None else model_folder(scenario)
        final.parent.mkdir(parents=True, exist_ok=True)
        tmp = temp_sibling(final)
        torch.set_num_threads(1)  # these small matrices train fastest on one thread
        try:
            train(chosen, tmp)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        replace_folder(tmp, final)
        return final

    def _trials(self, models: Any) -> list[tuple[Any, str]]:
        """Each chosen action's trials, labelled trained or untrained from what its model was
        trained on (the training report), not from the paper's split."""
        from gazesim.agents.block_transport.workbench import Action

        out: list[tuple[Any, str]] = []
        for name in self.spec.actions:
            try:
                splits = models.splits(Action(name))
            except KeyError:
                continue
            for split in self.spec.splits:
                for trial in splits[split]:
                    if self.spec.positions is None or trial.label in self.spec.positions:
                        out.append((trial, split))
        return out

    def setup(self, world: Any) -> None:
        from gazesim.agents.block_transport.experiment import load

        self.world = world
        self.robot = next(iter(self.scenario.agents))
        folder = model_folder(self.scenario)
        try:
            self.models = load(folder)
        except FileNotFoundError:
            raise ModelMissing(
                f"no trained block-transport model in {folder}: run `gazesim train "
                f"block-transport` first (or set task.model)"
            ) from None
        self.trials = self._trials(self.models)
        if not self.trials:
            raise ModelMissing(f"{folder}: the trained models hold none of the actions {self.spec.actions}")
        self._observation = spaces.Dict(
            {"trial": spaces.Discrete(len(self.trials) + 1), "attention": spaces.Discrete(5)}
        )
        self._action = spaces.Discrete(1)

    def observation_space(self, agent: str) -> spaces.Dict:
        return self._observation

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action

    def stimuli(self, agent: str) -> tuple[str, ...]:
        return ("block-red", "block-blue", "pedestal")

    def state_space(self) -> spaces.Box:
        return spaces.Box(-5.0, 5.0, (6,), np.float32)

    def max_duration_s(self) -> float:
        return 30.0 * len(self.trials)

    def check_action(self, agent: str, action: Any) -> None:
        from gazesim.spaces import ActionError

        if agent != self.robot or isinstance(action, bool) or not self._action.contains(action):
            raise ActionError(f"agent {agent!r}: action {action!r} is outside {self._action} (0: carry on)")

    def initialize_episode(self, world: Any, streams: EpisodeStreams) -> None:
        self.results: list[dict[str, Any]]
        self.activity: dict[str, Any]
        self.index, self.results, self.activity = 0, [], {}
        self.rng = streams.layout
        self.gaze, self.phase_label, self.finished = NO_GAZE, "reach", False
        self._start(world)

    def _start(self, world: Any) -> None:
        from gazesim.agents.block_transport.controller import TransportController
        from gazesim.agents.block_transport.workbench import workbench_config

        trial, _ = self.trials[self.index]
        world.rebuild(workbench_config(trial, control_hz=self.scenario.world.control_hz))
        self.controller = TransportController(self.models.model_for(trial.action), trial)
        self.controller.reset(world, self.rng)

    def after_step(self, world: Any, t: float) -> None:
        if self.finished:
            return
        record = self.controller.step(world, t)
        self.phase_label = record.phase
        if record.target == "none":
            self.gaze = NO_GAZE
        else:
            gx, gy, gz = record.point
            self.gaze = GazeSample(
                record.target, record.kind, float(record.saliency), (float(gx), float(gy), float(gz))
            )
        if self.controller.done:
            trial, split = self.trials[self.index]
            self.results.append(
                {**self.controller.results(), "trial": trial.name, "action": trial.action.value, "split": split}
            )
            self.activity[trial.name] = self.controller.activity.arrays()
            self.index += 1
            if self.index < len(self.trials):
                self._start(world)
            else:
                self.finished = True

    def attend(self, world: Any, t: float) -> dict[str, GazeSample]:
        return {self.robot: self.gaze}

    def phase(self) -> str:
        return self.phase_label

    def observation(self, world: Any, agent: str) -> dict[str, Any]:
        commands = ("red", "green", "blue", "default")
        command = getattr(self.controller, "command", "default")
        return {
            "trial": min(self.index, len(self.trials)),
            "attention": commands.index(command) if command in commands else 4,
        }

    def reward(self, agent: str) -> float:
        return 0.0

    def termination(self) -> bool:
        return self.finished

    def info(self, world: Any, agent: str, t: float) -> dict[str, Any]:
        return {"t": t, "phase": self.phase_label, "part": 0, "trial": self.index}

    def state(self, world: Any) -> np.ndarray:
        points = [world.position(b) for b in ("block-red", "block-blue") if b in world.object_ids]
        while len(points) < 2:
            points.append(np.zeros(3))
        return np.clip(np.concatenate(points), -5, 5).astype(np.float32)

    def outcome(self, world: Any) -> dict[str, Any]:
        from gazesim.agents.block_transport.evaluation import PAPER, PAPER_LEARNING_ERROR, context_pca

        table: dict[str, dict] = {}
        for r in self.results:
            row = table.setdefault(r["action"], {"paper": PAPER[r["action"]]})
            cell = row.setdefault(r["split"], {"n": 0, "success": 0})
            cell["n"] += 1
            cell["success"] += int(bool(r["success"]))
        for row in table.values():
            for split in ("trained", "untrained"):
                if split in row:
                    row[split]["rate"] = row[split]["success"] / row[split]["n"]
        basic = {k: v for k, v in self.activity.items() if k.split("[")[0] in ("I", "II", "III")}
        errors = {s: e["learning_error"] for s, e in self.models.report["stages"].items()}
        return {
            "table": table,
            "trials": [_brief(r) for r in self.results],
            "learning_error": {"ours": errors, "paper": PAPER_LEARNING_ERROR},
            "pca": context_pca(basic) if len(basic) >= 1 else {},
        }

    def summarise(self, record: Any, reports: Mapping[str, Any]) -> dict[str, Any]:
        return summarise(record)

    def headline(self, summary: Mapping[str, Any]) -> str:
        parts = []
        for action, row in summary["outcome"]["table"].items():
            for split in ("trained", "untrained"):
                if split in row:
                    parts.append(f"{action} {split} {row[split]['success']}/{row[split]['n']}")
        return "; ".join(parts)

    def scripted_policies(self, env: Any) -> dict[str, Any]:
        return {self.robot: _CarryOn()}

    def scene(self, world: Any):
        moving = [
            {"id": b.id, "shape": "box", "size": list(b.size), "colour": list(b.colour), "moves": True}
            for b in world.config.blocks
        ]
        return [], moving

    def scene_frame(self, world: Any, objects: tuple[str, ...], others: tuple[str, ...]):
        points = np.array([world.position(o) if o in world.object_ids else np.zeros(3) for o in objects])
        quats = np.array([world.orientation(o) if o in world.object_ids else [0, 0, 0, 1.0] for o in objects])
        saliency = np.zeros(len(self.stimuli(self.robot)))
        if self.gaze.target in self.stimuli(self.robot):
            saliency[self.stimuli(self.robot).index(self.gaze.target)] = self.gaze.saliency
        return points, quats, {self.robot: world.humanoid(self.robot).eye_pose()[0]}, {self.robot: saliency}


class _CarryOn:
    def reset(self, rng: np.random.Generator | None = None) -> None:
        pass

    def act(self, observation: Any, info: Any) -> int:
        return 0


def _brief(result: Mapping[str, Any]) -> dict[str, Any]:
    keep = ("trial", "action", "split", "success", "error_m", "goal", "final")
    return {k: result[k] for k in keep if k in result}


def summarise(record: Any) -> dict[str, Any]:
    """Outcome (the success table beside Jeong et al.'s (2010), learning errors, every trial), and the report's
    table and the PCA figures."""
    found = dict(record.task)
    rows = []
    for action, row in found["table"].items():
        paper = row.get("paper", {})
        for split in ("trained", "untrained"):
            if split not in row:
                continue
            ours = row[split]
            ref = paper.get(split) if isinstance(paper, Mapping) else None
            rows.append(
                [action, split, f"{ours['success']} of {ours['n']}", f"{100 * ours['rate']:.0f}", _paper_cell(ref)]
            )
    learning = found["learning_error"]
    lrows = [
        [stage, f"{v:.6f}", f"{learning['paper'].get(stage, float('nan')):.6f}" if stage in learning["paper"] else "—"]
        for stage, v in learning["ours"].items()
    ]
    figures = []
    for group in ("fast", "slow"):
        pca = found.get("pca", {}).get(group)
        if not pca:
            continue
        series = {name: [p[:2] for p in traj] for name, traj in pca["trajectories"].items()}
        explained = ", ".join(f"{100 * v:.0f} %" for v in pca["explained"][:2])
        figures.append(
            {
                "kind": "scatter",
                "title": f"PCA of the {group} context units (Jeong et al. 2010, fig. {6 if group == 'fast' else 7})",
                "caption": f"Each basic trial's trajectory on PC1-PC2 ({explained} of the variance).",
                "data": {"series": series, "xlabel": "PC1", "ylabel": "PC2"},
            }
        )
    return {
        "outcome": {k: v for k, v in found.items() if k != "pca"},
        "attention": {},
        "report": {
            "tables": [
                {
                    "title": "Block transport: success per action (Jeong et al. 2010, section III)",
                    "columns": ["action", "positions", "succeeded", "%", "Jeong et al. (2010)"],
                    "rows": rows,
                    "note": "Success: the block ends within 2 cm of its goal. Additional actions IV and V are learned "
                    "by training the slow units' weights only.",
                },
                {
                    "title": "Learning error per stage",
                    "columns": ["stage", "gazesim", "Jeong et al. (2010)"],
                    "rows": lrows,
                    "note": "KL divergence per input-output unit per step (Jeong et al. 2010 give no normalisation; "
                    "not strictly comparable).",
                },
            ],
            "figures": figures,
        },
    }


def _paper_cell(ref: Any) -> str:
    if ref is None:
        return "—"
    if isinstance(ref, Mapping):
        if "success" in ref and "n" in ref:
            return f"{ref['success']} of {ref['n']}"
        if "rate" in ref:
            return f"> {100 * ref['rate']:.0f} %" if ref.get("above") else f"{100 * ref['rate']:.0f} %"
    return str(ref)
