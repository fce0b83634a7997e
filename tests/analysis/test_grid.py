"""State-space grids on hand-made timelines."""

from __future__ import annotations

import numpy as np
import pytest

from analysis_helpers import make_timeline
from gazesim.analysis import grid_dispersion, state_space_grid

# tick:         0    1    2    3    4    5    6    7
# demonstrator: cup1 cup1 cup1 cup1 cup2 cup2 cup2 cup2
# imitator:     none cup1 cup1 cup1 cup1 cup2 cup2 cup2
# cells:        (cup1,none) (cup1,cup1)×3 (cup2,cup1) (cup2,cup2)×3


def test_cells_and_dispersion():
    tl = make_timeline({"demonstrator": "cup1*4 cup2*4", "imitator": "- cup1*4 cup2*3"}, "p")
    g = state_space_grid(tl)
    assert g.states == ("cup1", "cup2", "none")
    cells = {(r.leader_target, r.follower_target): (r.duration_s, r.visits)
             for r in g.cells.itertuples()}
    assert cells == {("cup1", "none"): (pytest.approx(0.025), 1),
                     ("cup1", "cup1"): (pytest.approx(0.075), 1),
                     ("cup2", "cup1"): (pytest.approx(0.025), 1),
                     ("cup2", "cup2"): (pytest.approx(0.075), 1)}
    s = g.summary.iloc[0]
    # n = 3² = 9 cells; Σ(d/D)² = (1 + 9 + 1 + 9)/64 = 0.3125; 1 − (9·0.3125 − 1)/8
    assert s["n_cells"] == 9
    assert s["dispersion"] == pytest.approx(1 - (9 * 0.3125 - 1) / 8)  # 0.7734375
    assert (s["cells_visited"], s["visits"]) == (4, 4)
    assert s["joint_share"] == pytest.approx(0.75)
    assert g.visits["leader_target"].tolist() == ["cup1", "cup1", "cup2", "cup2"]


def test_revisits_and_mean_visit():
    # demonstrator leaves cup1 for one tick: (cup1,cup1) is visited twice, 2 ticks each
    tl = make_timeline({"demonstrator": "cup1*2 cup2 cup1*2", "imitator": "cup1*5"}, "p")
    cell = state_space_grid(tl).cells.set_index(["leader_target", "follower_target"])
    r = cell.loc[("cup1", "cup1")]
    assert (r["visits"], r["duration_s"], r["mean_visit_s"]) == (2, pytest.approx(0.1),
                                                                 pytest.approx(0.05))


def test_phase_boundary_splits_a_visit():
    tl = make_timeline({"demonstrator": "cup1*4", "imitator": "cup1*4"}, [("a", 2), ("b", 2)])
    g = state_space_grid(tl)
    assert g.cells["visits"].tolist() == [1, 1]
    assert g.summary["duration_s"].to_numpy() == pytest.approx([0.05, 0.05])


def test_dispersion_extremes():
    assert grid_dispersion(np.array([5.0, 0, 0, 0]), 4) == pytest.approx(0.0)
    assert grid_dispersion(np.ones(4), 4) == pytest.approx(1.0)
    assert np.isnan(grid_dispersion(np.zeros(3), 4))


def test_states_must_cover_targets():
    tl = make_timeline({"demonstrator": "cup1 cup2", "imitator": "cup1 cup1"}, "p")
    with pytest.raises(ValueError, match="cup2"):
        state_space_grid(tl, states=["cup1"])
    g = state_space_grid(tl, states=["cup1", "cup2", "cup3"])
    assert g.summary["n_cells"].iloc[0] == 16  # cup1..3 and none
