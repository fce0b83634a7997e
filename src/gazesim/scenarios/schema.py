"""The scenario schema: what a scenario YAML file may say, validated by pydantic.

A scenario names a world layout, the agents with their roles and attention settings, the task
the demonstrator performs, the control rate and durations, named conditions (sets of overrides
merged into the scenario) and the seeds to run. A *resolved* scenario is one condition and one
seed applied: it is what a run folder's ``scenario.yaml`` holds, and running it again gives the
same run.
"""

from __future__ import annotations

import re
from enum import Enum
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, SerializeAsAny, field_validator, model_validator
from pydantic_core import PydanticCustomError

from gazesim.attention import AttentionConfig
from gazesim.world.config import WorldConfig, standard_scene

__all__ = [
    "NAME_PATTERN",
    "AcuitySpec",
    "AgentSpec",
    "Role",
    "Scenario",
    "Stage",
    "TaskSpec",
    "TaskStep",
    "Timing",
]


NAME_PATTERN = r"^[a-z0-9][a-z0-9-]*$"
"""Every name that becomes part of a path (a run folder, a recording's entity path): the
scenario, its conditions, agents, humanoids and objects. Lowercase letters, digits and '-', not
leading with '-': no '/', '.' or '..', so a scenario file cannot write outside ``--out``."""
_NAME = re.compile(NAME_PATTERN)


def _check_names(kind: str, names: Any) -> None:
    for name in names:
        if not isinstance(name, str) or not _NAME.match(name):
            raise ValueError(
                f"{kind} {name!r}: expected lowercase letters, digits and '-', starting with a "
                "letter or digit (it becomes part of file paths)"
            )


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class TaskSpec(_Strict):
    """The ``task:`` block of a scenario file. A task subclasses it with its own fields;
    ``kind`` names the registered task (:mod:`gazesim.tasks.registry`)."""

    kind: str


class Role(str, Enum):
    """What an agent does in the scenario."""

    DEMONSTRATOR = "demonstrator"
    IMITATOR = "imitator"
    ROBOT = "robot"  # the one agent of a single-robot task


class Stage(str, Enum):
    """Imitation strategies of Greenfield et al. (1972), the attention-framework paper (n.d.), section 2.3."""

    PAIRING = "pairing"  # one cup into another, proximity criterion
    POT = "pot"  # several cups into one, contiguity criterion
    SUBASSEMBLY = "subassembly"  # structures moved as units, size criterion


class TaskStep(_Strict):
    """One step of the demonstrator's task program.

    ``place-into``: grasp ``object`` (for a structure, its outer cup) and place it into
    ``target``. ``move``: carry ``object`` to the table point ``to``. ``push`` / ``hit``: strike
    ``object`` along ``direction``. ``say``: name ``object`` aloud (a verbal top-down cue).
    """

    action: Literal["place-into", "move", "push", "hit", "say"]
    object: str = Field(min_length=1)
    target: str | None = None
    to: tuple[float, float] | None = None
    direction: tuple[float, float] | None = None
    utterance: str | None = None

    @model_validator(mode="after")
    def _arguments_fit_action(self) -> TaskStep:
        needs = {"place-into": "target", "move": "to", "push": "direction", "hit": "direction"}
        field = needs.get(self.action)
        if field is not None and getattr(self, field) is None:
            raise ValueError(f"a '{self.action}' step needs '{field}'")
        if self.action == "place-into" and self.target == self.object:
            raise ValueError(f"'{self.object}' cannot be placed into itself")
        if self.direction is not None and self.direction == (0.0, 0.0):
            raise ValueError("'direction' must not be zero")
        return self


MAX_LINK_S = 60.0
"""Longest dwell a precedence link can be asked for, seconds."""


class AcuitySpec(_Strict):
    """``perception: acuity``: how an agent's reading of a stimulus degrades with its
    eccentricity e (``gazesim.agents.interaction.acuity``; ``docs/attention.md``, "Sight with
    acuity"). Standard deviations grow by the linear law sd(e) = sd0 (1 + e / E2) (Strasburger,
    Rentschler & Jüttner 2011); the values are inputs, chosen, not taken from a paper."""

    foveal_radius_deg: float = Field(
        default=2.5,
        ge=0.0,
        le=90.0,
        description="a visible stimulus this close to the line of sight is resolved: its colour and size "
        "are read without noise, and kept while it stays in view (an input: the fovea is about 5 deg across)",
    )
    e2_deg: float = Field(
        default=2.0,
        gt=0.0,
        le=90.0,
        description="E2 of position and size, deg: their noise doubles at this eccentricity (an input, within "
        "the 1-3 deg Strasburger et al. 2011 review for acuity-type tasks)",
    )
    position_sd_deg: float = Field(
        default=0.1,
        ge=0.0,
        le=10.0,
        description="angular standard deviation of a perceived position at the fovea, deg (an input)",
    )
    colour_sd: float = Field(
        default=0.01,
        ge=0.0,
        le=1.0,
        description="standard deviation of a perceived RGB channel (0-1) at the fovea, for the stimulus and "
        "its context readings (an input)",
    )
    colour_e2_deg: float = Field(
        default=1.0,
        gt=0.0,
        le=90.0,
        description="E2 of colour, deg: below e2_deg, since colour sensitivity falls faster with eccentricity "
        "than acuity (Mullen & Kingdom 2002); the value is an input",
    )
    size_sd: float = Field(
        default=0.03,
        ge=0.0,
        le=1.0,
        description="standard deviation of the log of a perceived size at the fovea, a Weber fraction (an input)",
    )


class AgentSpec(_Strict):
    """One agent: its role, its attention system and, for an imitator, its stage."""

    role: Role
    attention: AttentionConfig = Field(default_factory=AttentionConfig)
    gaze_signal: bool = Field(default=True, description="whether this agent sees where its partner looks")
    stage: Stage = Stage.SUBASSEMBLY
    vigilance: float = Field(default=0.9, gt=0.0, le=1.0, description="categorical memory match threshold (ART)")
    gaze_lead_s: float = Field(
        default=0.5,
        ge=0.0,
        le=2.0,
        description="scripted demonstrator with gaze_lead 'scripted': how long before its hand is due "
        "at a movement's goal its gaze cue moves there (an input, after Land et al. 1999: about 0.5 s)",
    )
    gaze_lead: Literal["scripted", "emergent"] = Field(
        default="scripted",
        description="scripted demonstrator: 'scripted', its gaze cue leaves the hand gaze_lead_s before "
        "the hand is due at the goal; 'emergent', the cue is the grasp site until the grasp has closed, "
        "then where the cup goes (Johansson et al. 2001), and the lead is what the task's timing makes it",
    )
    gaze_estimate: Literal["oracle", "head"] = Field(
        default="oracle",
        description="how an agent with gaze_signal reads its partner's gaze: 'oracle', the partner's "
        "attention winner (the paper's read of the simulation); 'head', the partner's eye direction "
        "while its head is in view, with gaze_noise_deg of noise, followed to the first surface",
    )
    gaze_noise_deg: float = Field(
        default=3.0,
        ge=0.0,
        le=45.0,
        description="gaze_estimate 'head': standard deviation of the perceived gaze direction, "
        "degrees per axis (people judge another's gaze to a few degrees)",
    )
    gaze_filter_s: float = Field(
        default=0.0,
        ge=0.0,
        le=5.0,
        description="gaze_estimate 'head': time constant of the observer's running average of its "
        "readings while the head stays in view, seconds (0: each tick's reading alone; an input)",
    )
    gaze_match: Literal["surface", "angle"] = Field(
        default="surface",
        description="gaze_estimate 'head': the location the perceived gaze refers to: 'surface', the first "
        "surface along it; 'angle', the visible stimulus it points at most nearly, within gaze_match_deg",
    )
    gaze_match_deg: float = Field(
        default=8.0,
        gt=0.0,
        le=45.0,
        description="gaze_match 'angle': how far the perceived gaze may pass from a stimulus it still "
        "points at, degrees (a chosen setting)",
    )
    gaze_referent: Literal["stimulus", "stack"] = Field(
        default="stimulus",
        description="what an agent with gaze_signal takes its partner's gaze point to refer to: "
        "'stimulus', the stimulus nearest the point (within 6 cm); 'stack', that stimulus or, when it is "
        "an object resting inside the rim of a larger object it sees, the outermost such object (a look "
        "at nested cups refers to the stack, which is grasped by its outer cup)",
    )
    perception: Literal["ideal", "acuity"] = Field(
        default="ideal",
        description="how the agent reads what it sees: 'ideal', every visible stimulus exactly (the paper's "
        "read of the simulation); 'acuity', position, colour and size noisier the farther from its line of "
        "sight, exact only near the fovea (see acuity)",
    )
    acuity: AcuitySpec = Field(
        default_factory=AcuitySpec, description="perception 'acuity': its parameters (ignored with 'ideal')"
    )
    link_share: float = Field(
        default=0.5,
        ge=0.0,
        le=1.0,
        description="imitator: a precedence link holds when its action got at least this share of the "
        "object gaze during it (an input: the attention-framework paper, n.d., gives no number)",
    )
    min_link_s: float = Field(
        default=0.2,
        ge=0.0,
        le=MAX_LINK_S,
        description="imitator: ...and at least this many seconds of it (an input)",
    )
    baseline: Literal["none", "size-prior", "random"] = Field(
        default="none",
        description="an imitator of a seriation that never uses what it watched: 'size-prior' nests "
        "the cups it sees by size in the canonical order (1→2, 2→3, …), 'random' in a sub-assembly "
        "order drawn at random; 'none' reproduces what it recovered",
    )
    policy: Literal["scripted"] = "scripted"


MAX_PART_S = 3600.0
"""Longest part of an episode, simulated seconds (an hour; the papers' episodes last a minute)."""

MAX_SEED = 2**63 - 1
"""Largest seed: the timeline's seed column is an int64."""


class Timing(_Strict):
    """Durations of the episode's parts (the rates are the world's: ``world.physics_hz`` and
    ``world.control_hz``)."""

    demonstration_s: float = Field(default=40.0, gt=0.0, le=MAX_PART_S, description="longest demonstration")
    imitation_s: float = Field(default=40.0, ge=0.0, le=MAX_PART_S, description="longest imitation (0: none)")
    settle_s: float = Field(default=0.75, ge=0.0, le=MAX_PART_S, description="pause between the parts")


Overrides = dict[str, Any]
DEFAULT_TASK = "seriation"


class Scenario(_Strict):
    """A scenario file, validated."""

    name: str = Field(min_length=1, pattern=NAME_PATTERN)
    description: str = ""
    world: WorldConfig = Field(default_factory=standard_scene)
    agents: dict[str, AgentSpec] = Field(min_length=1)
    task: SerializeAsAny[TaskSpec] = Field(
        description="the task: 'kind' names a registered task (gazesim.tasks); its other fields are the task's own"
    )
    timing: Timing = Field(default_factory=Timing)
    conditions: dict[str, Overrides] = Field(default_factory=lambda: {"default": Overrides()})
    default_conditions: list[str] | None = None
    layout_jitter_m: float = Field(
        default=0.004,
        ge=0.0,
        le=0.1,
        description="each seed shifts every object's starting place by up to this much (m)",
    )
    seeds: Annotated[list[Annotated[int, Field(ge=0, le=MAX_SEED)]], Field(min_length=1)] = [0]
    condition: str | None = Field(
        default=None, pattern=NAME_PATTERN, description="set in a resolved scenario: the condition applied"
    )
    seed: int | None = Field(default=None, ge=0, le=MAX_SEED, description="set in a resolved scenario")

    @field_validator("task", mode="wrap")
    @classmethod
    def _task_of_its_kind(cls, value: Any, handler: Any) -> TaskSpec:
        """The task block arrives validated by its task's own schema: the loader
        (:func:`gazesim.scenarios.validate_scenario`) looks the kind up in the registry first,
        so this schema knows no task. A task without fields of its own keeps the base
        :class:`TaskSpec` as its schema, so any instance is one the loader made."""
        if isinstance(value, TaskSpec):
            return value
        raise PydanticCustomError(
            "task_unvalidated",
            "the task block is validated by its task's own schema: load scenarios with "
            "gazesim.scenarios.validate_scenario (or load_scenario), not Scenario.model_validate",
        )

    @field_validator("conditions", "agents")
    @classmethod
    def _safe_keys(cls, value: dict[str, Any], info) -> dict[str, Any]:
        _check_names({"conditions": "condition name", "agents": "agent name"}[info.field_name], value)
        return value

    @field_validator("world")
    @classmethod
    def _safe_world_names(cls, world: WorldConfig) -> WorldConfig:
        _check_names("humanoid name", [h.name for h in world.humanoids])
        if world.wheeled_robot is not None:
            _check_names("robot name", [world.wheeled_robot.name])
        _check_names("object id", [f.id for f in world.footprints()])
        return world

    @model_validator(mode="after")
    def _consistent(self) -> Scenario:
        for cond in self.default_conditions or []:
            if cond not in self.conditions:
                raise ValueError(f"default condition '{cond}' is not among the conditions {sorted(self.conditions)}")
        bodies = [h.name for h in self.world.humanoids]
        robot = self.world.wheeled_robot.name if self.world.wheeled_robot is not None else None
        for name in self.agents:
            if name not in bodies and name != robot:
                there = f"humanoids {bodies}" if bodies else "no humanoids"
                there += f" and the wheeled robot '{robot}'" if robot else ""
                raise ValueError(
                    f"agents.{name}: no humanoid or robot of that name in the world (it has {there}); "
                    "an agent is the humanoid or robot it names"
                )
        if 1000 % self.world.control_hz:
            raise ValueError(
                f"world.control_hz={self.world.control_hz} gives a control period that is not "
                "a whole number of milliseconds (use e.g. 10, 20, 25, 40, 50 or 100)"
            )
        return self

    @property
    def demonstrator(self) -> str | None:
        """The demonstrator's name (None in a scenario without one)."""
        return next((n for n, a in self.agents.items() if a.role is Role.DEMONSTRATOR), None)

    @property
    def control_period(self) -> float:
        """Seconds per control tick."""
        return 1.0 / self.world.control_hz

    @property
    def imitators(self) -> list[str]:
        return [n for n, a in self.agents.items() if a.role is Role.IMITATOR]

    def condition_names(self) -> list[str]:
        """The conditions run when none is asked for."""
        return list(self.default_conditions or self.conditions)
