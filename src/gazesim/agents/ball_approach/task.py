"""Banjanovic-Mehmedovic et al.'s (2012) wheeled robot as a task: approaches to a red ball from many places, the
behaviour chains they produce, and the network that learns to predict a chain from where the ball is.

One episode is the whole data set: the robot approaches the ball at each ``(rho, theta)`` of
the task's positions in turn (the world is reset between approaches, the ball placed anew),
its camera tracking the ball (Pseudocode 1, :mod:`gazesim.agents.ball_approach.approach`). The gaze
timeline is the camera's tracked target (``ball`` or ``none``) with the behaviour phase
(search, align, approach, grasp, done). The summary holds each approach's actions, chain,
``(d, alpha)`` and grip; with ``train`` it also trains the networks of Table 3 on the data set
and holds the Table 2, 3 and 4 analogues beside the paper's, and the paths of figs. 7-8.

The rover's action is 0 (Pseudocode 1 decides) or 1-5, one of ``A0``…``A4`` to take at its
next behaviour step instead; its observation is the camera's last answer (RCVData 2, 8, 9),
whether it is between motions, and which approach it is on.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
from gymnasium import spaces
from pydantic import BaseModel, ConfigDict, Field

from gazesim.agents.ball_approach.approach import BallApproachController
from gazesim.agents.ball_approach.chains import ACTIONS
from gazesim.agents.ball_approach.scene import DATASET_MOTOR_ERRORS, ball_positions
from gazesim.tasks import NO_GAZE, EpisodeStreams, GazeSample, Task, TaskSpec
from gazesim.tasks.base import check_single_robot
from gazesim.tasks.registry import register_task

__all__ = ["BallApproachSpec", "BallApproachTask", "NetworkSpec"]


class NetworkSpec(BaseModel):
    """One row of Banjanovic-Mehmedovic et al.'s (2012) Table 3: hidden layers, hidden units in all, epochs, learning
    rate."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    layers: int = Field(ge=1, le=2)
    units: int = Field(ge=2, le=60)
    epochs: int = Field(ge=1, le=5000)
    learning_rate: float = Field(gt=0)


def _paper_networks() -> list[NetworkSpec]:
    from gazesim.agents.ball_approach.learning import TABLE3_CONFIGS

    return [
        NetworkSpec(layers=c.layers, units=c.units, epochs=c.epochs, learning_rate=c.learning_rate)
        for c in TABLE3_CONFIGS
    ]


class BallApproachSpec(TaskSpec):
    """The ``task:`` block of a ball-approach scenario."""

    rho_cm: list[float] = Field(default_factory=lambda: [15.0, 25.0, 35.0, 45.0, 55.0, 65.0], min_length=1)
    theta_deg: list[float] = Field(default_factory=lambda: [float(t) for t in range(10, 171, 10)], min_length=1)
    max_approach_s: float = Field(60.0, gt=0, description="simulated time limit of one approach")
    search: Literal["towards", "left"] = Field(
        "towards", description="A0 turns towards the ball's side, or always left"
    )
    turn_bias_deg: float = DATASET_MOTOR_ERRORS["turn_bias_deg"]
    turn_noise_deg: float = Field(DATASET_MOTOR_ERRORS["turn_noise_deg"], ge=0)
    drive_noise_cm: float = Field(DATASET_MOTOR_ERRORS["drive_noise_cm"], ge=0)
    train: bool = Field(True, description="train the networks on the collected chains")
    networks: list[NetworkSpec] = Field(default_factory=_paper_networks, min_length=1)

    def positions(self) -> np.ndarray:
        return ball_positions(rho_cm=self.rho_cm, theta_deg=self.theta_deg)


@register_task
class BallApproachTask(Task):
    """The wheeled robot's ball approaches (see the module docstring)."""

    kind = "ball-approach"
    Spec = BallApproachSpec
    parts = ("approaching",)
    spec: BallApproachSpec

    @classmethod
    def check_scenario(cls, scenario: Any) -> None:
        world = scenario.world
        if world.wheeled_robot is None:
            raise ValueError("world.wheeled_robot: the ball approach needs the wheeled robot")
        if world.ball is None or world.ball.surface != "floor":
            raise ValueError("world.ball: the ball approach needs a ball on the floor")
        if list(scenario.agents) != [world.wheeled_robot.name]:
            raise ValueError(f"agents: one agent, the wheeled robot '{world.wheeled_robot.name}'")
        (agent,) = scenario.agents.values()
        check_single_robot(world.wheeled_robot.name, agent)
        try:
            scenario.task.positions()
        except ValueError as exc:
            raise ValueError(f"task.{exc}") from None

    def setup(self, world: Any) -> None:
        self.world = world
        self.robot = world.wheeled_robot.name
        self.positions = self.spec.positions()
        self.hz = self.scenario.world.control_hz
        self._observation = spaces.Dict(
            {
                "track": spaces.Box(0.0, np.inf, (3,), np.float32),
                "ready": spaces.Discrete(2),
                "approach": spaces.Discrete(len(self.positions) + 1),
            }
        )
        self._action = spaces.Discrete(len(ACTIONS) + 1)

    def observation_space(self, agent: str) -> spaces.Dict:
        return self._observation

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action

    def stimuli(self, agent: str) -> tuple[str, ...]:
        assert self.scenario.world.ball is not None
        return (self.scenario.world.ball.id,)

    def state_space(self) -> spaces.Box:
        return spaces.Box(-np.inf, np.inf, (5,), np.float32)

    def max_duration_s(self) -> float:
        return len(self.positions) * self.spec.max_approach_s

    def check_action(self, agent: str, action: Any) -> None:
        from gazesim.spaces import ActionError

        if agent != self.robot or isinstance(action, bool) or not self._action.contains(action):
            raise ActionError(
                f"agent {agent!r}: action {action!r} is outside {self._action} "
                "(0 lets Pseudocode 1 decide; k = take action A(k-1))"
            )

    # one episode ------------------------------------------------------------------------------

    def initialize_episode(self, world: Any, streams: EpisodeStreams) -> None:
        self.rngs = streams.layout.spawn(len(self.positions))
        self.results: list[dict[str, Any]] = []
        self.index = 0
        self.elapsed = 0.0
        self.gaze = NO_GAZE
        self.phase_label = "search"
        self.finished = False
        self.gripped_now = False
        self._start(world)

    def _start(self, world: Any) -> None:
        """Put the ball at the next position and start an approach."""
        if self.index > 0:
            world.reset()
        rho, theta = self.positions[self.index]
        pos, yaw = world.wheeled_robot.pose()
        a = yaw + math.radians(theta - 90.0)
        assert self.scenario.world.ball is not None
        ball = world.position(self.scenario.world.ball.id)
        ball[:2] = pos[:2] + rho / 100.0 * np.array([math.cos(a), math.sin(a)])
        world.place(self.scenario.world.ball.id, ball)
        spec = self.spec
        self.controller = BallApproachController(
            ball_id=self.scenario.world.ball.id,
            search=spec.search,
            turn_bias_deg=spec.turn_bias_deg,
            turn_noise_deg=spec.turn_noise_deg,
            drive_noise_cm=spec.drive_noise_cm,
        )
        self.controller.reset(world, self.rngs[self.index])
        self.elapsed = 0.0

    def before_step(self, world: Any, actions: Mapping[str, Any], t: float) -> None:
        choice = int(actions.get(self.robot, 0) or 0)
        if choice > 0 and not self.finished:
            self.controller.next_action = ACTIONS[choice - 1]

    def after_step(self, world: Any, t: float) -> None:
        self.gripped_now = False
        if self.finished:
            return
        record = self.controller.step(world, t)
        self.phase_label = record.phase
        self.gaze = GazeSample(record.target, record.kind, float(record.saliency), record.point)
        self.elapsed += 1.0 / self.hz
        if self.controller.done or self.elapsed >= self.spec.max_approach_s:
            rho, theta = self.positions[self.index]
            result = self.controller.results()
            result.update(rho_cm=float(rho), theta_deg=float(theta))
            self.results.append(result)
            self.gripped_now = bool(result["gripped"])
            self.index += 1
            if self.index < len(self.positions):
                self._start(world)
            else:
                self.finished = True

    def attend(self, world: Any, t: float) -> dict[str, GazeSample]:
        return {self.robot: self.gaze}

    def phase(self) -> str:
        return self.phase_label

    def observation(self, world: Any, agent: str) -> dict[str, Any]:
        track = self.controller.track
        packet = [track.mx, track.pixels, track.confidence] if track is not None else [0.0, 0.0, 0.0]
        return {
            "track": np.array(packet, np.float32),
            "ready": int(not world.wheeled_robot.busy),
            "approach": min(self.index, len(self.positions)),
        }

    def reward(self, agent: str) -> float:
        """1 when an approach ends with the ball in the gripper."""
        return 1.0 if self.gripped_now else 0.0

    def termination(self) -> bool:
        return self.finished

    def info(self, world: Any, agent: str, t: float) -> dict[str, Any]:
        return {
            "t": t,
            "phase": self.phase_label,
            "part": 0,
            "approach": self.index,
            "actions": list(self.controller.actions) if not self.finished else [],
        }

    def state(self, world: Any) -> np.ndarray:
        pos, yaw = world.wheeled_robot.pose()
        assert self.scenario.world.ball is not None
        ball = world.position(self.scenario.world.ball.id)
        return np.array([pos[0], pos[1], yaw, ball[0], ball[1]], np.float32)

    # after the episode ------------------------------------------------------------------------

    def outcome(self, world: Any) -> dict[str, Any]:
        return {"approaches": [_json(r) for r in self.results]}

    def summarise(self, record: Any, reports: Mapping[str, Any]) -> dict[str, Any]:
        from gazesim.agents.ball_approach.results import summarise

        return summarise(self, record)

    def headline(self, summary: Mapping[str, Any]) -> str:
        o = summary["outcome"]
        text = f"{o['gripped']} of {o['approaches']} balls gripped"
        if o.get("best_rms") is not None:
            text += f"; test RMS {o['best_rms']:.2f} of the network chosen on validation (paper's best 3.63)"
        return text

    def scripted_policies(self, env: Any) -> dict[str, Any]:
        return {self.robot: _Pseudocode1()}

    def scene(self, world: Any):
        cfg = self.scenario.world
        robot = cfg.wheeled_robot
        assert cfg.ball is not None and robot is not None
        moving: list[dict[str, Any]] = [
            {"id": cfg.ball.id, "shape": "sphere", "size": [cfg.ball.radius], "colour": list(cfg.ball.colour)},
            {"id": robot.name, "shape": "box", "size": list(robot.chassis), "colour": list(robot.colour)},
        ]
        for body in moving:
            body["moves"] = True
        return [], moving

    def scene_frame(self, world: Any, objects: tuple[str, ...], others: tuple[str, ...]):
        points = [world.position(o) for o in objects]
        pos, _ = world.wheeled_robot.pose()
        points += [pos for _ in others]
        quats = np.array([world.orientation(o) for o in objects])
        camera = np.asarray(pos, float)
        saliency = np.array([self.gaze.saliency])
        return np.array(points), quats, {self.robot: camera}, {self.robot: saliency}


class _Pseudocode1:
    """The scripted rover: lets the task's controller decide every step (action 0)."""

    def reset(self, rng: np.random.Generator | None = None) -> None:
        pass

    def act(self, observation: Any, info: Any) -> int:
        return 0


def _json(result: dict[str, Any]) -> dict[str, Any]:
    """A controller's results without the per-measurement log (kept small for summary.json)."""
    out = {k: v for k, v in result.items() if k != "tracks"}
    for key in ("d_cm", "alpha_deg", "t_end"):
        if isinstance(out.get(key), float) and not math.isfinite(out[key]):
            out[key] = None
    return out
