"""One episode of a scenario: the world, every agent's attention and motors, the task, the log.

:class:`Episode` is the loop that :mod:`gazesim.env` exposes through PettingZoo. An episode has
three parts: the demonstration (the demonstrator acts out the task program), a short settling
pause, and the imitation (the objects are put back into their starting arrangement, mirrored to
the imitator's side, and the first imitator reproduces what it saw). Every control tick every
agent perceives and attends, and one timeline row per agent is kept.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

from gazesim.agents.motor import MotorController, MotorSchema, MotorStatus
from gazesim.agents.tasks import TaskProgram, arrangement, container_of, nested_in_order, structure_of
from gazesim.attention import AttentionSystem, Fixation, Stimuli, TopDown
from gazesim.scenarios import Role, Scenario
from gazesim.spaces import SCHEMAS, AgentSpaces, build_spaces
from gazesim.world import World

__all__ = ["Episode", "Part", "TIMELINE_COLUMNS"]

TIMELINE_COLUMNS = (
    "run_id", "scenario", "condition", "seed", "step", "t", "agent", "target",
    "target_kind", "phase", "saliency", "gaze_x", "gaze_y", "gaze_z",
)
_KIND_NAMES = ("object", "hand", "agent", "location")
GAZE_MATCH_RADIUS = 0.06  # m: the partner's gaze point refers to a stimulus this close
UTTERANCE_CUE_S = 1.5  # s: how long a named object stays a verbal top-down cue


class Part(IntEnum):
    DEMONSTRATION = 0
    SETTLING = 1
    IMITATION = 2


@dataclass
class AgentState:
    """What the episode keeps per agent between ticks."""

    attention: AttentionSystem
    motor: MotorController
    spaces: AgentSpaces
    partner: str | None
    gaze_signal: bool
    own_hands: bool = False
    status: Any = None
    percept: dict[str, np.ndarray] = field(default_factory=dict)
    fixation: Fixation | None = None
    cue: int | None = None
    command: tuple | None = None
    new_events: list[tuple] = field(default_factory=list)
    actions: list[dict[str, Any]] = field(default_factory=list)
    failed_grasps: int = 0
    place_target: str | None = None
    seen_events: int = 0


class Episode:
    """The simulation loop of one resolved scenario (see module docstring)."""

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.world = World(scenario.world)
        self.demonstrator = scenario.demonstrator
        imitators = scenario.imitators
        self.reproducer = imitators[0] if imitators else None
        self.objects = tuple(self.world.object_ids)
        self.task = TaskProgram(scenario.task, self.demonstrator)
        self.hz = scenario.world.control_hz
        self.agents: dict[str, AgentState] = {}
        for name, spec in scenario.agents.items():
            partner = self.demonstrator if spec.role is Role.IMITATOR else self.reproducer
            own_hands = spec.role is Role.DEMONSTRATOR  # it watches its own acting hand
            ids = self.world.stimulus_ids(name, include_own_hands=own_hands)
            n_joints = len(self.world.humanoid(name).joint_state())
            self.agents[name] = AgentState(
                attention=AttentionSystem(spec.attention),
                motor=MotorController(self.world, name),
                spaces=build_spaces(ids, self.objects, n_joints, len(scenario.task.steps)),
                partner=partner,
                gaze_signal=spec.gaze_signal and partner is not None,
                own_hands=own_hands,
            )
        self._base_layout = {o: self.world.position(o).copy() for o in self.objects}
        self._start_layout = dict(self._base_layout)
        self.rows: list[tuple] = []

    def spaces(self, agent: str) -> AgentSpaces:
        return self.agents[agent].spaces

    # lifecycle -------------------------------------------------------------------------------

    def reset(self, seed: int) -> None:
        """Restore the initial layout; every agent's randomness from ``seed`` (SeedSequence)."""
        self.seed = seed
        root = np.random.SeedSequence(seed)
        layout_stream, *streams = root.spawn(1 + 2 * len(self.agents))
        self.world.reset()
        self._jitter_layout(np.random.default_rng(layout_stream))
        self._policy_rngs = {name: np.random.default_rng(streams[2 * i + 1]) for i, name in enumerate(self.agents)}
        for (name, state), stream in zip(self.agents.items(), streams[::2]):
            spec = self.scenario.agents[name]
            state.attention = AttentionSystem(spec.attention, rng=np.random.default_rng(stream))
            state.motor = MotorController(self.world, name)
            state.fixation, state.cue, state.command = None, None, None
            state.status = MotorStatus.DONE
            state.new_events, state.actions, state.failed_grasps = [], [], 0
            state.place_target, state.seen_events = None, 0
        self.task.reset(self.world)
        self.rest_eyes = {name: self.world.humanoid(name).eye_pose()[0].copy() for name in self.agents}
        self.tick = 0
        self.part = Part.DEMONSTRATION
        self.finished = False
        self.part_started = 0.0
        self.finish_requested = False
        self.utterances: list[tuple[float, str, str]] = []
        self.demonstration: dict[str, Any] = {}
        self.layouts: dict[str, dict[str, np.ndarray]] = {"start": dict(self._start_layout)}
        self.rows = []
        self.run_id = f"{self.scenario.name}-{self.scenario.condition}-s{seed}"
        self._attend()

    def _jitter_layout(self, rng: np.random.Generator) -> None:
        """Shift each object's start by up to ``layout_jitter_m`` (the seed's only effect on
        the scene); the shifted layout is the one the imitation restores, mirrored."""
        jitter = self.scenario.layout_jitter_m
        for obj in self.objects:
            position = self._base_layout[obj].copy()
            if jitter > 0:
                position[:2] += rng.uniform(-jitter, jitter, size=2)
                self.world.place(obj, position)
            self._start_layout[obj] = position

    def policy_rng(self, agent: str) -> np.random.Generator:
        """The agent's policy stream, spawned from the episode seed."""
        return self._policy_rngs[agent]

    @property
    def t(self) -> float:
        return self.tick / self.hz

    def close(self) -> None:
        self.world.close()

    # one control tick ------------------------------------------------------------------------

    def step(self, actions: dict[str, Any]) -> None:
        for name, action in actions.items():
            if action is not None:
                self._apply(name, action)
        for name, state in self.agents.items():
            before, state.status = state.status, state.motor.update(self.t)
            if before is MotorStatus.RUNNING and state.status is MotorStatus.FAILED and state.motor.current[0] is MotorSchema.GRASP:
                state.failed_grasps += 1
            self._collect_events(state)
        self.world.step_physics(self.scenario.world.substeps)
        self.tick += 1
        self._advance_parts()
        self._attend()

    def _apply(self, name: str, action: dict[str, Any]) -> None:
        state = self.agents[name]
        look = int(action.get("look", 0))
        state.cue = look - 1 if look > 0 else None
        said = int(action.get("say", 0))
        if said > 0:
            self.utterances.append((self.t, name, self.objects[said - 1]))
        if name == self.reproducer and self.part is Part.IMITATION and int(action.get("finish", 0)):
            self.finish_requested = True
        command = self._command(action)
        if command != state.command:
            state.command = command
            schema, hand, target, point = command
            if schema is MotorSchema.PLACE_INTO:
                state.place_target = target
            if schema in (MotorSchema.PUSH, MotorSchema.HIT):
                direction = np.array(point) if point is not None and np.hypot(*point) > 1e-6 else None
                state.motor.command(schema, hand=hand, target=target, direction=direction)
            else:
                goal = target if target is not None else (np.array(point) if point is not None else None)
                state.motor.command(schema, hand=hand, target=goal)
            state.status = MotorStatus.RUNNING

    def _command(self, action: dict[str, Any]) -> tuple:
        schema = SCHEMAS[int(action.get("schema", 0))]
        hand = ("left", "right")[int(action.get("hand", 1))]
        target_index = int(action.get("target", 0))
        target = self.objects[target_index - 1] if target_index > 0 else None
        unit = np.asarray(action.get("point", (0.0, 0.0)), dtype=float)
        point: tuple[float, ...] | None = None
        if schema in (MotorSchema.PUSH, MotorSchema.HIT):
            point = (float(unit[0]), float(unit[1]))  # a direction
        elif target is None and schema in (MotorSchema.TRANSPORT, MotorSchema.PLACE_INTO):
            point = self._table_point(unit)
        return schema, hand, target, point

    def _table_point(self, unit_xy: np.ndarray) -> tuple[float, float, float]:
        """A point in [-1, 1]² scaled to the table top, on its surface."""
        hx, hy = self.scenario.world.table.half_extents
        return (float(unit_xy[0] * hx), float(unit_xy[1] * hy), float(self.world.table_top))

    def _collect_events(self, state: AgentState) -> None:
        events = state.motor.events
        state.new_events = list(events[state.seen_events:])
        state.seen_events = len(events)
        for _t, kind, _hand, obj in state.new_events:
            if kind == "grasp" and obj is not None:
                state.actions.append({"acting": obj, "structure": structure_of(self.world, obj), "target": None})
            elif kind == "release" and obj is not None and state.actions:
                # the cup it was placed into (what the agent did), else where it came to lie
                state.actions[-1]["target"] = state.place_target or container_of(self.world, obj)
                state.place_target = None

    # parts of the episode --------------------------------------------------------------------

    def _holding(self, agent: str) -> set[str]:
        humanoid = self.world.humanoid(agent)
        return {h for h in (humanoid.holding("left"), humanoid.holding("right")) if h}

    def _advance_parts(self) -> None:
        timing = self.scenario.timing
        elapsed = self.t - self.part_started
        if self.part is Part.DEMONSTRATION:
            said = {obj: t for t, who, obj in self.utterances if who == self.demonstrator}
            self.task.update(self.world, holding=self._holding(self.demonstrator), said=said, t=self.t)
            if self.task.done or elapsed >= timing.demonstration_s:
                self.demonstration = {
                    "completed": self.task.done,
                    "duration_s": self.t,
                    "steps_done": self.task.index,
                    "nested_in_order": nested_in_order(self.world, self.task.cups or None),
                    "arrangement": arrangement(self.world),
                }
                self.layouts["demonstration_end"] = self._positions()
                self._enter(Part.SETTLING)
        elif self.part is Part.SETTLING and elapsed >= timing.settle_s:
            if self.reproducer is not None and timing.imitation_s > 0:
                self._restore_layout_mirrored()
                self.layouts["imitation_start"] = self._positions()
                self._enter(Part.IMITATION)
            else:
                self.finished = True
        elif self.part is Part.IMITATION:
            if self.finish_requested or elapsed >= timing.imitation_s:
                self.finished = True

    def _positions(self) -> dict[str, np.ndarray]:
        return {o: self.world.position(o).copy() for o in self.objects}

    def _enter(self, part: Part) -> None:
        self.part = part
        self.part_started = self.t

    def _restore_layout_mirrored(self) -> None:
        for hand in ("left", "right"):
            self.world.humanoid(self.demonstrator).release(hand)
        for obj, position in self._start_layout.items():
            self.world.place(obj, np.array([-position[0], position[1], position[2]]))

    def phase(self) -> str:
        if self.part is Part.DEMONSTRATION:
            return self.task.phase(self.agents[self.demonstrator].motor.current[0].name.lower())
        if self.part is Part.SETTLING:
            return "settle"
        schema, target = self.agents[self.reproducer].motor.current
        label = schema.name.lower() + (f" {target}" if isinstance(target, str) else "")
        return f"imitation: {label}"

    # perception and attention ----------------------------------------------------------------

    def _top_down(self, name: str, state: AgentState, ids: tuple[str, ...], positions: np.ndarray) -> TopDown:
        gaze_index = None
        if state.gaze_signal:
            partner_fix = self.agents[state.partner].fixation
            if partner_fix is not None and partner_fix.index >= 0:
                gaze_index = _nearest(positions, np.asarray(partner_fix.point), GAZE_MATCH_RADIUS)
        named = None
        for t, who, obj in reversed(self.utterances):
            if who != name and self.t - t <= UTTERANCE_CUE_S and obj in ids:
                named = ids.index(obj)
                break
        cue = (state.cue,) if state.cue is not None else ()
        return TopDown(gaze_index=gaze_index, named_index=named, task_indices=cue)

    def _attend(self) -> None:
        phase = self.phase()
        scenario = self.scenario
        fixations: dict[str, Fixation] = {}
        for name, state in self.agents.items():
            percept = self.world.perceive(name, include_own_hands=state.own_hands)
            state.percept = percept
            stimuli = Stimuli(**{k: percept[k] for k in Stimuli.FIELDS})
            fix = state.attention.step(stimuli, self.t, top_down=self._top_down(name, state, stimuli.ids, stimuli.positions))
            fixations[name] = fix
            if fix.index >= 0:
                self.world.humanoid(name).look_at(np.asarray(fix.point))
            gaze = fix.point if fix.index >= 0 else (np.nan, np.nan, np.nan)
            kind = _KIND_NAMES[int(stimuli.kinds[fix.index])] if fix.index >= 0 else "none"
            self.rows.append((
                self.run_id, scenario.name, scenario.condition, self.seed, self.tick, self.t,
                name, fix.target, kind, phase, float(fix.saliency),
                float(gaze[0]), float(gaze[1]), float(gaze[2]),
            ))
        for name, fix in fixations.items():  # partners read the previous tick's gaze
            self.agents[name].fixation = fix

    # what agents receive ---------------------------------------------------------------------

    def observe(self, name: str) -> dict[str, Any]:
        state = self.agents[name]
        p = state.percept
        humanoid = self.world.humanoid(name)
        fix = state.fixation
        partner_gaze = np.zeros(3, np.float32)
        available = 0
        if state.gaze_signal:
            partner_fix = self.agents[state.partner].fixation
            if partner_fix is not None and partner_fix.index >= 0:
                partner_gaze = np.asarray(partner_fix.point, np.float32)
                available = 1
        saliency = np.clip(fix.saliencies, 0.0, 1.0) if fix is not None else np.zeros(len(p["ids"]))
        return {
            "positions": p["positions"].astype(np.float32),
            "velocities": p["velocities"].astype(np.float32),
            "colours": p["colours"].astype(np.float32),
            "context_colours": p["context_colours"].astype(np.float32),
            "sizes": p["sizes"].astype(np.float32),
            "kinds": p["kinds"].astype(np.int64),
            "visible": p["visible"].astype(np.int8),
            "saliency": saliency.astype(np.float32),
            "fixation": int(fix.index + 1) if fix is not None else 0,
            "joints": humanoid.joint_state().astype(np.float32),
            "hands": np.stack([humanoid.hand_position("left"), humanoid.hand_position("right")]).astype(np.float32),
            "partner_gaze": partner_gaze,
            "partner_gaze_available": available,
            "part": int(self.part),
            "task_step": min(self.task.index, len(self.task.steps)),
        }

    def reward(self, name: str) -> float:
        """Joint attention: an imitator earns one control period for every tick of the
        demonstration in which it attends the demonstrator's target."""
        if name == self.demonstrator or self.part is not Part.DEMONSTRATION:
            return 0.0
        mine, theirs = self.agents[name].fixation, self.agents[self.demonstrator].fixation
        if mine is None or theirs is None or mine.index < 0:
            return 0.0
        return 1.0 / self.hz if mine.target == theirs.target else 0.0

    def info(self, name: str) -> dict[str, Any]:
        state = self.agents[name]
        schema, target = state.motor.current
        ends_at = state.motor.ends_at
        remaining = (ends_at - self.t) if ends_at is not None else state.motor.duration
        status = state.status
        return {
            "t": self.t,
            "phase": self.phase(),
            "part": int(self.part),
            "fixation": state.fixation.target if state.fixation is not None else "none",
            "motor": {
                "schema": schema.name.lower(),
                "target": target if isinstance(target, str) else None,
                "status": status.name.lower(),
                "remaining": max(float(remaining), 0.0),
                "hand": state.command[1] if state.command is not None else None,
            },
            "events": [(float(t), k, h, o) for t, k, h, o in state.new_events],
            "utterances": [(float(t), w, o) for t, w, o in self.utterances if self.t - t < 1.0 / self.hz + 1e-9],
        }

    def state(self) -> np.ndarray:
        return np.concatenate([self.world.position(o) for o in self.objects]).astype(np.float32)

    def log_live(self, stream: Any) -> None:
        """Stream this tick's gaze targets and rays to a live rerun viewer."""
        import rerun as rr

        stream.set_time("sim_time", duration=self.t)
        for name, state in self.agents.items():
            fix = state.fixation
            if fix is not None and fix.index >= 0:
                eye = self.world.humanoid(name).eye_pose()[0]
                stream.log(f"agents/{name}/gaze", rr.Arrows3D(origins=[eye], vectors=[np.asarray(fix.point) - eye]))
                stream.log(f"attention/{name}/target", rr.TextLog(fix.target))


def _nearest(positions: np.ndarray, point: np.ndarray, radius: float) -> int | None:
    if len(positions) == 0:
        return None
    distances = np.linalg.norm(positions - point, axis=1)
    best = int(np.argmin(distances))
    return best if distances[best] <= radius else None
