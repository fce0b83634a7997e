"""One humanoid's eyes and motors in a demonstrator–imitator episode.

Every control tick each agent perceives the scene (:meth:`gazesim.world.World.perceive`),
attends through its own :class:`~gazesim.attention.AttentionSystem` — with the partner's gaze
point as a top-down cue where the condition gives it, a named object as a verbal cue, and its
own policy's ``look`` as a task cue — and turns its head to the winner.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numba
import numpy as np

from gazesim.agents.interaction.acuity import FovealMemory
from gazesim.agents.interaction.gaze_reading import GazeSmoothing
from gazesim.agents.motor import MotorController, MotorStatus
from gazesim.attention import AttentionSystem, Fixation, Stimuli, StimulusKind, TopDown
from gazesim.scenarios.schema import AcuitySpec
from gazesim.spaces import AgentSpaces, Command
from gazesim.tasks import NO_GAZE, GazeSample

__all__ = ["AgentState", "GAZE_MATCH_RADIUS", "UTTERANCE_CUE_S", "gaze_sample", "stack_of", "top_down"]

GAZE_MATCH_RADIUS = 0.06  # m: the partner's gaze point refers to a stimulus this close
UTTERANCE_CUE_S = 1.5  # s: how long a named object stays a verbal top-down cue
_KIND_NAMES = ("object", "hand", "agent", "location")


@dataclass
class AgentState:
    """What the task keeps per agent between ticks."""

    attention: AttentionSystem
    motor: MotorController
    spaces: AgentSpaces
    partner: str | None
    gaze_signal: bool
    own_hands: bool = False
    gaze_estimate: str = "oracle"
    gaze_noise_deg: float = 3.0
    gaze_rng: np.random.Generator | None = None
    gaze_filter_s: float = 0.0
    gaze_smoothing: GazeSmoothing | None = None  # gaze_filter_s > 0: the running estimate
    gaze_match: str = "surface"
    gaze_match_deg: float = 8.0
    gaze_referent: str = "stimulus"
    partner_point: np.ndarray | None = None
    acuity: AcuitySpec | None = None  # None: the ideal sight
    acuity_rng: np.random.Generator | None = None
    foveal: FovealMemory | None = None
    status: Any = MotorStatus.DONE
    percept: dict[str, np.ndarray] = field(default_factory=dict)
    fixation: Fixation | None = None
    cue: int | None = None
    command: Command | None = None
    new_events: list[tuple] = field(default_factory=list)
    actions: list[dict[str, Any]] = field(default_factory=list)
    failed_grasps: int = 0
    place_target: str | None = None
    seen_events: int = 0


_F64 = np.dtype(np.float64)


@numba.njit(cache=True, nogil=True)
def _nearest_row(positions: np.ndarray, point: np.ndarray) -> tuple[int, float]:  # pragma: no cover - compiled
    """The row of ``positions`` nearest ``point`` (the first of equals) and its distance, as
    ``np.argmin(np.sqrt(np.add.reduce((positions - point) ** 2, axis=1)))`` finds them: the
    three squares summed left to right, as numpy's reduction over an axis of three does; a
    NaN distance wins (argmin's rule) and is returned as such."""
    best, best_d = 0, np.inf
    for i in range(positions.shape[0]):
        dx, dy, dz = positions[i, 0] - point[0], positions[i, 1] - point[1], positions[i, 2] - point[2]
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        if d != d:
            return i, d
        if d < best_d:
            best, best_d = i, d
    return best, best_d


def _nearest(positions: np.ndarray, point: np.ndarray, radius: float) -> int | None:
    if len(positions) == 0:
        return None
    if positions.dtype is _F64 and point.dtype is _F64 and positions.shape[1:] == (3,) and point.shape == (3,):
        best, distance = _nearest_row(positions, point)
        return best if distance <= radius else None
    offsets = positions - point
    distances = np.sqrt(np.add.reduce(offsets * offsets, axis=1))  # np.linalg.norm(offsets, axis=1)
    best = int(distances.argmin())
    return best if distances[best] <= radius else None


def stack_of(i: int, stimuli: Stimuli) -> int:
    """The outermost object of the stack holding stimulus ``i``: among the visible objects whose
    rim (half their size, horizontally) encloses the one before, the largest, repeatedly; ``i``
    itself when it is not an object or no larger visible object encloses it."""
    kinds, sizes, positions, visible = stimuli.kinds, stimuli.sizes, stimuli.positions, stimuli.visible
    if kinds[i] != StimulusKind.OBJECT:
        return i
    outer = i
    while True:
        around = [
            j
            for j in range(len(sizes))
            if kinds[j] == StimulusKind.OBJECT
            and visible[j]
            and sizes[j] > sizes[outer]
            and math.hypot(*(positions[j][:2] - positions[outer][:2])) < 0.5 * sizes[j]
        ]
        if not around:
            return outer
        outer = max(around, key=lambda j: float(sizes[j]))


def top_down(
    name: str,
    state: AgentState,
    partner_point: np.ndarray | None,
    stimuli: Stimuli,
    utterances: list[tuple[float, str, str]],
    t: float,
) -> TopDown:
    """The agent's top-down cues this tick: the stimulus nearest the point the partner looks at
    (``partner_point``: its previous tick's gaze, or what the agent reads from its head; see
    :mod:`.gaze_reading`) when the condition gives it — with ``gaze_referent: stack``, the stack
    holding that stimulus (:func:`stack_of`) — an object named in the last
    :data:`UTTERANCE_CUE_S` by someone else, and its own task cue."""
    ids = stimuli.ids
    gaze_index = None
    if state.gaze_signal and partner_point is not None:
        gaze_index = _nearest(stimuli.positions, partner_point, GAZE_MATCH_RADIUS)
        if gaze_index is not None and state.gaze_referent == "stack":
            gaze_index = stack_of(gaze_index, stimuli)
    named = None
    for said_t, who, obj in reversed(utterances):
        if who != name and t - said_t <= UTTERANCE_CUE_S and obj in ids:
            named = ids.index(obj)
            break
    cue = (state.cue,) if state.cue is not None else ()
    return TopDown.trusted(gaze_index, named, cue)


def gaze_sample(fix: Fixation, stimuli: Stimuli) -> GazeSample:
    """The timeline row's gaze fields of a fixation."""
    if fix.index < 0:
        return NO_GAZE
    point = fix.point
    kind = _KIND_NAMES[int(stimuli.kinds[fix.index])]
    return GazeSample(fix.target, kind, float(fix.saliency), (float(point[0]), float(point[1]), float(point[2])))
