"""Observation and action spaces of the multi-agent env, and the codecs between them.

Spaces are fixed per scenario: every agent perceives the same fixed list of stimuli (its
partner's hands, its partners, every object), with invisibility in a mask.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from gazesim.agents.motor import MotorSchema
from gazesim.attention import CONTEXT_POINTS

__all__ = ["AgentSpaces", "SCHEMAS", "build_spaces"]

SCHEMAS: tuple[MotorSchema, ...] = tuple(MotorSchema)
N_KINDS = 4


@dataclass(frozen=True)
class AgentSpaces:
    """The spaces of one agent and the stimulus/object lists they index."""

    stimuli: tuple[str, ...]
    objects: tuple[str, ...]
    observation: spaces.Dict
    action: spaces.Dict


def _observation_space(n: int, n_joints: int, n_steps: int) -> spaces.Dict:
    inf = np.inf
    return spaces.Dict(
        {
            "positions": spaces.Box(-inf, inf, (n, 3), np.float32),
            "velocities": spaces.Box(-inf, inf, (n, 3), np.float32),
            "colours": spaces.Box(0.0, 1.0, (n, 3), np.float32),
            "context_colours": spaces.Box(0.0, 1.0, (n, CONTEXT_POINTS, 3), np.float32),
            "sizes": spaces.Box(0.0, inf, (n,), np.float32),
            "kinds": spaces.MultiDiscrete(np.full(n, N_KINDS)),
            "visible": spaces.MultiBinary(n),
            "saliency": spaces.Box(0.0, 1.0, (n,), np.float32),
            "fixation": spaces.Discrete(n + 1),
            "joints": spaces.Box(-inf, inf, (n_joints,), np.float32),
            "hands": spaces.Box(-inf, inf, (2, 3), np.float32),
            "partner_gaze": spaces.Box(-inf, inf, (3,), np.float32),
            "partner_gaze_available": spaces.Discrete(2),
            "part": spaces.Discrete(3),
            "task_step": spaces.Discrete(n_steps + 1),
        }
    )


def _action_space(n: int, n_objects: int) -> spaces.Dict:
    return spaces.Dict(
        {
            "look": spaces.Discrete(n + 1),
            "schema": spaces.Discrete(len(SCHEMAS)),
            "target": spaces.Discrete(n_objects + 1),
            "hand": spaces.Discrete(2),
            "point": spaces.Box(-1.0, 1.0, (2,), np.float32),
            "say": spaces.Discrete(n_objects + 1),
            "finish": spaces.Discrete(2),
        }
    )


def build_spaces(
    stimuli: tuple[str, ...], objects: tuple[str, ...], n_joints: int, n_steps: int
) -> AgentSpaces:
    """Build one agent's spaces (once, at env construction).

    Observation keys: the perceived stimuli as :class:`gazesim.attention.Stimuli` fields
    (``positions`` … ``visible``), the attention system's ``saliency`` per stimulus and its
    ``fixation`` (0 = none, k = stimulus k−1), the agent's ``joints`` and ``hands`` (left,
    right), the partner's gaze point where the condition gives it, the episode ``part``
    (0 demonstration, 1 settling, 2 imitation) and the demonstration's ``task_step``.

    Action keys: ``look`` (0 = let the attention system choose; k = a top-down task cue on
    stimulus k−1), ``schema`` (index into :data:`SCHEMAS`), ``target`` (0 = none; k =
    object k−1), ``hand`` (0 left, 1 right), ``point`` (a table point or direction in
    [−1, 1]², scaled to the table top), ``say`` (0 = silent; k = name object k−1),
    ``finish`` (1 = the imitator says its reproduction is over; read only during imitation).
    """
    return AgentSpaces(
        stimuli=stimuli,
        objects=objects,
        observation=_observation_space(len(stimuli), n_joints, n_steps),
        action=_action_space(len(stimuli), len(objects)),
    )
