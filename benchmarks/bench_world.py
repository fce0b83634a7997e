"""Speed of the world: simulated seconds per wall second, two humanoids and five cups.

The demonstrator seriates the five cups with its motor schemas (sub-assembly strategy) while
both humanoids perceive at the control rate (40 Hz) and turn their gaze (the demonstrator to
its hand's next target, the imitator to the demonstrator's moving hand), as in a run. Physics
at 240 Hz. Prints one JSON line per measure; the first is the headline:
``{"name": "world_realtime_factor", "value": ..., "unit": "sim s / wall s"}``.

Usage: ``python benchmarks/bench_world.py [--repeats N]``
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from gazesim.agents.motor import MotorController, MotorSchema, MotorStatus
from gazesim.world import World, WorldConfig

PLAN = [
    (MotorSchema.REACH, "acting"), (MotorSchema.GRASP, "acting"), (MotorSchema.TRANSPORT, "target"),
    (MotorSchema.PLACE_INTO, "target"), (MotorSchema.RELEASE, None), (MotorSchema.REACH, None),
]


def seriation_run() -> tuple[float, float, float, bool]:
    """One seriation; returns simulated seconds, wall seconds, perception seconds, success."""
    world = World(WorldConfig())
    ctrl = MotorController(world, "demonstrator")
    demo, imitator = world.humanoid("demonstrator"), world.humanoid("imitator")
    perceive_wall = 0.0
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
                for agent in world.agent_names:
                    world.perceive(agent)
                perceive_wall += time.perf_counter() - t0
                world.step_physics()
    wall = time.perf_counter() - wall
    ok = world.nested_in_size_order()
    sim = world.time
    world.close()
    return sim, wall, perceive_wall, ok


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    runs = [seriation_run() for _ in range(args.repeats)]
    best = max(runs, key=lambda r: r[0] / r[1])
    sim, wall, perceive_wall, ok = best
    ticks = sim * 40 * 2
    print(json.dumps({"name": "world_realtime_factor", "value": round(sim / wall, 2), "unit": "sim s / wall s"}))
    print(json.dumps({"name": "world_perceive_ms", "value": round(1000 * perceive_wall / ticks, 3), "unit": "ms per perceive call"}))
    print(json.dumps({"name": "world_physics_realtime_factor", "value": round(physics_only(), 2), "unit": "sim s / wall s"}))
    print(json.dumps({"name": "world_seriation_success", "value": float(np.mean([r[3] for r in runs])), "unit": "fraction"}))


if __name__ == "__main__":
    main()
