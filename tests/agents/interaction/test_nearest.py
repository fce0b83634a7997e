"""The partner's gaze point matched to a stimulus (``looking._nearest``), compiled against numpy.

The compiled search sums the three squares left to right. That is what numpy's
``np.add.reduce(..., axis=1)`` does over an axis of three (its pairwise summation only splits
longer runs), so the distances, and with them the argmin and the radius test, are the same
bits; these tests compare the two on random scenes, ties, NaNs and points at the radius.
"""

from __future__ import annotations

import numpy as np
import pytest

from gazesim.agents.interaction.looking import _nearest, _nearest_row


def _numpy_nearest(positions: np.ndarray, point: np.ndarray, radius: float) -> int | None:
    if len(positions) == 0:
        return None
    offsets = positions - point
    distances = np.sqrt(np.add.reduce(offsets * offsets, axis=1))
    best = int(np.argmin(distances))
    return best if distances[best] <= radius else None


@pytest.mark.parametrize("n", [1, 2, 3, 7, 12, 40])
def test_compiled_nearest_matches_numpy(n):
    rng = np.random.default_rng(n)
    for _ in range(300):
        positions = rng.normal(size=(n, 3)) * rng.choice([1e-3, 0.1, 1.0, 10.0])
        point = rng.normal(size=3) * 0.1
        offsets = positions - point
        distances = np.sqrt(np.add.reduce(offsets * offsets, axis=1))
        k = int(rng.integers(n))
        best, d = _nearest_row(positions, point)
        assert best == int(np.argmin(distances)) and d == distances[best]
        for radius in (0.06, float(distances[k]), float(np.nextafter(distances[k], 0.0))):
            assert _nearest(positions, point, radius) == _numpy_nearest(positions, point, radius)


def test_ties_and_nans_follow_argmin():
    point = np.zeros(3)
    tied = np.array([[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]])
    assert _nearest(tied, point, 1.0) == _numpy_nearest(tied, point, 1.0) == 0
    with_nan = np.array([[0.01, 0.0, 0.0], [np.nan, 0.0, 0.0], [0.0, 0.0, 0.0]])
    assert _nearest(with_nan, point, 1.0) is _numpy_nearest(with_nan, point, 1.0)
    assert _nearest(np.zeros((0, 3)), point, 1.0) is None


def test_other_dtypes_take_the_numpy_path():
    positions = np.array([[0.0, 0.0, 0.05], [0.3, 0.0, 0.0]], dtype=np.float32)
    assert _nearest(positions, np.zeros(3), 0.06) == 0
