"""The compiled IOR check (:func:`gazesim.attention.inhibition._ior_status`) against numpy.

``ObjectIOR.released`` must decide "moved" and "colour changed" exactly as ``d @ d > tol``
does in numpy. The kernel sums the squares in a fixed order (d0² + d1² + d2²), while numpy's
``@`` goes through BLAS, whose summation order and use of fused multiply-adds depend on the
platform, so the two sums may differ by a few ulps. The kernel therefore decides only when
its sum lies more than ``_MARGIN`` (relative) away from the tolerance and leaves the rest to
numpy; these tests build records right at the tolerance to exercise both branches.
"""

from __future__ import annotations

import numpy as np
import pytest

from gazesim.attention import ObjectIOR
from gazesim.attention.inhibition import _MARGIN


def _numpy_released(records, index, colours, positions, visible, skip, tol_c, tol_p):
    out = []
    for sid, colour, position in records:
        i = index.get(sid)
        if i is None or sid == skip or not visible[i]:
            continue
        dc, dp = colours[i] - colour, positions[i] - position
        if dc @ dc > tol_c or dp @ dp > tol_p:
            out.append(i)
    return out


def _scene(rng, n, tol_c, tol_p):
    """Records and readings, some of them moved by about their tolerance (just under, at,
    or just over it) along a random direction."""
    colours, positions = rng.random((n, 3)), rng.uniform(-1.0, 1.0, (n, 3))
    now_c, now_p = colours.copy(), positions.copy()
    for rows, tol, now in ((colours, tol_c, now_c), (positions, tol_p, now_p)):
        for i in range(n):
            step = rng.normal(size=3)
            scale = np.sqrt(tol) * (1.0 + rng.choice([-1e-9, -1e-15, 0.0, 1e-15, 1e-9, -0.5, 0.5]))
            now[i] = rows[i] + step / np.linalg.norm(step) * scale * rng.choice([0.0, 1.0])
    return colours, positions, now_c, now_p


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("seed", range(20))
def test_released_matches_numpy_at_the_tolerance(seed, dtype):
    rng = np.random.default_rng(seed)
    n, tol = 5, (0.05, 0.1)
    colours, positions, now_c, now_p = _scene(rng, n, tol[0] ** 2, tol[1] ** 2)
    ids = [f"s{k}" for k in range(n)]
    ior = ObjectIOR(n, colour_tolerance=tol[0], move_tolerance_m=tol[1])
    for sid, c, p in zip(ids, colours, positions):
        ior.record(sid, c, p)
    row = rng.permutation(n + 1)  # record k's stimulus is row row[k]; the last record's is absent
    shown_c, shown_p = rng.random((n + 1, 3)), rng.random((n + 1, 3))
    shown_c[row[:n]], shown_p[row[:n]] = now_c, now_p
    shown_c, shown_p = shown_c.astype(dtype), shown_p.astype(dtype)
    index = {sid: int(row[k]) for k, sid in enumerate(ids[:-1])}
    visible = rng.random(n + 1) < 0.8
    skip = ids[int(rng.integers(n))]
    expected = _numpy_released(
        list(zip(ids, colours, positions)), index, shown_c, shown_p, visible, skip, tol[0] ** 2, tol[1] ** 2
    )
    assert ior.released(index, shown_c, shown_p, visible, skip=skip) == expected
    gone = {sid for sid in ids[:-1] if index[sid] in expected}
    assert ior.ids == tuple(sid for sid in ids if sid not in gone)


def test_margin_is_far_above_rounding():
    # a few ulps of the sum of three squares, relative, stay far below the margin
    assert 8 * np.finfo(np.float64).eps < _MARGIN


def test_records_survive_a_release_in_order():
    ior = ObjectIOR(3)
    for k in range(3):
        ior.record(f"s{k}", np.full(3, 0.1 * k), np.full(3, float(k)))
    colours = np.array([[0.0] * 3, [0.9] * 3, [0.2] * 3])
    positions = np.array([[0.0] * 3, [1.0] * 3, [2.0] * 3])
    assert ior.released({"s0": 0, "s1": 1, "s2": 2}, colours, positions, np.ones(3, bool)) == [1]
    assert ior.ids == ("s0", "s2")
    np.testing.assert_array_equal(ior.colours, [[0.0] * 3, [0.2] * 3])
    np.testing.assert_array_equal(ior.positions, [[0.0] * 3, [2.0] * 3])
    ior.record("s3", np.ones(3), np.ones(3))
    assert ior.ids == ("s0", "s2", "s3")
    np.testing.assert_array_equal(ior.positions, [[0.0] * 3, [2.0] * 3, [1.0] * 3])


def test_an_index_out_of_the_arrays_still_raises():
    ior = ObjectIOR()
    ior.record("a", np.zeros(3), np.zeros(3))
    with pytest.raises(IndexError):
        ior.released({"a": 3}, np.zeros((1, 3)), np.zeros((1, 3)), np.ones(1, bool))


@pytest.mark.parametrize("capacity", [1, 2, 5])
def test_records_follow_the_fifo_of_lists(capacity):
    rng = np.random.default_rng(capacity)
    ior, ids, rows = ObjectIOR(capacity), [], []
    for _ in range(200):
        sid, colour, position = f"s{int(rng.integers(8))}", rng.random(3), rng.random(3)
        ior.record(sid, colour, position)
        keep = [k for k, s in enumerate(ids) if s != sid]
        keep = keep[len(keep) - capacity + 1 :] if len(keep) >= capacity else keep
        ids, rows = [ids[k] for k in keep] + [sid], [rows[k] for k in keep] + [np.r_[colour, position]]
        assert ior.ids == tuple(ids)
        np.testing.assert_array_equal(np.hstack([ior.colours, ior.positions]), np.array(rows).reshape(-1, 6))
