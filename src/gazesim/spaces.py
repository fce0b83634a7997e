"""The interface between policies and the env: spaces, the enums policies compare against,
the command type, and the codec between commands and the env's action mappings.

Spaces are fixed per scenario: every agent perceives the same fixed list of stimuli (its
partner's hands, its partners, every object), with invisibility in a mask. A policy builds
its action with :func:`encode_action` (or fills the mapping itself); the env checks it with
:func:`check_action` before anything changes and reads it with :func:`decode_action`.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from gymnasium import spaces

from gazesim.attention import CONTEXT_POINTS, StimulusKind

__all__ = [
    "ActionError",
    "MIN_DIRECTION",
    "AgentAction",
    "AgentSpaces",
    "Command",
    "MotorSchema",
    "Part",
    "SCHEMAS",
    "StimulusKind",
    "build_spaces",
    "check_action",
    "decode_action",
    "encode_action",
    "encode_command",
    "noop_action",
]


class MotorSchema(enum.Enum):
    """The motor schemas of the attention-framework paper's (n.d.) demonstrator (and the imitator's repertoire)."""

    IDLE = "idle"
    REACH = "reach"
    GRASP = "grasp"
    TRANSPORT = "transport"
    PLACE_INTO = "place_into"
    RELEASE = "release"
    PUSH = "push"
    HIT = "hit"


class Part(enum.IntEnum):
    """The parts of a demonstrator–imitator episode (the observation's ``part``)."""

    DEMONSTRATION = 0
    SETTLING = 1
    IMITATION = 2


SCHEMAS: tuple[MotorSchema, ...] = tuple(MotorSchema)
N_KINDS = 4
HANDS = ("left", "right")
_STRIKES = (MotorSchema.PUSH, MotorSchema.HIT)
MIN_DIRECTION = 1e-6
"""A push or hit direction shorter than this is no direction (the stroke goes straight away
from the agent)."""


class ActionError(ValueError):
    """An action that does not fit the agent's action space; the message names the agent,
    the key, the value and the space."""


@dataclass(frozen=True)
class AgentSpaces:
    """The spaces of one agent and the stimulus/object lists they index."""

    stimuli: tuple[str, ...]
    objects: tuple[str, ...]
    observation: spaces.Space
    action: spaces.Space


@dataclass(frozen=True)
class Command:
    """One motor schema with its target (an object id), hand and point.

    ``point`` is a table point ``(x, y)`` in metres for a TRANSPORT or PLACE_INTO without a
    target object, and a direction ``(dx, dy)`` for PUSH and HIT.
    """

    schema: MotorSchema = MotorSchema.IDLE
    target: str | None = None
    hand: str = "right"
    point: tuple[float, float] | None = None


@dataclass(frozen=True)
class AgentAction:
    """What one agent does in a tick: a motor command, a top-down look cue on a stimulus (None:
    the attention system chooses), an object it names aloud, and whether its reproduction is
    over (read only from the reproducing imitator during the imitation)."""

    command: Command = Command()
    look: str | None = None
    say: str | None = None
    finish: bool = False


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
            "part": spaces.Discrete(len(Part)),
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


def build_spaces(stimuli: tuple[str, ...], objects: tuple[str, ...], n_joints: int, n_steps: int) -> AgentSpaces:
    """Build one agent's spaces (once, at env construction).

    Observation keys: the perceived stimuli as :class:`gazesim.attention.Stimuli` fields
    (``positions`` … ``visible``), the attention system's ``saliency`` per stimulus and its
    ``fixation`` (0 = none, k = stimulus k−1), the agent's ``joints`` and ``hands`` (left,
    right), the partner's gaze point where the condition gives it, the episode ``part``
    (:class:`Part`) and the demonstration's ``task_step``.

    Action keys: ``look`` (0 = let the attention system choose; k = a top-down task cue on
    stimulus k−1), ``schema`` (index into :data:`SCHEMAS`), ``target`` (0 = none; k =
    object k−1), ``hand`` (0 left, 1 right), ``point`` (a table point or direction in
    [−1, 1]², scaled to the table top), ``say`` (0 = silent; k = name object k−1),
    ``finish`` (1 = the imitator says its reproduction is over; read only during imitation).
    A key left out takes its value in :func:`noop_action`.
    """
    return AgentSpaces(
        stimuli=stimuli,
        objects=objects,
        observation=_observation_space(len(stimuli), n_joints, n_steps),
        action=_action_space(len(stimuli), len(objects)),
    )


def noop_action() -> dict[str, Any]:
    """The action that changes nothing: no cue, the IDLE schema with the right hand, silent."""
    return {"look": 0, "schema": 0, "target": 0, "hand": 1, "point": np.zeros(2, np.float32), "say": 0, "finish": 0}


def encode_action(
    spaces_: AgentSpaces, action: AgentAction | None = None, *, table_half: tuple[float, float]
) -> dict[str, Any]:
    """The env's action mapping for an :class:`AgentAction` (the inverse of :func:`decode_action`).

    A table point is divided by the table's half extents; a push or hit direction is scaled so
    that its larger component is ±1.
    """
    action = action or _NO_ACTION
    return encode_command(
        spaces_, action.command, look=action.look, say=action.say, finish=action.finish, table_half=table_half
    )


def encode_command(
    spaces_: AgentSpaces,
    command: Command,
    *,
    look: str | None = None,
    say: str | None = None,
    finish: bool = False,
    table_half: tuple[float, float],
) -> dict[str, Any]:
    """:func:`encode_action` of ``AgentAction(command, look, say, finish)``, from its parts
    (for a policy that makes a mapping every tick and has no use for the action itself)."""
    point = np.zeros(2, np.float32)
    if command.point is not None and command.schema in _STRIKES:
        direction = np.asarray(command.point, dtype=float)
        if np.hypot(*direction) > MIN_DIRECTION:
            point = (direction / float(np.abs(direction).max())).astype(np.float32)
    elif command.point is not None:
        point = np.clip(np.asarray(command.point) / np.asarray(table_half), -1, 1).astype(np.float32)
    stimuli, objects = spaces_.stimuli, spaces_.objects
    return {
        "look": stimuli.index(look) + 1 if look in stimuli else 0,
        "schema": SCHEMAS.index(command.schema),
        "target": objects.index(command.target) + 1 if command.target else 0,
        "hand": HANDS.index(command.hand),
        "point": point,
        "say": objects.index(say) + 1 if say else 0,
        "finish": int(finish),
    }


_NO_ACTION = AgentAction()  # actions are frozen: one instance stands for every missing one


def decode_action(spaces_: AgentSpaces, raw: Mapping[str, Any], *, table_half: tuple[float, float]) -> AgentAction:
    """Read a checked action mapping (see :func:`check_action`) as an :class:`AgentAction`.

    ``point`` becomes a direction for PUSH and HIT, a table point (metres) for a TRANSPORT or
    PLACE_INTO without a target object, and is dropped otherwise. An action without a point
    is a function of its six integers alone: it is made once per agent's spaces and shared
    (actions are frozen).
    """
    get = raw.get
    key = (
        int(get("schema", 0)),
        int(get("target", 0)),
        int(get("hand", 1)),
        int(get("look", 0)),
        int(get("say", 0)),
        int(get("finish", 0)),
    )
    known = _decoded(spaces_)
    action = known.get(key)
    if action is not None:
        return action
    schema_index, target_index, hand_index, look, said, finish = key
    schema = SCHEMAS[schema_index]
    target = spaces_.objects[target_index - 1] if target_index > 0 else None
    point: tuple[float, float] | None = None
    if schema in _STRIKES:
        unit = get("point", _NO_POINT)
        point = (float(unit[0]), float(unit[1]))
    elif target is None and schema in (MotorSchema.TRANSPORT, MotorSchema.PLACE_INTO):
        unit = get("point", _NO_POINT)
        point = (float(unit[0]) * table_half[0], float(unit[1]) * table_half[1])
    action = AgentAction(
        command=Command(schema, target, HANDS[hand_index], point),
        look=spaces_.stimuli[look - 1] if look > 0 else None,
        say=spaces_.objects[said - 1] if said > 0 else None,
        finish=bool(finish),
    )
    if point is None:
        if len(known) >= _MAX_DECODED:
            known.clear()
        known[key] = action
    return action


_MAX_DECODED = 4096  # pointless actions kept per agent's spaces (a random policy meets many)
_DECODED: dict[int, tuple[AgentSpaces, dict[tuple[int, ...], AgentAction]]] = {}


def _decoded(spaces_: AgentSpaces) -> dict[tuple[int, ...], AgentAction]:
    """The actions without a point decoded so far for ``spaces_`` (kept by its identity)."""
    entry = _DECODED.get(id(spaces_))
    if entry is None or entry[0] is not spaces_:
        if len(_DECODED) > 256:
            _DECODED.clear()
        entry = _DECODED[id(spaces_)] = (spaces_, {})
    return entry[1]


_NO_POINT = (0.0, 0.0)  # noop_action's point


def check_action(agent: str, space: spaces.Space, raw: Any) -> None:
    """Raise :class:`ActionError` unless ``raw`` fits ``space`` (of a ``Dict``, keys left out
    are allowed).

    Checks the type (a mapping, for a ``Dict``), every key (known), every discrete value (an
    integer inside its range) and every box value (its shape, finite, inside its bounds); any
    other space by its ``contains``.
    """
    if not isinstance(space, spaces.Dict):
        problem = _misfit(space, raw)
        if problem:
            raise ActionError(f"agent {agent!r}: action {_show(raw)} {problem} (space {space})")
        return
    if not isinstance(raw, Mapping):
        raise ActionError(
            f"agent {agent!r}: an action must be a mapping of {list(space.spaces)}, got {type(raw).__name__}"
        )
    subspaces = space.spaces
    ranges, boxes = _plan(space)
    for key, value in raw.items():
        # the common cases, checked without building arrays: an integer inside its range
        # (the test inline, as the most keys are discrete), a float array inside a small box
        bounds = ranges.get(key)
        if bounds is not None:
            if type(value) in _INTEGERS and bounds[0] <= value < bounds[1]:
                continue
        else:
            fits = boxes.get(key)
            if fits is not None and fits(value):
                continue
        sub = subspaces.get(key)
        if sub is None:
            raise ActionError(f"agent {agent!r}: unknown action key {key!r} (keys: {list(subspaces)})")
        problem = _misfit(sub, value)
        if problem:
            raise ActionError(f"agent {agent!r}: action {key!r}={_show(value)} {problem} (space {sub})")


class _Plan(NamedTuple):
    """The quick tests of a Dict space's keys: the ``[start, end)`` of each Discrete, and a
    test of each small Box."""

    ranges: dict[str, tuple[int, int]]
    boxes: dict[str, Callable[[Any], bool]]


_PLANS: dict[int, tuple[spaces.Dict, _Plan]] = {}


def _plan(space: spaces.Dict) -> _Plan:
    """Per key of a Dict space, a test that accepts the values that plainly fit (an integer
    inside a Discrete, a float array inside a small Box); anything it does not accept goes
    to :func:`_misfit`. Made once per space (kept by the space's identity)."""
    known = _PLANS.get(id(space))
    if known is not None and known[0] is space:
        return known[1]
    plan = _Plan({}, {})
    for key, sub in space.spaces.items():
        if type(sub) is spaces.Discrete:
            plan.ranges[key] = (int(sub.start), int(sub.start) + int(sub.n))
        elif type(sub) is spaces.Box and sub.shape is not None and len(sub.shape) == 1 and sub.shape[0] <= 8:
            plan.boxes[key] = _box_test(sub.shape, sub.low.astype(float).tolist(), sub.high.astype(float).tolist())
    if len(_PLANS) > 256:
        _PLANS.clear()
    _PLANS[id(space)] = (space, plan)
    return plan


def _box_test(shape: tuple[int, ...], low: list[float], high: list[float]):
    bounds = list(zip(low, high, strict=True))

    def fits(value: Any) -> bool:
        if type(value) is not np.ndarray or value.shape != shape or value.dtype.kind != "f":
            return False
        # NaN fails both comparisons; infinities fall outside finite bounds
        for v, (lo, hi) in zip(value.tolist(), bounds):
            if not (lo <= v <= hi and math.isfinite(v)):
                return False
        return True

    return fits


_INTEGERS = (int, np.int64, np.int32, np.int16, np.int8, np.uint8, np.uint16, np.uint32, np.uint64)


def _misfit(sub: spaces.Space, value: Any) -> str | None:
    if isinstance(sub, spaces.Discrete):
        array = np.asarray(value)
        if array.shape != () or array.dtype.kind not in "iu" or isinstance(value, bool):
            return "is not an integer"
        low, high = int(sub.start), int(sub.start) + int(sub.n) - 1
        return None if low <= int(array) <= high else f"is outside {low}..{high}"
    if isinstance(sub, spaces.Box):
        try:
            array = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            return "is not numeric"
        if array.shape != sub.shape:
            return f"has shape {array.shape}, expected {sub.shape}"
        if not np.isfinite(array).all():
            return "is not finite"
        if (array < sub.low).any() or (array > sub.high).any():
            return f"is outside [{sub.low.min()}, {sub.high.max()}]"
        return None
    return None if sub.contains(value) else "is outside the space"


def _show(value: Any) -> str:
    text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    return text if len(text) <= 60 else text[:57] + "..."
