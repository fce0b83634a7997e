"""The sweep report over a real (tiny) sweep: its measures are the attention-framework paper's (n.d.) per-run measures
of each point's runs, its curves their means over seeds, its claims evaluated point by point."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd

from gazesim.agents.interaction.claims import claims, run_measures
from gazesim.agents.interaction.sweep_report import falls_to, sweep_measures, write_sweep_report

HALF_LIFE = "agents.imitator.attention.inhibition_half_life_s"


def test_the_measures_are_run_measures_point_by_point(local_sweep):
    folder = local_sweep.folder
    sm = sweep_measures(folder, n_boot=200)
    assert len(sm.per_run) == 8 and sm.params == [HALF_LIFE] and sm.labels[HALF_LIFE] == "IOR half-life (s)"
    points = sorted(sm.per_run["point"].unique())
    for g, point in enumerate(points):
        part = sm.per_run[sm.per_run["point"] == point]
        paths = [folder / "runs" / r for r in part["run_key"]]
        tl = pd.concat([pd.read_parquet(p / "timeline.parquet") for p in paths], ignore_index=True)
        summaries = {
            json.loads((p / "summary.json").read_text())["run_id"]: json.loads((p / "summary.json").read_text())
            for p in paths
        }
        ref = run_measures(tl, summaries, rng=np.random.default_rng([0, g])).sort_values("run_id")
        ours = part.sort_values("run_id")
        for col in ("joint_share", "joint_p95", "cup_entropy", "hand_share", "recovered_agreement"):
            np.testing.assert_allclose(ours[col].to_numpy(float), ref[col].to_numpy(float), atol=1e-12, err_msg=col)
        # the claims at this point are claims() over its runs, conditions together
        mine = sm.claims[sm.claims["point"] == point]
        expected = claims(ref, n_boot=200, rng=np.random.default_rng([0, g, 1]))
        assert [c.holds for c in expected] == list(mine["holds"])


def test_curves_are_means_over_seeds(local_sweep):
    sm = sweep_measures(local_sweep.folder, n_boot=200)
    for (point, cond), part in sm.per_run.groupby(["point", "condition"]):
        row = sm.curves[
            (sm.curves["point"] == point) & (sm.curves["condition"] == cond) & (sm.curves["measure"] == "joint_share")
        ].iloc[0]
        assert row["mean"] == part["joint_share"].mean() and row["n"] == 2
        assert row["lo"] <= row["mean"] <= row["hi"]


def test_the_report_is_written_and_gazesim_report_finds_it(local_sweep, tmp_path):
    html, md = write_sweep_report(local_sweep.folder, tmp_path / "r.html", n_boot=200)
    text = md.read_text()
    assert "## Sweep: tiny" in text and "Claims of the attention-framework paper (n.d.) at every grid point" in text
    assert "Measures against IOR half-life (s)" in text
    assert len(list((tmp_path / "r_files").glob("*.png"))) == 1
    assert "data:image/png;base64," in html.read_text()
    proc = subprocess.run(
        [sys.executable, "-m", "gazesim", "report", str(local_sweep.folder), "--out", str(tmp_path / "cli.html")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "sweep report" in proc.stdout and (tmp_path / "cli.md").is_file()


def _curves(rows):
    return pd.DataFrame(
        [
            {"noise": x, "condition": c, "measure": "joint_share", "mean": (lo + hi) / 2, "lo": lo, "hi": hi}
            for x, c, lo, hi in rows
        ]
    )


def test_falls_to_is_the_first_setting_from_which_gaze_stays_within_reach_of_no_gaze():
    floor = [(x, "no-gaze", 0.18, 0.22) for x in (0, 3, 6, 12)]
    gaze = [(0, "gaze", 0.60, 0.66), (3, "gaze", 0.40, 0.46), (6, "gaze", 0.21, 0.27), (12, "gaze", 0.17, 0.23)]
    assert falls_to(_curves(floor + gaze), "noise", "joint_share") == 6.0
    # back above the floor at 12: it has not fallen for good until then
    rebound = gaze[:3] + [(12, "gaze", 0.30, 0.35)]
    assert falls_to(_curves(floor + rebound), "noise", "joint_share") is None
    assert falls_to(_curves(gaze), "noise", "joint_share") is None  # no floor in the sweep
    assert falls_to(_curves(floor + gaze), "noise", "recovered_agreement") is None  # no such curve
