"""The task interface: what is particular to a kind of scenario (dm_control's ``Task``).

The episode loop (:mod:`gazesim.episode`) and the PettingZoo env know nothing of cups, blocks or
balls: they build a :class:`Task` from the scenario's ``task.kind`` and call its hooks. One
control tick of the loop is::

    task.before_step(world, actions, t)      # the agents' decoded actions take effect
    world.step_physics(world.substeps)       # physics at its own rate
    task.after_step(world, t)                # the task advances its parts and steps
    phase = task.phase(); task.attend(world, t)   # every agent looks: one timeline row each

A task must say what its agents observe and do (:meth:`Task.observation_space`,
:meth:`Task.action_space`, :meth:`Task.observation`) and how long an episode may last
(:meth:`Task.max_duration_s`); every other hook has a default that works. What a task may add
beside the loop — training before it runs, scripted policies — has its own small protocol
(:mod:`gazesim.tasks.protocols`). See ``docs/architecture.md`` ("How to add a task").
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces

from gazesim.scenarios.schema import AgentSpec, Role, Scenario, TaskSpec
from gazesim.spaces import AgentSpaces, check_action
from gazesim.tasks.protocols import TaskNotReady
from gazesim.tasks.records import NO_GAZE, EpisodeRecord, EpisodeStreams, GazeSample
from gazesim.tasks.scene import SceneFrame, scene_bodies, scene_frame
from gazesim.world import World

__all__ = ["Task", "TaskNotReady", "TaskSpec", "check_single_robot"]


def check_single_robot(name: str, agent: AgentSpec) -> None:
    """The checks a single-robot task makes of its one agent: the role ``robot``, and the ideal
    sight (``perception: acuity`` is a demonstrator–imitator option, refused rather than
    ignored)."""
    if agent.role is not Role.ROBOT:
        raise ValueError(f"agents.{name}.role: expected 'robot'")
    if agent.perception != "ideal":
        raise ValueError(f"agents.{name}.perception: 'acuity' is a demonstrator–imitator option; expected 'ideal'")


class Task:
    """Base class of the tasks. Subclasses set :attr:`kind` and :attr:`Spec` and override the
    hooks; the defaults describe an episode of one part that never ends by itself.

    Parameters
    ----------
    scenario
        The resolved scenario (its ``task`` is an instance of :attr:`Spec`).
    """

    kind: ClassVar[str] = ""
    Spec: ClassVar[type[TaskSpec]] = TaskSpec
    #: Names of the episode's parts (the value of the observation's ``part``).
    parts: ClassVar[tuple[str, ...]] = ("episode",)

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.spec = scenario.task

    # -- checks at load time ------------------------------------------------------------------
    @classmethod
    def check_scenario(cls, scenario: Scenario) -> None:
        """Raise ValueError when the scenario cannot run this task (roles, robots, objects);
        called when the scenario is validated, so the message reaches the user with the file."""

    # -- construction -------------------------------------------------------------------------
    def build_world(self) -> World:
        """The world the task needs (default: the scenario's world config)."""
        return World(self.scenario.world)

    def setup(self, world: World) -> None:
        """Once, after the world is built: create what lives as long as the env."""

    def observation_space(self, agent: str) -> spaces.Space:
        raise NotImplementedError

    def action_space(self, agent: str) -> spaces.Space:
        raise NotImplementedError

    def stimuli(self, agent: str) -> tuple[str, ...]:
        """The stimulus ids behind the agent's ``look`` and ``fixation`` indices (k ↔ k−1)."""
        return ()

    def agent_spaces(self, agent: str) -> AgentSpaces:
        """The agent's spaces with the stimulus (and object) lists they index."""
        return AgentSpaces(
            stimuli=tuple(self.stimuli(agent)),
            objects=(),
            observation=self.observation_space(agent),
            action=self.action_space(agent),
        )

    def state_space(self) -> spaces.Space:
        return spaces.Box(-np.inf, np.inf, (0,), np.float32)

    def max_duration_s(self) -> float:
        """The longest episode, simulated seconds (the env's default ``max_cycles``)."""
        raise NotImplementedError

    # -- one episode --------------------------------------------------------------------------
    def initialize_episode(self, world: World, streams: EpisodeStreams) -> None:
        """Start an episode in a freshly reset world."""

    def check_action(self, agent: str, action: Any) -> None:
        """Raise (an :class:`gazesim.spaces.ActionError`) unless ``action`` fits the agent's
        action space; called for every agent before anything changes."""
        check_action(agent, self.action_space(agent), action)

    def decode_action(self, agent: str, action: Any) -> Any:
        """The checked raw action as the task reads it (default: as it came)."""
        return action

    def before_step(self, world: World, actions: Mapping[str, Any], t: float) -> None:
        """Before the physics of a control tick; ``actions`` holds each acting agent's decoded
        action (agents with a ``None`` action are left out)."""

    def after_step(self, world: World, t: float) -> None:
        """After the physics of a control tick (``t`` is the time at its end)."""

    def attend(self, world: World, t: float) -> Mapping[str, GazeSample]:
        """What every agent attends now, in agent order (one timeline row each)."""
        return {a: NO_GAZE for a in self.scenario.agents}

    def phase(self) -> str:
        """The phase label of the current tick's rows."""
        return self.parts[self.part()]

    def part(self) -> int:
        """Index into :attr:`parts` of the current part."""
        return 0

    def observation(self, world: World, agent: str) -> Any:
        raise NotImplementedError

    def reward(self, agent: str) -> float:
        return 0.0

    def termination(self) -> bool:
        """True when the task has ended by itself (its goal reached or given up)."""
        return False

    def truncation(self) -> bool:
        """True when the task has been cut off by one of its own time limits."""
        return False

    def noop_action(self, agent: str) -> Any:
        """An action that changes nothing (default: the action space's zero)."""
        space = self.action_space(agent)
        if isinstance(space, spaces.Dict):
            return {
                k: (np.zeros(s.shape, s.dtype) if isinstance(s, spaces.Box) else 0) for k, s in space.spaces.items()
            }
        return np.zeros(space.shape, space.dtype) if isinstance(space, spaces.Box) else 0

    def info(self, world: World, agent: str, t: float) -> dict[str, Any]:
        return {"t": t, "phase": self.phase(), "part": self.part()}

    def state(self, world: World) -> np.ndarray:
        return np.zeros(0, np.float32)

    # -- after the episode --------------------------------------------------------------------
    def outcome(self, world: World) -> dict[str, Any]:
        """The task outcome at the episode's end (JSON-able; goes into the episode record)."""
        return {}

    def summarise(self, record: EpisodeRecord, reports: Mapping[str, Any]) -> dict[str, Any]:
        """Task-specific parts of ``summary.json``: ``{"outcome": ..., "attention": ...}``
        and any other top-level keys. ``reports`` holds the policies' own reports (default:
        the task's :meth:`outcome` and no attention figures)."""
        return {"outcome": dict(record.task), "attention": {}}

    def headline(self, summary: Mapping[str, Any]) -> str:
        """One line for the runner's table."""
        return "done"

    def write_run_files(self, folder: Path, record: EpisodeRecord) -> list[Path]:
        """Write the task's own files into the run's folder (still under its temporary name;
        the manifest lists them) and return their paths; default: none. Write each through
        :func:`gazesim.storage.atomic_write_with`."""
        return []

    def scripted_policies(self, env: Any) -> dict[str, Any]:
        """One scripted policy per agent (:class:`gazesim.tasks.protocols.Policy`) for
        ``gazesim run``; default: every agent does nothing (its :meth:`noop_action`)."""
        from gazesim.tasks.protocols import NoopPolicy

        return {a: NoopPolicy(self.noop_action(a)) for a in self.scenario.agents}

    def scene(self, world: World) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
        """The recording's static and moving bodies (see :mod:`gazesim.recording`); default:
        the table, the humanoids' torsos, every object, hand and head of the world."""
        return scene_bodies(world)

    def scene_frame(self, world: World, objects: tuple[str, ...], others: tuple[str, ...]) -> SceneFrame:
        """The moving bodies now, for the recording: positions of ``objects`` then ``others``
        (hands, ``<agent>/head``), the objects' quaternions, each agent's eye and its
        per-stimulus saliency (default: zeros, one per :meth:`stimuli`)."""
        saliency = {a: np.zeros(len(self.stimuli(a))) for a in self.scenario.agents}
        return scene_frame(world, objects, others, saliency)
