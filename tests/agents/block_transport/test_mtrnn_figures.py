"""PCA of the context units (Jeong et al. 2010, figs. 6-7), its figures and the success table."""

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from gazesim.agents.block_transport.evaluation import context_pca, principal_components, success_table_markdown
from gazesim.agents.block_transport.figures import plot_pca_timecourse, plot_pca_trajectories


def activity(seed: int) -> dict:
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, 40)[:, None]
    return {
        name: {
            "fast": np.sin(6 * t + k) @ rng.normal(size=(1, 70)) + 0.01 * rng.normal(size=(40, 70)),
            "slow": t * (1 + k) @ rng.normal(size=(1, 30)),
        }
        for k, name in enumerate(["I[CC]", "I[LC]", "I[RC]", "III[CC]", "III[LC]", "III[RC]", "II[CC]"])
    }


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_principal_components_by_hand(seed: int) -> None:
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    data = rng.normal(size=(200, 1)) * 3 * axis + 0.01 * rng.normal(size=(200, 3)) + 5
    mean, axes, ratio = principal_components(data, 2)
    assert abs(float(axes[0] @ axis)) == pytest.approx(1.0, abs=1e-3)
    assert ratio[0] > 0.99 and ratio.sum() <= 1 + 1e-12
    np.testing.assert_allclose(mean, data.mean(0))


def test_context_pca_and_figures() -> None:
    pca = context_pca(activity(0))
    assert set(pca) == {"fast", "slow"}
    assert np.array(pca["fast"]["trajectories"]["I[CC]"]).shape == (40, 4)
    fig, ax = plot_pca_trajectories(pca, group="slow")
    assert isinstance(fig, Figure) and isinstance(ax, Axes)
    assert len(ax.get_legend().get_texts()) == 6
    assert ax.get_xlabel().startswith("PC1") and ax.get_ylabel().startswith("PC3")
    fig, axs = plot_pca_timecourse(pca, "II[CC]")
    assert len(axs) == 2 and len(axs[0].get_lines()) == 4
    with pytest.raises(ValueError, match="no activity"):
        plot_pca_trajectories(pca, trials=["V[LLL]"])
    with pytest.raises(ValueError, match="group"):
        plot_pca_trajectories(pca, group="medium")


def test_success_table_markdown() -> None:
    ev = {
        "table": {
            "I": {
                "trained": {"success": 9, "trials": 9, "rate": 1.0},
                "intermediate": {"success": 19, "trials": 20, "rate": 0.95},
                "paper": {"intermediate": "> 95%"},
            },
            "IV": {
                "trained": {"success": 5, "trials": 6, "rate": 5 / 6},
                "untrained": {"success": 3, "trials": 3, "rate": 1.0},
                "paper": {"untrained": "3 of 3"},
            },
        },
        "learning_error": {"ours": {"basic": 0.0008}, "paper": {"basic": 0.003631}},
    }
    text = success_table_markdown(ev)
    assert "| I | 9 of 9 (100%) | — | 19 of 20 (95%) | intermediate: > 95% |" in text
    assert "| IV | 5 of 6 (83%) | 3 of 3 (100%) | — | untrained: 3 of 3 |" in text
    assert "| basic | 0.000800 | 0.003631 |" in text
