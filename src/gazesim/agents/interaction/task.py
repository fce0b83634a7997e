"""The demonstrator–imitator interaction of the attention-framework paper (n.d.), as tasks: ``seriation``,
``translation``, ``push-hit`` and ``describe``.

An episode has three parts: the demonstration (the demonstrator acts out the task program),
a short settling pause, and the imitation (the objects are put back into their starting
arrangement, mirrored to the imitator's side, and the first imitator reproduces what it saw).
Every control tick every agent perceives and attends (:mod:`.looking`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, cast

import numpy as np
from gymnasium import spaces

from gazesim.agents.interaction import results
from gazesim.agents.interaction.acuity import FovealMemory, perceive_with_acuity
from gazesim.agents.interaction.gaze_reading import GazeSmoothing, partner_gaze_ray, pointed_at, read_partner_gaze
from gazesim.agents.interaction.looking import AgentState, gaze_sample, top_down
from gazesim.agents.interaction.program import (
    TaskProgram,
    arrangement,
    container_of,
    is_seriation_chain,
    nested_in_order,
    structure_of,
    subassembly_orders,
)
from gazesim.agents.interaction.spec import InteractionSpec
from gazesim.agents.motor import MotorController, MotorStatus
from gazesim.attention import AttentionSystem, Stimuli
from gazesim.scenarios.schema import Role
from gazesim.spaces import MIN_DIRECTION, AgentAction, MotorSchema, Part, build_spaces, decode_action, noop_action
from gazesim.tasks import EpisodeStreams, GazeSample, Task
from gazesim.tasks.registry import register_task
from gazesim.tasks.scene import scene_bodies, scene_frame

STATE_BOUND = 5.0  # m: the state's positions are clipped to this box (a fallen object stays inside)

__all__ = ["DescribeTask", "InteractionTask", "PushHitTask", "SeriationTask", "TranslationTask"]


class InteractionTask(Task):
    """A demonstrator, one or more imitators, and the demonstrator's task program."""

    Spec = InteractionSpec
    parts = ("demonstration", "settling", "imitation")
    spec: InteractionSpec

    @classmethod
    def check_scenario(cls, scenario: Any) -> None:
        humanoids = [h.name for h in scenario.world.humanoids]
        for name, spec in scenario.agents.items():
            if name not in humanoids:
                raise ValueError(f"agent '{name}' has no humanoid in world.humanoids (have {humanoids})")
            if spec.role not in (Role.DEMONSTRATOR, Role.IMITATOR):
                raise ValueError(
                    f"agents.{name}.role: a '{cls.kind}' task has demonstrators and imitators, not '{spec.role.value}'"
                )
        roles = [a.role for a in scenario.agents.values()]
        if roles.count(Role.DEMONSTRATOR) != 1:
            raise ValueError("exactly one agent must have role 'demonstrator'")
        known = {f.id for f in scenario.world.footprints()}
        for i, step in enumerate(scenario.task.steps):
            for ref in (step.object, step.target):
                if ref is not None and ref not in known:
                    raise ValueError(f"task.steps.{i}: unknown object '{ref}' (known: {sorted(known)})")
        if scenario.task.shuffle_steps and cls.kind == "seriation":
            raise ValueError("task.shuffle_steps: a seriation's steps build on each other and keep their order")
        if scenario.task.draw_program and not (cls.kind == "seriation" and is_seriation_chain(scenario.task.steps)):
            raise ValueError(
                "task.draw_program: needs a seriation whose steps are a chain of cups into the next larger "
                "(cup1→cup2, cup2→cup3, …)"
            )
        for name, spec in scenario.agents.items():
            if spec.baseline != "none" and (spec.role is not Role.IMITATOR or cls.kind != "seriation"):
                raise ValueError(f"agents.{name}.baseline: only an imitator of a seriation has a baseline")
            if spec.baseline == "random" and not is_seriation_chain(scenario.task.steps):
                raise ValueError(
                    f"agents.{name}.baseline: 'random' draws an order of a chain of steps (cup1→cup2, cup2→cup3, …)"
                )
        _check_layout_variation(scenario)

    # construction ---------------------------------------------------------------------------

    def setup(self, world: Any) -> None:
        scenario = self.scenario
        self.world = world
        demonstrator = scenario.demonstrator
        assert demonstrator is not None
        self.demonstrator = demonstrator
        imitators = scenario.imitators
        self.reproducer = imitators[0] if imitators else None
        self.objects = tuple(world.object_ids)
        self.program = TaskProgram(scenario.task, self.demonstrator)
        self.hz = scenario.world.control_hz
        self.table_half = scenario.world.table.half_extents
        self.agents: dict[str, AgentState] = {}
        for name, spec in scenario.agents.items():
            partner = self.demonstrator if spec.role is Role.IMITATOR else self.reproducer
            own_hands = spec.role is Role.DEMONSTRATOR  # it watches its own acting hand
            ids = world.stimulus_ids(name, include_own_hands=own_hands)
            n_joints = len(world.humanoid(name).joint_state())
            self.agents[name] = AgentState(
                attention=AttentionSystem(spec.attention),
                motor=MotorController(world, name),
                spaces=build_spaces(ids, self.objects, n_joints, len(cast(InteractionSpec, scenario.task).steps)),
                partner=partner,
                gaze_signal=spec.gaze_signal and partner is not None,
                own_hands=own_hands,
                gaze_estimate=spec.gaze_estimate,
                gaze_noise_deg=spec.gaze_noise_deg,
                gaze_filter_s=spec.gaze_filter_s,
                gaze_match=spec.gaze_match,
                gaze_match_deg=spec.gaze_match_deg,
                gaze_referent=spec.gaze_referent,
                acuity=spec.acuity if spec.perception == "acuity" else None,
            )
        self._scene_layout = {o: world.position(o).copy() for o in self.objects}
        self._base_layout = dict(self._scene_layout)
        self._start_layout = dict(self._base_layout)
        n_points = len(self.objects) + 2 * len(self.agents)
        self._state_space = spaces.Box(-STATE_BOUND, STATE_BOUND, (3 * n_points,), np.float32)

    def agent_spaces(self, agent: str):
        return self.agents[agent].spaces

    def observation_space(self, agent: str) -> spaces.Space:
        return self.agents[agent].spaces.observation

    def action_space(self, agent: str) -> spaces.Space:
        return self.agents[agent].spaces.action

    def stimuli(self, agent: str) -> tuple[str, ...]:
        return self.agents[agent].spaces.stimuli

    def state_space(self) -> spaces.Box:
        return self._state_space

    def max_duration_s(self) -> float:
        timing = self.scenario.timing
        return timing.demonstration_s + timing.settle_s + timing.imitation_s

    # one episode ----------------------------------------------------------------------------

    def initialize_episode(self, world: Any, streams: EpisodeStreams) -> None:
        self._vary_layout(world, streams.layout)
        for name, state in self.agents.items():
            spec = self.scenario.agents[name]
            state.attention = AttentionSystem(spec.attention, rng=streams.attention[name])
            state.motor = MotorController(world, name)
            state.fixation, state.cue, state.command = None, None, None
            state.status = MotorStatus.DONE
            state.new_events, state.actions, state.failed_grasps = [], [], 0
            state.place_target, state.seen_events = None, 0
            state.gaze_rng, state.partner_point = streams.perception[name], None
            state.gaze_smoothing = (
                GazeSmoothing(state.gaze_filter_s, 1.0 / self.hz) if state.gaze_filter_s > 0 else None
            )
            if state.acuity is not None:
                state.acuity_rng = streams.acuity[name]
                state.foveal = FovealMemory(len(state.spaces.stimuli))
        self.program.reset(world)
        self.rest_eyes = {name: world.humanoid(name).eye_pose()[0].copy() for name in self.agents}
        self.current_part = Part.DEMONSTRATION
        self.finished = False
        self.timed_out = False
        self.part_started = 0.0
        self.finish_requested = False
        self.utterances: list[tuple[float, str, str]] = []
        self.demonstration: dict[str, Any] = {}
        self.layouts: dict[str, dict[str, np.ndarray]] = {"start": dict(self._start_layout)}
        self._phase: str | None = None

    def _vary_layout(self, world: Any, rng: np.random.Generator) -> None:
        """The episode's own layout and step order: the cups in a shuffled order of their
        places, the steps in a shuffled order or a drawn sub-assembly order (each where the
        task asks for it), then every object shifted by up to ``layout_jitter_m``."""
        self._base_layout = dict(self._scene_layout)
        cups = [o for o in self.objects if world.object_body(o).shape == "cup"]
        if self.spec.shuffle_cups and len(cups) > 1:
            order = [cups[int(k)] for k in rng.permutation(len(cups))]
            places = _repacked_row(
                [self._scene_layout[c][:2] for c in cups],
                [world.object_body(c).radius for c in cups],
                [world.object_body(c).radius for c in order],
            )
            for cup, xy in zip(order, places):
                position = self._scene_layout[cup].copy()
                position[:2] = xy
                self._base_layout[cup] = position
        steps = list(self.spec.steps)
        if self.spec.shuffle_steps and len(steps) > 1:
            steps = [steps[int(k)] for k in rng.permutation(len(steps))]
        if self.spec.draw_program:
            orders = subassembly_orders(len(steps))
            steps = [steps[k] for k in orders[int(rng.integers(len(orders)))]]
        self.program = TaskProgram(self.spec.model_copy(update={"steps": steps}), self.demonstrator)
        self._jitter_layout(world, rng)

    def _jitter_layout(self, world: Any, rng: np.random.Generator) -> None:
        """Shift each object's start by up to ``layout_jitter_m`` (the seed's only effect on
        the scene); the shifted layout is the one the imitation restores, mirrored."""
        jitter = self.scenario.layout_jitter_m
        for obj in self.objects:
            position = self._base_layout[obj].copy()
            if jitter > 0:
                position[:2] += rng.uniform(-jitter, jitter, size=2)
            if jitter > 0 or not np.array_equal(position, self._scene_layout[obj]):
                world.place(obj, position)
            self._start_layout[obj] = position

    def decode_action(self, agent: str, action: Any) -> AgentAction:
        return decode_action(self.agents[agent].spaces, action, table_half=self.table_half)

    def before_step(self, world: Any, actions: Mapping[str, AgentAction], t: float) -> None:
        self._phase = None
        for name, action in actions.items():
            self._apply(name, action, t)
        for state in self.agents.values():
            before, state.status = state.status, state.motor.update(t)
            if (
                before is MotorStatus.RUNNING
                and state.status is MotorStatus.FAILED
                and state.motor.current[0] is MotorSchema.GRASP
            ):
                state.failed_grasps += 1
            self._collect_events(state)

    def _apply(self, name: str, action: AgentAction, t: float) -> None:
        state = self.agents[name]
        state.cue = state.spaces.stimuli.index(action.look) if action.look is not None else None
        if action.say is not None:
            self.utterances.append((t, name, action.say))
        if name == self.reproducer and self.current_part is Part.IMITATION and action.finish:
            self.finish_requested = True
        command = action.command
        if command == state.command:
            return
        state.command = command
        schema, hand, target, point = command.schema, command.hand, command.target, command.point
        if schema is MotorSchema.PLACE_INTO:
            state.place_target = target
        if schema in (MotorSchema.PUSH, MotorSchema.HIT):
            direction = np.array(point) if point is not None and np.hypot(*point) > MIN_DIRECTION else None
            state.motor.command(schema, hand=hand, target=target, direction=direction)
        else:
            goal = (
                target
                if target is not None
                else (np.array([point[0], point[1], float(self.world.table_top)]) if point is not None else None)
            )
            state.motor.command(schema, hand=hand, target=goal)
        state.status = MotorStatus.RUNNING

    def _collect_events(self, state: AgentState) -> None:
        events = state.motor.events
        state.new_events = list(events[state.seen_events :])
        state.seen_events = len(events)
        for _t, kind, _hand, obj in state.new_events:
            if kind == "grasp" and obj is not None:
                state.actions.append({"acting": obj, "structure": structure_of(self.world, obj), "target": None})
            elif kind == "release" and obj is not None and state.actions:
                # the cup it was placed into (what the agent did), else where it came to lie
                state.actions[-1]["target"] = state.place_target or container_of(self.world, obj)
                state.place_target = None

    def after_step(self, world: Any, t: float) -> None:
        self._phase = None
        timing = self.scenario.timing
        elapsed = t - self.part_started
        if self.current_part is Part.DEMONSTRATION:
            said = {obj: when for when, who, obj in self.utterances if who == self.demonstrator}
            self.program.update(world, holding=self._holding(self.demonstrator), said=said, t=t)
            if self.program.done or elapsed >= timing.demonstration_s:
                self.demonstration = {
                    "completed": self.program.done,
                    "duration_s": t,
                    "steps_done": self.program.index,
                    "nested_in_order": nested_in_order(world, self.program.cups or None),
                    "arrangement": arrangement(world),
                }
                self.layouts["demonstration_end"] = self._positions()
                self._enter(Part.SETTLING, t)
        elif self.current_part is Part.SETTLING and elapsed >= timing.settle_s:
            if self.reproducer is not None and timing.imitation_s > 0:
                self._restore_layout_mirrored()
                self.layouts["imitation_start"] = self._positions()
                self._enter(Part.IMITATION, t)
            else:
                self.finished = True
        elif self.current_part is Part.IMITATION:
            if self.finish_requested:
                self.finished = True
            elif elapsed >= timing.imitation_s:  # its time limit: a truncation, not the task's end
                self.timed_out = True

    def _holding(self, agent: str) -> set[str]:
        humanoid = self.world.humanoid(agent)
        return {h for h in (humanoid.holding("left"), humanoid.holding("right")) if h}

    def _positions(self) -> dict[str, np.ndarray]:
        return {o: self.world.position(o).copy() for o in self.objects}

    def _enter(self, part: Part, t: float) -> None:
        self.current_part = part
        self.part_started = t

    def _restore_layout_mirrored(self) -> None:
        for hand in ("left", "right"):
            self.world.humanoid(self.demonstrator).release(hand)
        for obj, position in self._start_layout.items():
            self.world.place(obj, np.array([-position[0], position[1], position[2]]))

    def part(self) -> int:
        return int(self.current_part)

    def phase(self) -> str:
        """The episode's phase label (see :meth:`_phase_now`), made once per control tick: it
        changes only inside ``initialize_episode``, ``before_step`` and ``after_step``, which
        drop the one made before them."""
        if self._phase is None:
            self._phase = self._phase_now()
        return self._phase

    def _phase_now(self) -> str:
        """``"settle"``, the task program's label of the demonstration's step and schema, or
        ``"imitation: "`` and the reproducing imitator's schema and target."""
        if self.current_part is Part.DEMONSTRATION:
            return self.program.phase(self.agents[self.demonstrator].motor.current[0].name.lower())
        if self.current_part is Part.SETTLING:
            return "settle"
        assert self.reproducer is not None
        schema, target = self.agents[self.reproducer].motor.current
        label = schema.name.lower() + (f" {target}" if isinstance(target, str) else "")
        return f"imitation: {label}"

    def attend(self, world: Any, t: float) -> dict[str, GazeSample]:
        samples: dict[str, GazeSample] = {}
        fixations = {}
        # every agent perceives the same instant (turning a head only sets its motor targets)
        percepts = world.perceive_many([(name, state.own_hands) for name, state in self.agents.items()])
        for (name, state), percept in zip(self.agents.items(), percepts, strict=True):
            if state.acuity is not None:  # what it perceives replaces what the sight gives, for every reader
                percept = self._perceived(world, name, state, percept)
            state.percept = percept
            stimuli = Stimuli.trusted(*[percept[k] for k in Stimuli.FIELDS])  # FIELDS: trusted's order
            state.partner_point = self._partner_gaze(world, state, stimuli)
            cues = top_down(name, state, state.partner_point, stimuli, self.utterances, t)
            fix = state.attention.step(stimuli, t, top_down=cues)
            fixations[name] = fix
            if fix.index >= 0:
                world.humanoid(name).look_at(np.asarray(fix.point))
            samples[name] = gaze_sample(fix, stimuli)
        for name, fix in fixations.items():  # partners read the previous tick's gaze
            self.agents[name].fixation = fix
        return samples

    @staticmethod
    def _perceived(world: Any, name: str, state: AgentState, percept: dict[str, Any]) -> dict[str, Any]:
        """The percept of an agent with ``perception: acuity`` (:mod:`.acuity`), from its eye's
        pose at this instant."""
        assert state.acuity is not None and state.foveal is not None and state.acuity_rng is not None
        eye, forward = world.humanoid(name).eye_pose()
        return perceive_with_acuity(percept, eye, forward, spec=state.acuity, memory=state.foveal, rng=state.acuity_rng)

    def _partner_gaze(self, world: Any, state: AgentState, stimuli: Stimuli) -> np.ndarray | None:
        """The point the agent takes its partner to look at (None: no cue): the partner's
        previous attention winner (``gaze_estimate: oracle``), or its eye direction read
        while its head is in view (``head``): where that direction first meets a surface
        (``gaze_match: surface``; :func:`.gaze_reading.read_partner_gaze`), or the perceived
        position of the visible stimulus it points at (``angle``; :func:`.gaze_reading.pointed_at`;
        None when it points at none)."""
        if not state.gaze_signal or state.partner is None:
            return None
        if state.gaze_estimate == "head":
            assert state.gaze_rng is not None
            head = stimuli.ids.index(state.partner)
            visible = bool(stimuli.visible[head])
            if state.gaze_match == "angle":
                ray = partner_gaze_ray(
                    world, state.partner, visible, state.gaze_noise_deg, state.gaze_rng, smoothing=state.gaze_smoothing
                )
                if ray is None:
                    return None
                candidates = stimuli.visible.astype(bool)  # a copy
                candidates[head] = False  # the partner does not look at its own head
                i = pointed_at(ray[0], ray[1], stimuli.positions, candidates, math.radians(state.gaze_match_deg))
                return None if i is None else np.array(stimuli.positions[i], dtype=float)
            return read_partner_gaze(
                world, state.partner, visible, state.gaze_noise_deg, state.gaze_rng, smoothing=state.gaze_smoothing
            )
        fix = self.agents[state.partner].fixation
        return fix.point if fix is not None and fix.index >= 0 else None

    # what agents receive --------------------------------------------------------------------

    def observation(self, world: Any, agent: str) -> dict[str, Any]:
        state = self.agents[agent]
        p = state.percept
        humanoid = world.humanoid(agent)
        fix = state.fixation
        partner_gaze, available = self._observed_partner_gaze(state)
        if fix is not None:
            # the array's own clip: the ufunc np.clip calls, without its dispatch
            saliency = fix.saliencies.clip(0.0, 1.0).astype(np.float32)
            fixation = int(fix.index + 1)
        else:
            saliency, fixation = np.zeros(len(p["ids"]), np.float32), 0
        return {
            "positions": p["positions"].astype(np.float32),
            "velocities": p["velocities"].astype(np.float32),
            "colours": p["colours"].astype(np.float32),
            "context_colours": p["context_colours"].astype(np.float32),
            "sizes": p["sizes"].astype(np.float32),
            "kinds": p["kinds"].astype(np.int64),
            "visible": p["visible"].astype(np.int8),
            "saliency": saliency,
            "fixation": fixation,
            "joints": humanoid.joint_state(np.float32),
            "hands": humanoid.hand_positions(np.float32),
            "partner_gaze": partner_gaze,
            "partner_gaze_available": available,
            "part": int(self.current_part),
            "task_step": min(self.program.index, len(self.program.steps)),
        }

    def _observed_partner_gaze(self, state: AgentState) -> tuple[np.ndarray, int]:
        """The observation's partner gaze: the point and 1 where the condition gives it —
        what the agent read from the partner's head this tick (``gaze_estimate: head``), or
        the partner's fixated point — else zeros and 0."""
        if state.gaze_estimate == "head":
            if state.partner_point is None:
                return np.zeros(3, np.float32), 0
            return np.asarray(state.partner_point, np.float32), 1
        if state.gaze_signal and state.partner is not None:
            partner_fix = self.agents[state.partner].fixation
            if partner_fix is not None and partner_fix.index >= 0:
                return np.asarray(partner_fix.point, np.float32), 1
        return np.zeros(3, np.float32), 0

    def reward(self, agent: str) -> float:
        """Joint attention: an imitator earns one control period for every tick of the
        demonstration in which it attends the demonstrator's target."""
        if agent == self.demonstrator or self.current_part is not Part.DEMONSTRATION:
            return 0.0
        mine, theirs = self.agents[agent].fixation, self.agents[self.demonstrator].fixation
        if mine is None or theirs is None or mine.index < 0:
            return 0.0
        return 1.0 / self.hz if mine.target == theirs.target else 0.0

    def termination(self) -> bool:
        """The imitator said its reproduction is over (or the episode has no imitation and
        the settling is over)."""
        return self.finished

    def truncation(self) -> bool:
        """The imitation reached ``timing.imitation_s``."""
        return self.timed_out

    def noop_action(self, agent: str) -> dict[str, Any]:
        return noop_action()

    def info(self, world: Any, agent: str, t: float) -> dict[str, Any]:
        state = self.agents[agent]
        schema, target = state.motor.current
        ends_at = state.motor.ends_at
        remaining = (ends_at - t) if ends_at is not None else state.motor.duration
        step = self.program.current if agent == self.demonstrator else None
        return {
            "t": t,
            "phase": self.phase(),
            "part": int(self.current_part),
            "fixation": state.fixation.target if state.fixation is not None else "none",
            "fixation_index": int(state.fixation.index + 1) if state.fixation is not None else 0,
            "motor": {
                "schema": schema.value,
                "target": target if isinstance(target, str) else None,
                "status": state.status.value,
                "remaining": max(float(remaining), 0.0),
                "hand": state.command.hand if state.command is not None else None,
            },
            "events": [(float(e_t), k, h, o) for e_t, k, h, o in state.new_events],
            "step": step.model_dump(mode="json") if step else None,
            "utterances": [(float(u_t), w, o) for u_t, w, o in self.utterances if t - u_t < 1.0 / self.hz + 1e-9],
        }

    def state(self, world: Any) -> np.ndarray:
        """Every object's position, then each humanoid's left and right hand, flattened."""
        hands = [world.humanoid(a).hand_position(h) for a in self.agents for h in ("left", "right")]
        points = np.concatenate([world.position(o) for o in self.objects] + hands)
        return np.clip(points, -STATE_BOUND, STATE_BOUND).astype(np.float32)

    # after the episode ----------------------------------------------------------------------

    def outcome(self, world: Any) -> dict[str, Any]:
        return results.outcome(self, world)

    def summarise(self, record: Any, reports: Mapping[str, Any]) -> dict[str, Any]:
        return results.summarise(self, record, reports)

    def headline(self, summary: Mapping[str, Any]) -> str:
        return results.headline(summary)

    def scripted_policies(self, env: Any) -> dict[str, Any]:
        from gazesim.agents.interaction.policies import interaction_policies

        return interaction_policies(self.scenario, {a: s.spaces for a, s in self.agents.items()})

    def scene(self, world: Any):
        return scene_bodies(world)

    def scene_frame(self, world: Any, objects: tuple[str, ...], others: tuple[str, ...]):
        return scene_frame(world, objects, others, results.scene_saliency(self))


@register_task
class SeriationTask(InteractionTask):
    """Seriating nested cups (the attention-framework paper's (n.d.) core experiment)."""

    kind = "seriation"


@register_task
class TranslationTask(InteractionTask):
    """Carrying an object to a new place."""

    kind = "translation"


@register_task
class PushHitTask(InteractionTask):
    """Pushing and hitting objects."""

    kind = "push-hit"


@register_task
class DescribeTask(InteractionTask):
    """Naming objects aloud (a verbal top-down cue)."""

    kind = "describe"


def _repacked_row(places: list, radii: list[float], new_radii: list[float]) -> list[np.ndarray]:
    """Places along the row of ``places`` (cups of ``radii``, in order) for cups of
    ``new_radii`` in that order: the same start edge and the same gaps between neighbours, so
    the row keeps its length and no two cups overlap."""
    points = np.asarray(places, float)
    u = (points[-1] - points[0]) / max(float(np.linalg.norm(points[-1] - points[0])), 1e-9)
    gaps = [float(np.linalg.norm(points[k + 1] - points[k])) - radii[k] - radii[k + 1] for k in range(len(points) - 1)]
    out, edge = [], points[0] - radii[0] * u
    for k, r in enumerate(new_radii):
        out.append(edge + r * u)
        edge = edge + 2 * r * u + (gaps[k] * u if k < len(gaps) else 0)
    return out


def _check_layout_variation(scenario: Any) -> None:
    """Refuse a jitter that could make two objects overlap, and a shuffle of cups not in a row."""
    from gazesim.world.footprint import clashes, grown

    jitter = scenario.layout_jitter_m
    cups = scenario.world.cups
    if scenario.task.shuffle_cups and len(cups) > 2:
        points = np.array([c.position for c in cups], float)
        u = (points[-1] - points[0]) / max(float(np.linalg.norm(points[-1] - points[0])), 1e-9)
        off = np.abs((points - points[0]) @ np.array([-u[1], u[0]]))
        if off.max() > 0.01:
            raise ValueError("task.shuffle_cups: the cups must stand in a row (in world.cups order) to be shuffled")
    prints = [grown(f, jitter) for f in scenario.world.footprints() if f.surface == "table"]
    found = clashes(prints) if jitter > 0 else []
    if found:
        a, b = found[0]
        raise ValueError(
            f"layout_jitter_m={jitter:g}: {a} and {b} could overlap; lower layout_jitter_m or move them apart"
        )
