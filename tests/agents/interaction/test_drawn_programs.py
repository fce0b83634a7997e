"""Demonstrations that need watching: sub-assembly orders drawn per seed, and the two
imitators that never watch (``size-prior``, ``random``) with their chance levels."""

from __future__ import annotations

import itertools
import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from gazesim import env as gazesim_env
from gazesim.agents.interaction.chance import chance_levels
from gazesim.agents.interaction.imitator import ImitatorPolicy
from gazesim.agents.interaction.program import is_seriation_chain, subassembly_orders
from gazesim.runner import simulate
from gazesim.scenarios import ScenarioError, load_scenario
from gazesim.scenarios.loader import apply_overrides
from gazesim.scenarios.schema import Stage, TaskStep
from gazesim.spaces import AgentSpaces, StimulusKind, build_spaces

CHAIN = [TaskStep(action="place-into", object=f"cup{k}", target=f"cup{k + 1}") for k in range(1, 5)]


def test_five_cups_have_23_subassembly_orders_all_but_building_down_one_cup_at_a_time():
    orders = subassembly_orders(4)
    assert len(orders) == 23
    assert (3, 2, 1, 0) not in orders  # 4→5, 3→4, 2→3, 1→2: never a structure moved
    assert (0, 1, 2, 3) in orders and (3, 0, 1, 2) in orders  # the paper's order; 4→5 first


@given(st.integers(min_value=2, max_value=6))
def test_every_order_but_the_descending_one_moves_a_structure(n):
    orders = subassembly_orders(n)
    assert len(orders) == math.factorial(n) - 1
    assert set(orders) == set(itertools.permutations(range(n))) - {tuple(range(n - 1, -1, -1))}
    for order in orders:  # step k moves cup k with cup k-1 inside it when k-1 came first
        where = {step: i for i, step in enumerate(order)}
        assert any(where[k - 1] < where[k] for k in range(1, n))


def test_a_chain_is_each_cup_into_the_next_larger_target_then_object():
    assert is_seriation_chain(CHAIN)
    assert not is_seriation_chain([CHAIN[1], CHAIN[0]])  # not target-then-object
    assert not is_seriation_chain([TaskStep(action="place-into", object="cup3", target="cup2")])
    assert not is_seriation_chain([TaskStep(action="move", object="cup1", to=(0.1, 0.1))])
    assert not is_seriation_chain([])


def test_chance_levels_by_hand_for_three_steps():
    # five orders of three steps; each of the four others is two edits from any other, so
    # agreement 1/3 with the canonical one: (1 + 4/3) / 5 = 7/15
    levels = chance_levels(3)
    assert levels["size-prior"]["recovered_equal"] == pytest.approx(1 / 5)
    assert levels["size-prior"]["recovered_agreement"] == pytest.approx(7 / 15)
    assert chance_levels(4)["random"]["recovered_equal"] == pytest.approx(1 / 23)


def drawn_steps(seed: int) -> list[tuple[str, str]]:
    env = gazesim_env.parallel_env("cup-seriation-drawn", condition="gaze", seed=seed)
    env.reset(seed=seed)
    steps = [(s.object, s.target) for s in env.episode.task.program.steps]
    env.close()
    return steps


def test_each_seed_demonstrates_its_own_drawn_order_and_the_same_seed_the_same():
    drawn = {seed: drawn_steps(seed) for seed in range(8)}
    chain = [(s.object, s.target) for s in CHAIN]
    valid = {tuple(chain[k] for k in order) for order in subassembly_orders(4)}
    assert all(tuple(steps) in valid for steps in drawn.values())
    assert len({tuple(s) for s in drawn.values()}) >= 5  # 8 draws of 23: a repeat or two at most, not one order
    assert drawn_steps(3) == drawn[3]


def test_the_paper_scenario_keeps_its_fixed_order():
    env = gazesim_env.parallel_env("cup-seriation", condition="gaze", seed=5)
    env.reset(seed=5)
    assert [(s.object, s.target) for s in env.episode.task.program.steps] == [(s.object, s.target) for s in CHAIN]
    env.close()


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        pytest.param(
            {
                "task": {
                    "draw_program": True,
                    "steps": [
                        {"action": "place-into", "object": "cup2", "target": "cup3"},
                        {"action": "place-into", "object": "cup1", "target": "cup2"},
                    ],
                }
            },
            r"task\.draw_program: needs a seriation whose steps are a chain",
            id="not-a-chain",
        ),
        pytest.param(
            {"agents": {"demonstrator": {"baseline": "size-prior"}}},
            r"agents\.demonstrator\.baseline: only an imitator of a seriation",
            id="demonstrator-baseline",
        ),
    ],
)
def test_bad_draws_and_baselines_are_refused_by_name(overrides, message):
    with pytest.raises(ScenarioError, match=message):
        apply_overrides(load_scenario("cup-seriation"), overrides)


def baseline_observation(sizes: list[float]) -> tuple[AgentSpaces, dict]:
    ids = tuple(f"cup{k}" for k in range(1, len(sizes) + 1))
    spaces = build_spaces(ids, ids, 4, len(sizes) - 1)
    obs = {
        "kinds": np.full(len(ids), int(StimulusKind.OBJECT)),
        "visible": np.ones(len(ids), np.int8),
        "sizes": np.array(sizes, np.float32),
    }
    return spaces, obs


def policy(spaces: AgentSpaces, baseline: str, rng: np.random.Generator | None = None) -> ImitatorPolicy:
    p = ImitatorPolicy(
        "imitator",
        "demonstrator",
        spaces,
        stage=Stage.SUBASSEMBLY,
        vigilance=0.9,
        control_period=0.025,
        table_half=(0.35, 0.6),
        baseline=baseline,  # fmt: skip
    )
    p.reset(rng)
    return p


def test_the_size_prior_nests_by_perceived_size_whatever_the_ids_say():
    spaces, obs = baseline_observation([0.09, 0.05, 0.13, 0.07, 0.11])  # cup2 smallest, then cup4, cup1, ...
    goals = policy(spaces, "size-prior").baseline_goals(obs)
    assert goals == [("cup2", "cup4", None), ("cup4", "cup1", None), ("cup1", "cup5", None), ("cup5", "cup3", None)]


def test_the_random_baseline_draws_every_subassembly_order_from_its_own_stream():
    spaces, obs = baseline_observation([0.05, 0.07, 0.09, 0.11, 0.13])
    chain = [(f"cup{k}", f"cup{k + 1}") for k in range(1, 5)]
    rng = np.random.default_rng(0)
    seen = Counter()
    for _ in range(1150):
        goals = policy(spaces, "random", rng).baseline_goals(obs)
        seen[tuple((a, t) for a, t, _ in goals)] += 1
    assert set(seen) == {tuple(chain[k] for k in order) for order in subassembly_orders(4)}
    assert min(seen.values()) > 25  # about 50 each
    first = policy(spaces, "random", np.random.default_rng(7)).baseline_goals(obs)
    assert policy(spaces, "random", np.random.default_rng(7)).baseline_goals(obs) == first


@pytest.mark.slow
@pytest.mark.parametrize("baseline", ["size-prior", "random"])
def test_a_baseline_reproduces_its_own_program_and_reports_it_as_recovered(baseline):
    env = gazesim_env.parallel_env("cup-seriation-drawn", condition=baseline, seed=4)
    record, reports = simulate(env, 4)
    env.close()
    report = reports["imitator"]
    assert report["baseline"] == baseline
    assert report["executed_goals"] == report["recovered_sequence"]  # what it did is what it chose
    assert len(report["recovered_sequence"]) == 4
    assert record.task["outcome"]["imitation"]["nested_in_order"]
