"""What a task hands the loop and the loop hands back: one tick of gaze, the random streams
of an episode, and the frozen record of a finished episode."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import pandas as pd

from gazesim.analysis.schema import TIMELINE_COLUMNS, TimelineRow
from gazesim.scenarios.schema import Scenario

__all__ = ["EpisodeRecord", "EpisodeStreams", "GazeSample", "NO_GAZE", "SceneTrack", "jsonable"]


@dataclass(frozen=True)
class GazeSample:
    """What one agent attends in one control tick (one timeline row): the one type of a tick of
    gaze, from a task's :meth:`~gazesim.tasks.Task.attend` and from the single-robot
    controllers' ``step``.

    ``target`` is a stimulus id or ``"none"``; ``kind`` one of ``object``, ``hand``, ``agent``,
    ``location``, ``none``; ``point`` the fixated point in the world frame; ``phase`` the phase
    of the program that looked, where a controller runs its own (the timeline's ``phase`` is the
    task's, :meth:`~gazesim.tasks.Task.phase`).
    """

    target: str
    kind: str
    saliency: float
    point: tuple[float, float, float]
    phase: str = ""

    def as_row(self) -> dict[str, object]:
        """The sample as the timeline's gaze columns (``target`` … ``gaze_z``)."""
        x, y, z = self.point
        return {
            "target": self.target,
            "target_kind": self.kind,
            "phase": self.phase,
            "saliency": self.saliency,
            "gaze_x": x,
            "gaze_y": y,
            "gaze_z": z,
        }


NO_GAZE = GazeSample("none", "none", 0.0, (math.nan, math.nan, math.nan))


PERCEPTION_BRANCH = 1 << 20
"""The spawn key of the perception streams' branch of an episode's SeedSequence (far from the
children ``spawn`` gives the layout, attention and policy streams)."""

ACUITY_BRANCH = PERCEPTION_BRANCH + 1
"""The spawn key of the acuity streams' branch (``perception: acuity``): apart from the
perception streams, so that turning acuity on changes no other stream."""


@dataclass(frozen=True)
class EpisodeStreams:
    """The random streams of one episode, spawned from its seed (Gymnasium's habit: one
    ``SeedSequence`` per episode, a child per subsystem, so adding an agent does not change
    another's stream).

    ``layout`` is the task's (how the episode starts); ``attention[a]`` and ``policy[a]`` are
    agent ``a``'s attention system's and policy's; ``perception[a]`` its perception noise's
    (a branch of its own, so that the other streams are those of a world without it);
    ``acuity[a]`` the noise of its sight with acuity (another branch of its own).
    """

    seed: int
    layout: np.random.Generator
    attention: Mapping[str, np.random.Generator]
    policy: Mapping[str, np.random.Generator]
    perception: Mapping[str, np.random.Generator] = field(default_factory=dict)
    acuity: Mapping[str, np.random.Generator] = field(default_factory=dict)

    @classmethod
    def spawn(cls, seed: int, agents: Sequence[str]) -> EpisodeStreams:
        layout, *children = np.random.SeedSequence(seed).spawn(1 + 2 * len(agents))
        return cls(
            seed=seed,
            layout=np.random.default_rng(layout),
            attention={a: np.random.default_rng(children[2 * i]) for i, a in enumerate(agents)},
            policy={a: np.random.default_rng(children[2 * i + 1]) for i, a in enumerate(agents)},
            perception={
                a: np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(PERCEPTION_BRANCH, i)))
                for i, a in enumerate(agents)
            },
            acuity={
                a: np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(ACUITY_BRANCH, i)))
                for i, a in enumerate(agents)
            },
        )


@dataclass(frozen=True)
class SceneTrack:
    """The moving scene, control tick by control tick, for the recording.

    ``positions`` (ticks, bodies, 3) of the moving bodies (``bodies``, the first
    ``len(quaternions[0])`` of them with orientations in ``quaternions``), each agent's eye
    (ticks, 3) and per-stimulus saliency (ticks, stimuli).
    """

    static: tuple[dict[str, Any], ...]
    moving: tuple[dict[str, Any], ...]
    steps: np.ndarray
    times: np.ndarray
    positions: np.ndarray
    quaternions: np.ndarray
    eyes: Mapping[str, np.ndarray]
    saliency: Mapping[str, np.ndarray]
    stimuli: Mapping[str, tuple[str, ...]]


@dataclass(frozen=True)
class EpisodeRecord:
    """What one finished (or stopped) episode produced.

    Attributes
    ----------
    run_id, scenario, seed
        The run's id, its resolved scenario and seed.
    ticks, t
        Control ticks stepped and simulated seconds.
    rows
        The timeline (:class:`~gazesim.analysis.schema.TimelineRow`, one per agent per tick).
    task
        What the task reported at the end (:meth:`gazesim.tasks.Task.outcome`: the outcome,
        its events, layouts and actions).
    stimuli
        Each agent's stimulus ids (the names behind its ``look`` and ``fixation`` indices).
    scene
        The moving scene for the recording, when it was captured.
    """

    run_id: str
    scenario: Scenario
    seed: int
    ticks: int
    t: float
    rows: tuple[TimelineRow, ...]
    task: Mapping[str, Any]
    stimuli: Mapping[str, tuple[str, ...]]
    scene: SceneTrack | None = None

    def timeline_frame(self) -> pd.DataFrame:
        """The rows as a DataFrame with the timeline's columns."""
        return self._frame

    @cached_property
    def _frame(self) -> pd.DataFrame:
        return pd.DataFrame(list(self.rows), columns=list(TIMELINE_COLUMNS))


def jsonable(value: Any) -> Any:
    """``value`` as ``summary.json`` holds it: mappings, lists and tuples walked, numpy scalars
    and arrays turned into Python numbers and lists, NaN and infinities into None (JSON has
    neither).

    >>> jsonable({"a": np.float64("nan"), "b": (np.int64(2), np.array([0.5, np.inf]))})
    {'a': None, 'b': [2, [0.5, None]]}
    """
    if isinstance(value, Mapping):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (np.floating, float)):
        return None if not math.isfinite(float(value)) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value
