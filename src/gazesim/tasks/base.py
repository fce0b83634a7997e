"""The task interface: what is particular to a kind of scenario (dm_control's ``Task``).

The episode loop (:mod:`gazesim.episode`) and the PettingZoo env know nothing of cups, blocks or
balls: they build a :class:`Task` from the scenario's ``task.kind`` and call its hooks. One
control tick of the loop is::

    task.before_step(world, actions, t)      # the agents' decoded actions take effect
    world.step_physics(world.substeps)       # physics at its own rate
    task.after_step(world, t)                # the task advances its parts and steps
    phase = task.phase(); task.attend(world, t)   # every agent looks: one timeline row each

See ``docs/architecture.md`` ("How to add a task") for a worked example.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from gymnasium import spaces
from pydantic import BaseModel, ConfigDict

if TYPE_CHECKING:  # pragma: no cover
    from gazesim.episode import EpisodeRecord
    from gazesim.scenarios.schema import Scenario
    from gazesim.world import World

__all__ = ["EpisodeStreams", "GazeSample", "NO_GAZE", "Task", "TaskNotReady", "TaskSpec"]


class TaskNotReady(Exception):
    """A task that cannot run yet for a reason the user can fix (a model to train first); the
    command prints the message and exits with status 2."""


class TaskSpec(BaseModel):
    """The ``task:`` block of a scenario file. A task subclasses it with its own fields;
    ``kind`` names the registered task."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    kind: str


@dataclass(frozen=True)
class GazeSample:
    """What one agent attends in one control tick (one timeline row).

    ``target`` is a stimulus id or ``"none"``; ``kind`` one of ``object``, ``hand``, ``agent``,
    ``location``, ``none``; ``point`` the fixated point in the world frame.
    """

    target: str
    kind: str
    saliency: float
    point: tuple[float, float, float]


NO_GAZE = GazeSample("none", "none", 0.0, (math.nan, math.nan, math.nan))


@dataclass(frozen=True)
class EpisodeStreams:
    """The random streams of one episode, spawned from its seed (Gymnasium's habit: one
    ``SeedSequence`` per episode, a child per subsystem, so adding an agent does not change
    another's stream).

    ``layout`` is the task's (how the episode starts); ``attention[a]`` and ``policy[a]`` are
    agent ``a``'s attention system's and policy's.
    """

    seed: int
    layout: np.random.Generator
    attention: Mapping[str, np.random.Generator]
    policy: Mapping[str, np.random.Generator]

    @classmethod
    def spawn(cls, seed: int, agents: Sequence[str]) -> EpisodeStreams:
        layout, *children = np.random.SeedSequence(seed).spawn(1 + 2 * len(agents))
        return cls(
            seed=seed,
            layout=np.random.default_rng(layout),
            attention={a: np.random.default_rng(children[2 * i]) for i, a in enumerate(agents)},
            policy={a: np.random.default_rng(children[2 * i + 1]) for i, a in enumerate(agents)},
        )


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

    @classmethod
    def check_runnable(cls, scenario: Scenario) -> None:
        """Raise :class:`TaskNotReady` when the scenario cannot run yet (e.g. no trained model)."""

    @classmethod
    def train(cls, scenario: Scenario, out: Any, *, settings: str | None = None) -> Any:
        """Learn what the task needs before it runs (``gazesim train``); default: nothing."""
        raise TaskNotReady(f"task '{cls.kind}' has nothing to train")

    # -- construction -------------------------------------------------------------------------
    def build_world(self) -> World:
        """The world the task needs (default: the scenario's world config)."""
        from gazesim.world import World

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
        from gazesim.spaces import check_action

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
            return {k: (np.zeros(s.shape, s.dtype) if isinstance(s, spaces.Box) else 0) for k, s in space.spaces.items()}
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
        and any other top-level keys. ``reports`` holds the policies' own reports."""
        return {"outcome": dict(record.outcome), "attention": {}}

    def headline(self, summary: Mapping[str, Any]) -> str:
        """One line for the runner's table."""
        return "done"

    def scripted_policies(self, env: Any) -> dict[str, Any]:
        """One scripted policy per agent (``reset(rng)``, ``act(observation, info)``)."""
        return {}

    def scene(self, world: World) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
        """The recording's static and moving bodies (see :mod:`gazesim.recording`)."""
        return [], []

    def scene_positions(self, world: World, bodies: Sequence[str]) -> tuple[np.ndarray, np.ndarray | None]:
        """Positions (n, 3) of the moving bodies now, and their quaternions (or None)."""
        return np.zeros((len(bodies), 3)), None
