"""The watcher's categorical learning and row norms match their plain forms exactly."""

import numpy as np

from gazesim.agents.interaction.watching import Watcher, object_features, row_norms
from gazesim.attention.art import FuzzyART


def test_row_norms_is_linalg_norm() -> None:
    x = np.random.default_rng(0).normal(size=(50, 3)).astype(np.float32)
    x[3] = np.nan
    for a in (x, x.astype(float)):
        assert row_norms(a).tobytes() == np.linalg.norm(a, axis=1).tobytes()


def test_skipped_repeats_leave_the_memory_as_learning_every_tick() -> None:
    rng = np.random.default_rng(1)
    colours = rng.uniform(size=(4, 3)).astype(np.float32)
    sizes = rng.uniform(0.05, 0.2, size=4).astype(np.float32)
    fixated = rng.integers(0, 4, size=400).repeat(rng.integers(1, 6, size=400))  # runs of one object
    watcher = Watcher(("a", "b", "c", "d"), np.zeros(4), "demonstrator", vigilance=0.9)
    plain = FuzzyART(4, vigilance=0.9)
    for i in fixated:
        watcher._learn(colours[i], float(sizes[i]))
        plain.learn(object_features(colours[i].astype(float), float(sizes[i])))
        assert watcher.memory.weights.tobytes() == plain.weights.tobytes()
