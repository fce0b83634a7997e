"""Speed of the world: simulated seconds per wall second, two humanoids and five cups.

The demonstrator seriates the five cups with its motor schemas (sub-assembly strategy) while
both humanoids perceive at the control rate (40 Hz; the demonstrator with its own hands, as in
the env) and turn their gaze (the demonstrator to its hand's next target, the imitator to the
demonstrator's moving hand), as in a run. Physics at 240 Hz. Prints one JSON line per measure;
the first is the headline:
``{"name": "world_realtime_factor", "value": ..., "unit": "sim s / wall s"}``; then the cost
of a tick's perception through the analytic sight and, in runs alternating with those, through
pybullet's rays (and their count), the physics of that run per step and as a real-time
factor, and the resting scene's physics alone, then what one physics step of the resting scene
costs without the humanoids, without the cups, with the robots' motors off and with 10 solver
iterations (``world_resting_step_us_*``). No attention or policies: ``bench_env.py`` measures the
whole env loop.

Usage: ``python benchmarks/bench_world.py [--repeats N]``
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass

import numpy as np
import pybullet as p

from gazesim.agents.motor import MotorController, MotorSchema, MotorStatus
from gazesim.world import World, WorldConfig

PLAN = [
    (MotorSchema.REACH, "acting"),
    (MotorSchema.GRASP, "acting"),
    (MotorSchema.TRANSPORT, "target"),
    (MotorSchema.PLACE_INTO, "target"),
    (MotorSchema.RELEASE, None),
    (MotorSchema.REACH, None),
]


@dataclass
class Run:
    """One seriation: simulated and wall seconds, the wall seconds in perceive and in the
    physics, perceive calls, rays cast, physics steps, success."""

    sim: float = 0.0
    wall: float = 0.0
    perceive: float = 0.0
    physics: float = 0.0
    calls: int = 0
    rays: int = 0
    steps: int = 0
    ok: bool = False


def seriation_run(sight: str = "analytic") -> Run:
    """One seriation with both agents perceiving (one ``perceive_many`` call a tick, as the
    env makes it) and looking every tick, through ``sight``."""
    run = Run()
    cast = p.rayTestBatch

    def counted(starts, ends, **kwargs):  # count the rays perceive casts
        run.rays += len(starts)
        return cast(starts, ends, **kwargs)

    world = World(WorldConfig(sight=sight))
    ctrl = MotorController(world, "demonstrator")
    demo, imitator = world.humanoid("demonstrator"), world.humanoid("imitator")
    p.rayTestBatch = counted
    try:
        wall = time.perf_counter()
        for k in range(1, 5):
            names = {"acting": f"cup{k}", "target": f"cup{k + 1}", None: None}
            hand = demo.nearest_hand(world.position(f"cup{k}"))
            for schema, role in PLAN:
                ctrl.command(schema, hand=hand, target=names[role])
                while ctrl.update(world.time) is MotorStatus.RUNNING:
                    look = names[role] or names["target"]
                    demo.look_at(world.position(look))
                    imitator.look_at(world.position(f"demonstrator.hand.{hand}"))
                    t0 = time.perf_counter()
                    world.perceive_many([("demonstrator", True), ("imitator", False)])
                    t1 = time.perf_counter()
                    world.step_physics()
                    run.perceive += t1 - t0
                    run.physics += time.perf_counter() - t1
                    run.calls += 1
        run.wall = time.perf_counter() - wall
    finally:
        p.rayTestBatch = cast
    run.ok, run.sim, run.steps = world.nested_in_size_order(), world.time, round(world.time * world.physics_hz)
    world.close()
    return run


def physics_only(seconds: float = 5.0) -> float:
    """Real-time factor of the resting scene, physics and world bookkeeping only."""
    world = World(WorldConfig())
    ticks = int(seconds * world.config.control_hz)
    wall = time.perf_counter()
    for _ in range(ticks):
        world.step_physics()
    wall = time.perf_counter() - wall
    world.close()
    return seconds / wall


def step_cost_us(config: WorldConfig, *, motors: bool = True, steps: int = 1200) -> float:
    """Microseconds of one ``stepSimulation`` of a resting scene (after a second of settling);
    ``motors=False`` switches the robots' joint motors off (zero force)."""
    world = World(config)
    c = world.client_id
    if not motors:
        for h in world.humanoids:
            n = p.getNumJoints(h.uid, physicsClientId=c)
            p.setJointMotorControlArray(h.uid, list(range(n)), p.VELOCITY_CONTROL, forces=[0.0] * n, physicsClientId=c)
    for _ in range(world.physics_hz):
        p.stepSimulation(physicsClientId=c)
    start = time.perf_counter()
    for _ in range(steps):
        p.stepSimulation(physicsClientId=c)
    cost = 1e6 * (time.perf_counter() - start) / steps
    world.close()
    return cost


def scene_parts() -> None:
    """What a physics step of the resting scene costs, part by part (median of 3)."""
    full = WorldConfig()
    scenes = {
        "full": (full, True),
        "no_humanoids": (full.model_copy(update={"humanoids": []}), True),
        "no_cups": (full.model_copy(update={"cups": []}), True),
        "motors_off": (full, False),
        "solver_iterations_10": (full.model_copy(update={"solver_iterations": 10}), True),
    }
    for name, (cfg, motors) in scenes.items():
        cost = float(np.median([step_cost_us(cfg, motors=motors) for _ in range(3)]))
        emit(f"world_resting_step_us_{name}", cost, "us per physics step (resting scene)")


def emit(name: str, value: float, unit: str) -> None:
    print(json.dumps({"name": name, "value": round(value, 3), "unit": unit}))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    runs, references = [], []
    for _ in range(args.repeats):  # the two sights alternately
        runs.append(seriation_run("analytic"))
        references.append(seriation_run("rays"))
    best = max(runs, key=lambda r: r.sim / r.wall)
    reference = max(references, key=lambda r: r.sim / r.wall)
    emit("world_realtime_factor", best.sim / best.wall, "sim s / wall s")
    emit("world_perceive_ms", 1000 * best.perceive / best.calls, "ms per tick, both agents (analytic sight)")
    emit("world_realtime_factor_rays", reference.sim / reference.wall, "sim s / wall s (sight: rays)")
    emit(
        "world_perceive_ms_rays", 1000 * reference.perceive / reference.calls, "ms per tick, both agents (sight: rays)"
    )
    emit("world_perceive_rays", reference.rays / reference.calls, "rayTestBatch rays per tick (sight: rays)")
    emit("world_run_physics_us", 1e6 * best.physics / best.steps, "us per physics step (seriation, with bookkeeping)")
    emit("world_run_physics_realtime_factor", best.sim / best.physics, "sim s / wall s (seriation physics only)")
    emit("world_physics_realtime_factor", physics_only(), "sim s / wall s (resting scene)")
    emit("world_seriation_success", float(np.mean([r.ok for r in runs])), "fraction")
    scene_parts()


if __name__ == "__main__":
    main()
