"""Env speed: the whole loop of one cup-seriation episode against its physics alone.

The env loop is `cup-seriation` (condition gaze, seed 0) stepped with the scripted policies,
both agents perceiving and attending every control tick, as ``gazesim run`` does (no recording).
The physics-alone rate replays the same episode in the same process without perception,
attention or policies: a fresh world is stepped through the same motor commands — the schema
commands each agent's motor controller received, at the ticks it received them, and the points
each head turned to — with the motor controllers running them (IK included), as in the env.

Prints JSON lines ``{"name", "value", "unit"}``: ``env_real_time_factor``,
``env_physics_only_real_time_factor``, ``env_ratio_to_physics``, ``env_engine_only_real_time_factor``
(the ``step_physics`` calls of the replay alone), ``env_steps_per_second``, perception's
cost per tick and share of the loop (``env_perception_us_per_tick``, ``env_perception_share``),
a profile of one episode's tick by part (``env_tick_us_<part>``: the engine, perception,
attention, motor control, observations, infos and the two policies), the same loop with
``sight: rays`` as the peer of the analytic sight, and a whole
``gazesim run`` of that episode. With ``--imitators`` it also runs the crowded tables, each
against its own physics-only replay (``env_ratio_to_physics_N_imitators``), the cost of
one more imitator (``env_cost_per_extra_imitator``), the share of it that is its own physics
and motor control (``env_physics_cost_per_extra_imitator``, the same slope over the replays) and
each table's perception per tick (``env_perception_us_per_tick_N_imitators``).

Usage: ``python benchmarks/bench_env.py [--repeats N] [--imitators 1 2 4 8] [--physics-hz HZ]``
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from gazesim.agents.motor import MotorController
from gazesim.env import parallel_env
from gazesim.runner import run_one
from gazesim.scenarios import Scenario, apply_overrides, load_scenario, resolve, validate_scenario
from gazesim.world import World
from gazesim.world.humanoid import Humanoid


def emit(name: str, value: float, unit: str) -> None:
    print(json.dumps({"name": name, "value": round(value, 4), "unit": unit}), flush=True)


class Tape:
    """What an episode did to its world, by tick: the motor commands, the head turns and the
    objects put in place (recorded by wrapping the three entry points the task uses)."""

    def __init__(self) -> None:
        self.tick = 0
        self.commands: dict[int, list[tuple]] = {}
        self.looks: dict[int, list[tuple]] = {}
        self.places: dict[int, list[tuple]] = {}
        self.final_state = None
        self._saved = MotorController.command, Humanoid.look_at, World.place

    def __enter__(self) -> Tape:
        tape = self
        command_, look_at_, place_ = self._saved

        def command(ctrl, schema, **kwargs):
            tape.commands.setdefault(tape.tick, []).append((ctrl.agent_name, schema, kwargs))
            return command_(ctrl, schema, **kwargs)

        def look_at(robot, point, **kwargs):
            tape.looks.setdefault(tape.tick, []).append((robot.name, point.copy(), kwargs))
            return look_at_(robot, point, **kwargs)

        def place(world, object_id, position, orientation=None):
            tape.places.setdefault(tape.tick, []).append((object_id, position.copy(), orientation))
            return place_(world, object_id, position, orientation)

        MotorController.command, Humanoid.look_at, World.place = command, look_at, place
        return self

    def __exit__(self, *exc) -> None:
        MotorController.command, Humanoid.look_at, World.place = self._saved

    def apply(self, world: World, tick: int) -> None:
        """The places, then the head turns, of ``tick`` (the order the episode makes them)."""
        for object_id, position, orientation in self.places.get(tick, ()):
            world.place(object_id, position, orientation)
        for name, point, kwargs in self.looks.get(tick, ()):
            world.humanoid(name).look_at(point, **kwargs)


class PerceptionClock:
    """Wall seconds spent in ``World.perceive_many`` while it is in force (every agent's sight
    of a tick is one call)."""

    def __init__(self) -> None:
        self.seconds, self.calls = 0.0, 0
        self._saved = World.perceive_many

    def __enter__(self) -> PerceptionClock:
        clock, original = self, self._saved

        def timed(world, requests, sight=None):
            start = time.perf_counter()
            out = original(world, requests, sight)
            clock.seconds += time.perf_counter() - start
            clock.calls += 1
            return out

        World.perceive_many = timed  # type: ignore[method-assign]
        return self

    def __exit__(self, *exc) -> None:
        World.perceive_many = self._saved  # type: ignore[method-assign]


class TickProfile:
    """Wall seconds per part of the loop while in force, by wrapping each part's entry point
    (nested parts are not subtracted: perception and attention lie inside the task's attend)."""

    PARTS = {
        "engine": (World, "step_physics"),
        "perception": (World, "perceive_many"),
        "attention": ("gazesim.attention.system:AttentionSystem", "step"),
        "motor": (MotorController, "update"),
        "observations": ("gazesim.agents.interaction.task:InteractionTask", "observation"),
        "infos": ("gazesim.agents.interaction.task:InteractionTask", "info"),
        "imitator_policy": ("gazesim.agents.interaction.imitator:ImitatorPolicy", "act"),
        "demonstrator_policy": ("gazesim.agents.interaction.demonstrator:DemonstratorPolicy", "act"),
    }

    def __init__(self) -> None:
        self.seconds = dict.fromkeys(self.PARTS, 0.0)
        self._saved: list[tuple[type, str, object]] = []

    @staticmethod
    def _owner(where) -> type:
        if isinstance(where, str):
            import importlib

            module, name = where.split(":")
            return getattr(importlib.import_module(module), name)
        return where

    def __enter__(self) -> TickProfile:
        for part, (where, attr) in self.PARTS.items():
            owner = self._owner(where)
            original = getattr(owner, attr)
            self._saved.append((owner, attr, original))

            def timed(*args, _original=original, _part=part, **kwargs):
                start = time.perf_counter()
                try:
                    return _original(*args, **kwargs)
                finally:
                    self.seconds[_part] += time.perf_counter() - start

            setattr(owner, attr, timed)
        return self

    def __exit__(self, *exc) -> None:
        for owner, attr, original in reversed(self._saved):
            setattr(owner, attr, original)


def env_loop(
    scenario: str | Scenario = "cup-seriation", tape: Tape | None = None, **overrides
) -> tuple[float, float, int]:
    """Wall seconds and simulated seconds of one episode through the env, and its ticks."""
    env = parallel_env(scenario, condition="gaze", seed=0, **overrides)
    policies = env.scripted_policies()
    start = time.perf_counter()
    observations, infos = env.reset(seed=0)
    for name, policy in policies.items():
        policy.reset(env.policy_rng(name))
    while env.agents:
        if tape is not None:
            tape.tick = env.tick + 1
        actions = {a: policies[a].act(observations[a], infos[a]) for a in env.agents}
        observations, _, _, _, infos = env.step(actions)
    wall = time.perf_counter() - start
    ticks = env.tick
    simulated = ticks / env.scenario.world.control_hz
    if tape is not None:
        tape.final_state = env.world.state_vector()
    env.close()
    return wall, simulated, ticks


def physics_only(tape: Tape, ticks: int, scenario: Scenario | None = None, **overrides) -> tuple[float, float, float]:
    """Wall and simulated seconds of the same episode's physics and motor control alone, and
    the wall seconds of its ``step_physics`` calls alone (the engine and its per-step hooks)."""
    if scenario is None:
        base = load_scenario("cup-seriation")
        scenario = resolve(apply_overrides(base, overrides) if overrides else base, "gaze", 0)
    world = World(scenario.world)
    hz = scenario.world.control_hz
    engine = 0.0
    start = time.perf_counter()
    world.reset()
    controllers = {name: MotorController(world, name) for name in scenario.agents}
    tape.apply(world, 0)
    for tick in range(ticks):
        for name, schema, kwargs in tape.commands.get(tick + 1, ()):
            controllers[name].command(schema, **kwargs)
        for ctrl in controllers.values():
            ctrl.update(tick / hz)
        before = time.perf_counter()
        world.step_physics(scenario.world.substeps)
        engine += time.perf_counter() - before
        tape.apply(world, tick + 1)
    wall = time.perf_counter() - start
    same = tape.final_state is not None and (world.state_vector() == tape.final_state).all()
    world.close()
    if not same:
        raise SystemExit("the physics-only replay did not end in the env's final state: not the same episode")
    return wall, ticks / hz, engine


SEATS = [  # the first is crowded-table's imitator; the table is 0.7 x 1.8 m
    ((0.47, 0.0), 180),
    ((0.47, 0.62), 180),
    ((0.47, -0.62), 180),
    ((0.0, 1.17), -90),
    ((0.0, -1.17), 90),
    ((-0.47, 0.62), 0),
    ((-0.47, -0.62), 0),
    ((0.38, 1.17), -90),
]


def crowded(n: int):
    """crowded-table with ``n`` imitators in the first ``n`` seats."""
    from gazesim.scenarios import load_scenario

    data = load_scenario("crowded-table").model_dump(mode="json", exclude_unset=True)
    humans = [data["world"]["humanoids"][0]]
    agents = {"demonstrator": data["agents"]["demonstrator"]}
    for k, (xy, yaw) in enumerate(SEATS[:n]):
        name = "imitator" if k == 0 else f"imitator{k + 1}"
        humans.append({"name": name, "role": "imitator", "position": list(xy), "yaw_deg": yaw})
        agents[name] = {"role": "imitator", "gaze_signal": True, "attention": {"preset": "gaze"}}
    data["world"]["humanoids"], data["agents"] = humans, agents
    return resolve(validate_scenario(data), "gaze", 0)


def crowded_rates(counts: list[int], repeats: int) -> None:
    """Real-time factor per number of imitators, each episode against its own physics-only
    replay right after it (median of the pairs), and the cost of one more imitator in ms per
    control tick (the slope of the median tick times). The tables take turns, one episode of
    each per repeat, so that a drift in the machine's speed falls on every N alike."""
    per_tick, per_tick_physics = [], []
    scenarios = {n: crowded(n) for n in counts}
    runs: dict[int, list[tuple[float, float, float]]] = {n: [] for n in counts}
    sight: dict[int, list[float]] = {n: [] for n in counts}
    for _ in range(repeats):
        for n in counts:
            with Tape() as tape, PerceptionClock() as clock:
                wall, simulated, ticks = env_loop(scenarios[n], tape=tape)
            p_wall, p_sim, _ = physics_only(tape, ticks, scenarios[n])
            runs[n].append((simulated / wall, p_sim / p_wall, 1000 * wall / ticks))
            sight[n].append(1e6 * clock.seconds / clock.calls)
    for n in counts:
        scenario = scenarios[n]
        rates = [r for r, _, _ in runs[n]]
        physics = [q for _, q, _ in runs[n]]
        ratios = [r / q for r, q, _ in runs[n]]
        ticks_ms = [t for _, _, t in runs[n]]
        emit(f"env_real_time_factor_{n}_imitators", statistics.median(rates), "simulated s / wall s")
        emit(f"env_physics_only_real_time_factor_{n}_imitators", statistics.median(physics), "simulated s / wall s")
        emit(
            f"env_ratio_to_physics_{n}_imitators",
            statistics.median(ratios),
            "env rate / physics-only rate (median of pairs)",
        )
        emit(f"env_perception_us_per_tick_{n}_imitators", statistics.median(sight[n]), "us per perceive_many call")
        per_tick.append(statistics.median(ticks_ms))
        per_tick_physics.append(1000 / (scenario.world.control_hz * statistics.median(physics)))
    if len(counts) > 1:
        n = np.asarray(counts, float)
        emit("env_cost_per_extra_imitator", float(np.polyfit(n, np.asarray(per_tick), 1)[0]), "ms per control tick")
        emit(
            "env_physics_cost_per_extra_imitator",
            float(np.polyfit(n, np.asarray(per_tick_physics), 1)[0]),
            "ms per control tick (its physics and motor control, from the replays)",
        )
        slopes = [float(np.polyfit(n, [runs[k][r][2] for k in counts], 1)[0]) for r in range(repeats)]
        emit("env_cost_per_extra_imitator_min_of_repeats", min(slopes), "ms per control tick (one repeat's slope)")
        emit("env_cost_per_extra_imitator_max_of_repeats", max(slopes), "ms per control tick (one repeat's slope)")


def whole_run() -> tuple[float, float]:
    scenario = resolve(load_scenario("cup-seriation"), "gaze", 0)
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        result = run_one(scenario, Path(tmp))
        wall = time.perf_counter() - start
        simulated = json.loads((result.path / "summary.json").read_text())["simulated_s"]
    return wall, simulated / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="episodes per figure (median)")
    parser.add_argument("--imitators", type=int, nargs="*", default=[], help="crowded tables to run")
    parser.add_argument(
        "--physics-hz",
        type=int,
        default=None,
        help="the seriation at another physics rate (a trial; the whole run and crowded tables keep 240)",
    )
    args = parser.parse_args()
    overrides = {"world": {"physics_hz": args.physics_hz}} if args.physics_hz else {}
    env_rates, physics_rates, engine_rates, steps, ratios = [], [], [], [], []
    perception, rays_rates, rays_perception, rays_ratios = [], [], [], []
    for _ in range(args.repeats):  # each repeat: the env, its physics-only replay, the rays peer
        with Tape() as tape, PerceptionClock() as clock:
            wall, simulated, ticks = env_loop(tape=tape, **overrides)
        perception.append((clock.seconds / clock.calls, clock.seconds / wall))
        env_rates.append(simulated / wall)
        steps.append(ticks / wall)
        p_wall, p_sim, engine = physics_only(tape, ticks, **overrides)
        physics_rates.append(p_sim / p_wall)
        engine_rates.append(p_sim / engine)
        ratios.append(env_rates[-1] / physics_rates[-1])
        with PerceptionClock() as clock:
            r_wall, r_simulated, _ = env_loop(world={"sight": "rays"} | overrides.get("world", {}))
        rays_rates.append(r_simulated / r_wall)
        rays_perception.append(clock.seconds / clock.calls)
        rays_ratios.append(env_rates[-1] / rays_rates[-1])
    emit("env_real_time_factor", statistics.median(env_rates), "simulated s / wall s")
    emit("env_physics_only_real_time_factor", statistics.median(physics_rates), "simulated s / wall s")
    emit("env_ratio_to_physics", statistics.median(ratios), "env rate / physics-only rate (median of pairs)")
    # the ceiling: the engine's steps alone (stepSimulation at physics_hz and its hooks: held
    # objects, welds), without the motor control the physics-only figure includes
    emit("env_engine_only_real_time_factor", statistics.median(engine_rates), "simulated s / wall s")
    emit("env_steps_per_second", statistics.median(steps), "control ticks/s")
    emit("env_perception_us_per_tick", 1e6 * statistics.median(p for p, _ in perception), "us per perceive_many call")
    emit("env_perception_share", statistics.median(s for _, s in perception), "share of the env loop's wall time")
    emit("env_real_time_factor_rays", statistics.median(rays_rates), "simulated s / wall s (sight: rays)")
    emit(
        "env_perception_us_per_tick_rays",
        1e6 * statistics.median(rays_perception),
        "us per perceive_many call (sight: rays)",
    )
    emit("env_analytic_to_rays", statistics.median(rays_ratios), "env rate, analytic / rays (median of pairs)")
    with TickProfile() as profile:
        wall, _, ticks = env_loop(**overrides)
    for part, seconds in profile.seconds.items():
        emit(f"env_tick_us_{part}", 1e6 * seconds / ticks, "us per control tick (one profiled episode)")
    emit("env_tick_us_total", 1e6 * wall / ticks, "us per control tick (the same episode)")
    wall, factor = whole_run()
    emit("run_cup_seriation_gaze_seed0_wall", wall, "s")
    emit("run_cup_seriation_gaze_seed0_real_time_factor", factor, "simulated s / wall s")
    if args.imitators:
        crowded_rates(args.imitators, args.repeats)


if __name__ == "__main__":
    main()
