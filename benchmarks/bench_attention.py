"""Time one AttentionSystem.step for 10, 100 and 1,000 stimuli.

Prints one JSON line per figure: {"name": ..., "value": ..., "unit": ...}. Run by hand:

    python benchmarks/bench_attention.py

The scene is random but fixed (seeded): a fifth of the stimuli move, a tenth are out of view,
a gaze cue and a task cue are set, so every unit of eq. 4 is computed. A fresh system is
warmed up for 200 ticks first; the figure is the best of 7 repeats of the mean step time.
Aims (issue 3): under 50 us at 10 stimuli, under 1 ms at 1,000, on one core.
"""

from __future__ import annotations

import json
import timeit

import numpy as np

from gazesim.attention import AttentionConfig, AttentionSystem, Stimuli, TopDown


def scene(n: int, rng: np.random.Generator) -> Stimuli:
    moving = rng.random((n, 1)) < 0.2
    return Stimuli(
        ids=tuple(f"stimulus{i}" for i in range(n)),
        kinds=rng.integers(0, 4, n),
        positions=rng.uniform(-1.0, 1.0, (n, 3)),
        velocities=rng.normal(0.0, 0.2, (n, 3)) * moving,
        colours=rng.random((n, 3)),
        context_colours=rng.random((n, 6, 3)),
        sizes=np.full(n, 0.08),
        visible=rng.random(n) < 0.9,
    )


def time_step(n: int, *, repeat: int = 7) -> float:
    """Seconds per AttentionSystem.step for a scene of n stimuli."""
    stimuli = scene(n, np.random.default_rng(n))
    system = AttentionSystem(AttentionConfig(preset="gaze"))
    cue = TopDown(gaze_index=0, task_indices=(1,))
    clock = iter(np.arange(10**7) * 0.025)
    for _ in range(200):
        system.step(stimuli, next(clock), cue)
    number = max(100, 20000 // n)
    times = timeit.repeat(lambda: system.step(stimuli, next(clock), cue), number=number, repeat=repeat)
    return min(times) / number


def main() -> None:
    for n in (10, 100, 1000):
        seconds = time_step(n)
        print(json.dumps({"name": f"attention.step.{n}_stimuli", "value": round(seconds * 1e6, 2), "unit": "us"}))


if __name__ == "__main__":
    main()
