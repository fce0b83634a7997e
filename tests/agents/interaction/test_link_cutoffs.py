"""The precedence link's cut-offs are scenario inputs (``agents.<imitator>.link_share``,
``min_link_s``) that reach the imitator that recovers the demonstration."""

from __future__ import annotations

import pytest

from gazesim import env as gazesim_env
from gazesim.scenarios import ScenarioError, load_scenario
from gazesim.scenarios.loader import apply_overrides


@pytest.mark.parametrize(
    ("field", "value"), [("link_share", 1.5), ("link_share", -0.1), ("min_link_s", -1.0), ("min_link_s", 1e9)]
)
def test_a_cutoff_out_of_range_is_refused_by_name(field, value):
    with pytest.raises(ScenarioError, match=rf"agents\.imitator\.{field}"):
        apply_overrides(load_scenario("cup-seriation"), {"agents": {"imitator": {field: value}}})


def test_the_scenario_cutoffs_are_the_ones_the_imitator_recovers_with():
    env = gazesim_env.parallel_env(
        "cup-seriation", condition="low-gain", seed=0, agents={"imitator": {"link_share": 0.3, "min_link_s": 0.05}}
    )
    imitator = env.scripted_policies()["imitator"]
    env.close()
    assert (imitator.link_share, imitator.min_link_s) == (0.3, 0.05)
    default = gazesim_env.parallel_env("cup-seriation", condition="low-gain", seed=0)
    imitator = default.scripted_policies()["imitator"]
    default.close()
    assert (imitator.link_share, imitator.min_link_s) == (0.5, 0.2)  # the inputs the core result was measured with
