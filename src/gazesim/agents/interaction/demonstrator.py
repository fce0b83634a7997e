"""The demonstrator: acts out the task program with motor schemas; its gaze leads its hand.

The attention-framework paper (n.d.), section 5: "during the seriation of two objects, the teacher gazes successively
the acting hand, the acting cup, the hand manipulating the cup and the target cup". The policy never
scripts a look: it gives its own attention system a top-down task cue (the ``look`` action) and
lets saliency, winner-take-all and inhibition of return decide. Where the cue goes is one of
two rules (the agent's ``gaze_lead``):

- ``scripted``: the cue moves from the moving hand to the goal of the movement ``lead_s``
  before the hand is due there — a lead given as an input, after human eye–hand coordination
  (gaze leads manipulation by about half a second, Land, Mennie & Rusted 1999).
- ``emergent``: the cue is what the current movement needs the eyes for, with no time in it:
  the grasp site while the hand reaches and closes on it, and, once the grasp has closed, the
  place the cup goes to, for the whole transport and the placing (gaze goes to the grasp site
  ahead of the hand, stays until the grasp is done, then leaves for the target before the hand
  gets there; Johansson, Westling, Bäckström & Flanagan 2001). The hand is never cued: it is
  looked at when its own saliency wins. The lead is then the time the hand still needs after
  the eyes have left for the goal — the transport's own duration, which depends on the
  distance — and the run's summary measures it (``demonstrator_gaze_lead``).
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from gazesim.scenarios.schema import TaskStep
from gazesim.spaces import AgentSpaces, Command, MotorSchema, Part, encode_command, noop_action

__all__ = ["Command", "DemonstratorPolicy", "PlanExecutor", "action", "nearer_hand", "plan_step"]


def action(
    spaces: AgentSpaces,
    command: Command | None = None,
    *,
    look: str | None = None,
    say: str | None = None,
    finish: bool = False,
    table_half: tuple[float, float] = (1.0, 1.0),
) -> dict[str, Any]:
    """Encode a command, a look cue and an utterance as the env's action mapping (an idle
    action without cue or utterance is :func:`~gazesim.spaces.noop_action`, ``finish`` set)."""
    if (command is None or command is _IDLE) and look is None and say is None:
        idle = noop_action()
        idle["finish"] = int(finish)
        return idle
    return encode_command(spaces, command or _IDLE, look=look, say=say, finish=finish, table_half=table_half)


_IDLE = Command()  # commands are frozen: one instance serves every idle action


def plan_step(step: TaskStep, hand: str) -> list[Command]:
    """The motor schemas that act out one task step."""
    if step.action == "place-into":
        return [
            Command(MotorSchema.REACH, step.object, hand),
            Command(MotorSchema.GRASP, step.object, hand),
            Command(MotorSchema.TRANSPORT, step.target, hand),
            Command(MotorSchema.PLACE_INTO, step.target, hand),
            Command(MotorSchema.RELEASE, None, hand),
        ]
    if step.action == "move":
        return [
            Command(MotorSchema.REACH, step.object, hand),
            Command(MotorSchema.GRASP, step.object, hand),
            Command(MotorSchema.TRANSPORT, None, hand, point=step.to),
            Command(MotorSchema.PLACE_INTO, None, hand, point=step.to),
            Command(MotorSchema.RELEASE, None, hand),
        ]
    if step.action in ("push", "hit"):
        schema = MotorSchema.PUSH if step.action == "push" else MotorSchema.HIT
        return [Command(schema, step.object, hand, point=step.direction)]
    return [Command(MotorSchema.IDLE, step.object, hand)]  # say: the utterance is the action


class PlanExecutor:
    """Runs a list of motor commands one after another, with the eye leading the hand.

    The next command starts when the motor controller reports the current one done. With
    ``lead="scripted"`` the ``look`` cue is the acting hand while it travels and the movement's
    goal once the hand is due there within ``lead_s``; a grasp or a placing keeps the cue on its
    object. With ``lead="emergent"`` it is the movement's goal from the movement's start (the
    grasp site for the reach and the grasp, the target for the transport and the placing), and
    ``lead_s`` is not used.
    """

    def __init__(
        self,
        name: str,
        spaces: AgentSpaces,
        *,
        table_half: tuple[float, float],
        lead_s: float,
        lead: str = "scripted",
    ) -> None:
        if lead_s < 0:
            raise ValueError(f"lead_s={lead_s}: expected a non-negative time")
        if lead not in ("scripted", "emergent"):
            raise ValueError(f"lead={lead!r}: expected 'scripted' or 'emergent'")
        self.name, self.spaces, self.table_half, self.lead_s = name, spaces, table_half, lead_s
        self.lead = lead
        self.plan: list[Command] = []
        self.k = 0

    def start(self, plan: list[Command]) -> None:
        self.plan, self.k = list(plan), 0

    @property
    def done(self) -> bool:
        return self.k >= len(self.plan)

    def act(self, info: dict[str, Any], *, say: str | None = None) -> dict[str, Any]:
        motor = info["motor"]
        if (
            not self.done
            and motor["status"] in ("done", "failed")
            and motor["schema"] == self.plan[self.k].schema.value
        ):
            if motor["status"] == "failed":
                self.k = len(self.plan)  # give up the rest of this plan
            else:
                self.k += 1
        if self.done:
            last = self.plan[-1] if self.plan else Command(MotorSchema.IDLE)
            return action(
                self.spaces,
                Command(MotorSchema.IDLE, hand=last.hand),
                look=self.goal,
                say=say,
                table_half=self.table_half,
            )
        command = self.plan[self.k]
        return action(self.spaces, command, look=self._cue(command, motor), say=say, table_half=self.table_half)

    @property
    def goal(self) -> str | None:
        """The object the whole plan ends at (the target cup, or the acted-on object)."""
        for command in reversed(self.plan):
            if command.target is not None:
                return command.target
        return None

    @property
    def acting(self) -> str | None:
        return self.plan[0].target if self.plan else None

    def _cue(self, command: Command, motor: dict[str, Any]) -> str | None:
        if self.lead == "emergent":
            if command.schema in (MotorSchema.REACH, MotorSchema.GRASP):
                return command.target or self.acting  # the grasp site, until the grasp has closed
            return command.target or self.goal  # then where the cup goes
        hand_id = f"{self.name}.hand.{command.hand}"
        travelling = motor["status"] == "running" and motor.get("remaining", 0.0) > self.lead_s
        if command.schema in (MotorSchema.REACH, MotorSchema.TRANSPORT):
            return hand_id if travelling else (command.target or self.goal)
        if command.schema in (MotorSchema.PLACE_INTO, MotorSchema.RELEASE):
            return self.goal
        return command.target or self.acting


def nearer_hand(obs: dict[str, Any], spaces: AgentSpaces, obj: str) -> str:
    """The hand nearer the object (``obs["hands"]`` is left, right)."""
    position = obs["positions"][spaces.stimuli.index(obj)]
    distances = np.linalg.norm(obs["hands"] - position, axis=1)
    return "left" if distances[0] < distances[1] else "right"


class DemonstratorPolicy:
    """Scripted demonstrator: the task program's steps, acted out one schema at a time.

    Parameters
    ----------
    name
        The agent's name (its hands are ``<name>.hand.left`` / ``.right``).
    steps
        The task program.
    spaces
        The agent's spaces (to encode actions).
    table_half
        Half extents of the table top (to encode table points).
    lead_s
        ``lead="scripted"``: how long before the hand is due at a movement's goal the gaze cue
        moves there.
    lead
        ``scripted`` or ``emergent`` (see the module notes).
    """

    def __init__(
        self,
        name: str,
        steps: list[TaskStep],
        spaces: AgentSpaces,
        *,
        table_half: tuple[float, float],
        lead_s: float = 0.5,
        lead: str = "scripted",
    ) -> None:
        self.name = name
        self.steps = steps
        self.spaces = spaces
        self.executor = PlanExecutor(name, spaces, table_half=table_half, lead_s=lead_s, lead=lead)
        self.reset()

    def reset(self, rng: np.random.Generator | None = None) -> None:
        self._step = -1
        self._said = False
        self._last_step: tuple[dict[str, Any], TaskStep] | None = None

    def _validated(self, data: dict[str, Any]) -> TaskStep:
        """``info["step"]`` as a TaskStep (validated again only when it changes)."""
        if self._last_step is None or self._last_step[0] != data:
            self._last_step = (copy.deepcopy(data), TaskStep.model_validate(data))
        return self._last_step[1]

    def act(self, obs: dict[str, Any], info: dict[str, Any]) -> dict[str, Any]:
        step_index = int(obs["task_step"])
        if int(obs["part"]) != Part.DEMONSTRATION or step_index >= len(self.steps):
            return action(self.spaces, table_half=self.executor.table_half)
        # the episode's own order of the steps (a scenario may shuffle them), else the program's
        step = self._validated(info["step"]) if info.get("step") else self.steps[step_index]
        if step_index != self._step:
            self._step, self._said = step_index, False
            self.executor.start(plan_step(step, nearer_hand(obs, self.spaces, step.object)))
        say = None
        if step.action == "say" and not self._said:
            say, self._said = step.object, True
        return self.executor.act(info, say=say)
