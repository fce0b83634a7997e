"""The analytic sight against pybullet's rays, over whole episodes of the interaction scenarios.

Every built-in scenario of the interaction task (seriation, describe, push-hit, translation) x each of its conditions x
seeds 0-2 runs through the env
with its scripted policies and the analytic sight (the default). At every perception of the
episode the same instant is also perceived through pybullet's ``rayTestBatch`` (``sight:
rays``, with its own context memory), and the two percepts are compared per (agent, stimulus,
tick): the visibility flags, and the context colours (all six within 0.05 RGB on every
channel). Each disagreeing flag is classed by what the two sights' occlusion rays first met:
``cup rim`` (a cup is the target or the first hit of either), ``hand contact`` (a hand is the
target or the first hit), ``robot body`` (an arm, head or torso), else ``grazing``.

Prints JSON lines ``{"name", "value", "unit"}``: ``sight_visibility_agreement``,
``sight_context_agreement``, the disagreements per class, and the per-call cost of both
sights measured in the same calls (``sight_analytic_us``, ``sight_rays_us``, their ratio).

Usage: ``python benchmarks/bench_sight.py [--seeds 0 1 2] [--scenarios NAME ...]``
"""

from __future__ import annotations

import argparse
import json
import time
from collections import Counter

import numpy as np

from gazesim.agents.interaction.task import InteractionTask
from gazesim.env import parallel_env
from gazesim.runner import simulate
from gazesim.scenarios import builtin_names, load_scenario
from gazesim.tasks import task_class
from gazesim.world import World, perception

COLOUR_TOLERANCE = 0.05
ORIGINAL = World.perceive_many


def emit(name: str, value: float, unit: str) -> None:
    print(json.dumps({"name": name, "value": round(value, 6), "unit": unit}), flush=True)


class Comparison:
    """Counts of agreement between the two sights, gathered call by call."""

    def __init__(self) -> None:
        self.flags = self.flags_agree = 0
        self.contexts = self.contexts_agree = 0
        self.classes: Counter[str] = Counter()
        self.analytic_s = self.rays_s = 0.0
        self.calls = 0

    def add(self, other: Comparison) -> None:
        """Fold another comparison's counts and times into this one."""
        self.flags += other.flags
        self.flags_agree += other.flags_agree
        self.contexts += other.contexts
        self.contexts_agree += other.contexts_agree
        self.classes.update(other.classes)
        self.analytic_s += other.analytic_s
        self.rays_s += other.rays_s
        self.calls += other.calls

    def compare(self, world: World, requests: list[tuple[str, bool]]) -> list[dict]:
        start = time.perf_counter()
        analytic = ORIGINAL(world, requests, sight="analytic")
        middle = time.perf_counter()
        rays = ORIGINAL(world, requests, sight="rays")
        self.analytic_s += middle - start
        self.rays_s += time.perf_counter() - middle
        self.calls += 1
        for (name, _), a, r in zip(requests, analytic, rays):
            self.flags += len(a["visible"])
            same = a["visible"] == r["visible"]
            self.flags_agree += int(same.sum())
            close = np.abs(a["context_colours"] - r["context_colours"]).max(axis=(1, 2)) <= COLOUR_TOLERANCE
            self.contexts += len(close)
            self.contexts_agree += int(close.sum())
            for j in np.flatnonzero(~same):
                self.classes[classify(world, name, a["ids"][j], a["positions"])] += 1
        return analytic


def classify(world: World, agent: str, stimulus: str, positions: np.ndarray) -> str:
    """What the occlusion rays of one disagreeing flag met, through each sight."""
    sight = world._sight
    s = next(v for (n, _), v in sight._sets.items() if n == agent and stimulus in v.ids)
    j = s.ids.index(stimulus)
    eye, _ = world.humanoid(agent).eye_pose()
    ends, _ = perception.ray_plan(eye, positions, s, np.empty(0, dtype=np.int64))
    ends = ends[j]
    mask = world.humanoid(agent).body_filter.ray_mask
    ray_uids, ray_links, _ = perception.cast(world.client_id, eye, ends, mask, positions=False)
    uids, links, _ = sight.analytic.cast(eye, ends, world.humanoid(agent).body_filter.slot)
    met = set(zip(ray_uids.tolist(), ray_links.tolist())) | set(zip(uids.tolist(), links.tolist()))
    met.add(tuple(int(v) for v in s.targets[j]))
    cups = {world.object_body(o).uid for o in world.object_ids if world.object_body(o).shape == "cup"}
    hands = {(h.uid, k) for h in world.humanoids for k in h.hand_link.values()}
    robots = {h.uid for h in world.humanoids}
    if any(u in cups for u, _ in met):
        return "cup rim"
    if any(m in hands for m in met):
        return "hand contact"
    if any(u in robots for u, _ in met):
        return "robot body"
    return "grazing"


def interaction_scenarios() -> list[str]:
    """The built-in scenarios of the interaction task, in their listed order."""
    return [name for name in builtin_names() if issubclass(task_class(load_scenario(name).task.kind), InteractionTask)]


def run_episode(scenario: str, condition: str, seed: int, comparison: Comparison) -> None:
    """One episode with every perception compared (the class's method is swapped for the
    episode, so the reset's first look is compared too)."""
    original = World.perceive_many

    def both(world: World, requests, sight=None):  # noqa: ANN001
        return comparison.compare(world, list(requests))

    World.perceive_many = both  # type: ignore[method-assign]
    try:
        env = parallel_env(scenario, condition=condition, seed=seed)
        simulate(env, seed)
        env.close()
    finally:
        World.perceive_many = original  # type: ignore[method-assign]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="*", default=[0, 1, 2])
    parser.add_argument("--scenarios", nargs="*", default=None, help="default: every built-in interaction scenario")
    args = parser.parse_args()
    total = Comparison()
    for name in args.scenarios or interaction_scenarios():
        mine = Comparison()
        for condition in load_scenario(name).conditions:
            for seed in args.seeds:
                run_episode(name, condition, seed, mine)
        emit(f"sight_visibility_agreement_{name}", mine.flags_agree / mine.flags, "share of (agent, stimulus, tick)")
        emit(f"sight_context_agreement_{name}", mine.contexts_agree / mine.contexts, "share of (agent, stimulus, tick)")
        total.add(mine)
    emit("sight_visibility_agreement", total.flags_agree / total.flags, "share of (agent, stimulus, tick)")
    emit("sight_context_agreement", total.contexts_agree / total.contexts, "share of (agent, stimulus, tick)")
    emit("sight_flags_compared", total.flags, "(agent, stimulus, tick)")
    for cls in ("cup rim", "hand contact", "robot body", "grazing"):
        emit(f"sight_disagreements_{cls.replace(' ', '_')}", total.classes[cls], "flags")
    emit("sight_analytic_us", 1e6 * total.analytic_s / total.calls, "us per perceive_many call")
    emit("sight_rays_us", 1e6 * total.rays_s / total.calls, "us per perceive_many call")
    emit("sight_rays_to_analytic", total.rays_s / total.analytic_s, "rays time / analytic time")


if __name__ == "__main__":
    main()
