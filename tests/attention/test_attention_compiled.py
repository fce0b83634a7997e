"""The compiled cores of the attention step give numpy's numbers to the bit."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import expit

from gazesim.attention import AttentionConfig, AttentionSystem, Stimuli, TopDown
from gazesim.attention.features import _colour_contrast, _contrast_drive, _motion_contrast, _pairwise_sum
from gazesim.attention.selection import _saliency_winner, select
from gazesim.attention.stimuli import StimulusKind

SIZES = (0, 1, 2, 7, 8, 9, 10, 12, 23, 24, 25, 100, 128, 129, 300, 1000, 1001, 4099, 20000)


def _scene(n: int, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    colours = rng.random((n, 3))
    context = rng.random((n, 6, 3))
    velocities = rng.normal(0.0, 0.2, (n, 3)) * (rng.random((n, 1)) < 0.3)
    kinds = rng.integers(0, 4, n).astype(np.int8)
    visible = rng.random(n) < 0.8
    return colours, context, velocities, kinds, visible


@pytest.mark.parametrize("n", SIZES)
def test_pairwise_sum_is_numpys(n):
    rng = np.random.default_rng(n)
    for _ in range(20):
        a = rng.random(n) * rng.choice([1e-3, 1.0, 1e3], n)
        assert 0.0 + _pairwise_sum(a, 0, n) == np.add.reduce(a)


@pytest.mark.parametrize("n", SIZES)
def test_contrast_drive_is_the_numpy_units(n):
    rng = np.random.default_rng(100 + n)
    w = np.array([2.1, 3.7, 0.9 * 0.5, 0.9 * 0.7310585786300049])
    for scale in (0.03, 0.1):
        colours, context, velocities, kinds, visible = _scene(n, rng)
        reference = _colour_contrast(colours, context, visible) * w[0]
        reference += _motion_contrast(velocities, visible, scale) * w[1]
        reference += np.where((kinds == StimulusKind.HAND) & visible, w[3], w[2])
        out = np.empty(n)
        _contrast_drive(colours, context, velocities, kinds, visible, scale, w, out)
        np.testing.assert_array_equal(out.view(np.int64), reference.view(np.int64))


def test_step_of_float32_stimuli_keeps_numpys_path():
    rng = np.random.default_rng(5)
    colours, context, velocities, kinds, visible = _scene(6, rng)
    ids = tuple(f"s{i}" for i in range(6))
    narrow = Stimuli.trusted(
        ids,
        kinds,
        rng.random((6, 3)).astype(np.float32),
        velocities.astype(np.float32),
        colours.astype(np.float32),
        context.astype(np.float32),
        np.full(6, 0.08, np.float32),
        visible,
    )
    fix = AttentionSystem(AttentionConfig()).step(narrow, 0.0, TopDown(task_indices=(1,)))
    assert fix.saliencies.shape == (6,)


def _numpy_saliency_winner(drive, seen, gain, visible, shut, current):
    s = (drive - (seen if gain == 1.0 else gain * seen)) if gain else drive.copy()
    s = expit(s)
    eligible = visible.copy()
    if shut >= 0:
        s[shut] = 0.0
        eligible[shut] = False
    return s, select(s, eligible, current, None)


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("gain", [0.0, 1.0, 0.7])
def test_saliency_winner_is_expit_and_select(n, gain):
    rng = np.random.default_rng(200 + n)
    for _ in range(30):
        drive = rng.normal(2.0, 1.0, n).round(rng.integers(1, 4))  # rounded: ties happen
        seen = rng.random(n) * (rng.random(n) < 0.3)
        visible = rng.random(n) < rng.choice([0.0, 0.5, 1.0])
        shut = int(rng.integers(-1, n)) if n else -1
        current = int(rng.integers(-1, n)) if n else -1
        want_s, want = _numpy_saliency_winner(drive, seen, gain, visible, shut, current)
        s = np.empty(n)
        got = _saliency_winner(drive, seen, gain, visible, shut, current, s)
        np.testing.assert_array_equal(s.view(np.int64), want_s.view(np.int64))
        assert got == want
