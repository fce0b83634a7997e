"""Sight with acuity (``perception: acuity``): eccentricity, the linear law's noise, the fovea and
tracking, and a short real run."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from gazesim import env as gazesim_env
from gazesim.agents.interaction import gaze_reading
from gazesim.agents.interaction.acuity import (
    FovealMemory,
    eccentricity_deg,
    linear_law,
    perceive_with_acuity,
    position_sd_m,
    size_log_sd,
)
from gazesim.conformance import check_whole_episode_determinism
from gazesim.scenarios import ScenarioError, apply_overrides, load_scenario, resolve
from gazesim.scenarios.schema import AcuitySpec
from gazesim.tasks.records import PERCEPTION_BRANCH

EYE = np.zeros(3)
FORWARD = np.array([1.0, 0.0, 0.0])
SHORT = {"timing": {"demonstration_s": 3.0, "settle_s": 0.25, "imitation_s": 0.5}}
ACUITY = {"agents": {"imitator": {"perception": "acuity"}}}


def at_eccentricity(e_deg: float, distance: float = 1.0) -> np.ndarray:
    """A point ``distance`` from the eye, ``e_deg`` off the line of sight (in the x-y plane)."""
    e = math.radians(e_deg)
    return distance * np.array([math.cos(e), math.sin(e), 0.0])


def percept(positions, *, visible=None, colour=(0.5, 0.4, 0.3), size=0.08) -> dict:
    """A percept of stimuli at ``positions``, all of one colour and size, moving."""
    positions = np.atleast_2d(np.asarray(positions, float))
    n = len(positions)
    return {
        "ids": tuple(f"s{i}" for i in range(n)),
        "kinds": np.zeros(n, np.int8),
        "positions": positions,
        "velocities": np.tile([0.1, -0.2, 0.05], (n, 1)),
        "colours": np.tile(colour, (n, 1)),
        "context_colours": np.full((n, 6, 3), 0.6),
        "sizes": np.full(n, size),
        "visible": np.ones(n, bool) if visible is None else np.asarray(visible, bool),
    }


def perceive(p: dict, spec: AcuitySpec | None = None, memory: FovealMemory | None = None, seed: int = 0):
    spec = spec or AcuitySpec()
    memory = memory or FovealMemory(len(p["ids"]))
    return perceive_with_acuity(p, EYE, FORWARD, spec=spec, memory=memory, rng=np.random.default_rng(seed))


# worked examples ---------------------------------------------------------------------------


def test_the_eccentricity_of_a_point_30_degrees_off_the_line_of_sight():
    points = np.array([at_eccentricity(30.0, 2.0), [0.0, 0.0, 3.0], [-1.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
    e = eccentricity_deg(EYE, 2.0 * FORWARD, points)  # the line of sight need not be a unit vector
    assert e == pytest.approx([30.0, 90.0, 180.0, 0.0], abs=1e-9)
    moved = eccentricity_deg(np.array([1.0, 2.0, 3.0]), np.array([0.0, 1.0, 1.0]), np.array([[1.0, 2.0, 5.0]]))
    assert moved == pytest.approx([45.0])


def test_the_linear_law_at_the_fovea_at_e2_and_at_twice_e2():
    assert linear_law([0.0, 2.5, 5.0], 0.2, 2.5) == pytest.approx([0.2, 0.4, 0.6])
    # the position sd is the distance times the tangent of that angle
    sd = position_sd_m(np.array([0.0, 2.0]), np.array([2.0, 0.5]), sd0_deg=1.0, e2_deg=2.0)
    assert sd == pytest.approx([2.0 * math.tan(math.radians(1.0)), 0.5 * math.tan(math.radians(2.0))])


@pytest.mark.parametrize(
    ("args", "match"),
    [
        pytest.param((1.0, -0.1, 2.0), "sd0=-0.1", id="negative-sd0"),
        pytest.param((1.0, 0.1, 0.0), "e2_deg=0.0", id="zero-e2"),
    ],
)
def test_bad_law_parameters_are_named(args, match):
    with pytest.raises(ValueError, match=match):
        linear_law(*args)


def test_a_stimulus_inside_the_fovea_has_its_colour_and_size_read_without_noise():
    p = percept([at_eccentricity(1.0), at_eccentricity(20.0)])
    seen = perceive(p, AcuitySpec(foveal_radius_deg=2.5, colour_sd=0.05, size_sd=0.1))
    assert np.array_equal(seen["colours"][0], p["colours"][0]) and seen["sizes"][0] == p["sizes"][0]
    assert np.array_equal(seen["context_colours"][0], p["context_colours"][0])
    assert not np.array_equal(seen["colours"][1], p["colours"][1]) and seen["sizes"][1] != p["sizes"][1]
    assert not np.array_equal(seen["context_colours"][1], p["context_colours"][1])
    assert not np.array_equal(seen["positions"][0], p["positions"][0])  # position noise is never zero


def test_a_tracked_stimulus_keeps_its_foveal_reading_while_visible_and_loses_it_after_one_unseen_tick():
    spec = AcuitySpec(colour_sd=0.05, size_sd=0.1)
    memory = FovealMemory(1)
    rng = np.random.default_rng(4)
    exact = percept([at_eccentricity(0.5)], colour=(0.9, 0.1, 0.2), size=0.1)
    step = lambda p: perceive_with_acuity(p, EYE, FORWARD, spec=spec, memory=memory, rng=rng)  # noqa: E731
    step(exact)  # foveated: resolved and stored
    # the true features change behind the agent's back, so only the stored reading can give the old ones
    far = percept([at_eccentricity(40.0)], colour=(0.2, 0.8, 0.3), size=0.05)
    for _ in range(3):
        seen = step(far)
        assert np.array_equal(seen["colours"][0], exact["colours"][0]) and seen["sizes"][0] == 0.1
    unseen = step({**far, "visible": np.zeros(1, bool)})
    assert np.array_equal(unseen["colours"][0], exact["colours"][0])  # an unseen row: its last reading
    again = step(far)
    assert not np.array_equal(again["colours"][0], exact["colours"][0])  # read peripherally again
    assert again["sizes"][0] not in (0.1, 0.05)
    assert not memory.tracked[0]


# properties --------------------------------------------------------------------------------

eccentricities = st.floats(0.0, 89.0)
positive = st.floats(0.01, 5.0)


@given(eccentricities, eccentricities, st.floats(0.0, 2.0), positive, positive)
def test_every_noise_scale_grows_with_eccentricity(e1, e2, sd0, e2_deg, distance):
    lo, hi = sorted((e1, e2))
    assert linear_law(lo, sd0, e2_deg) <= linear_law(hi, sd0, e2_deg)
    d = np.array([distance])
    assert position_sd_m(np.array([lo]), d, sd0_deg=sd0, e2_deg=e2_deg) <= position_sd_m(
        np.array([hi]), d, sd0_deg=sd0, e2_deg=e2_deg
    )
    assert size_log_sd(np.array([lo]), sd0=sd0, e2_deg=e2_deg) <= size_log_sd(np.array([hi]), sd0=sd0, e2_deg=e2_deg)


def test_the_spread_of_perceived_positions_sizes_and_colours_matches_the_law():
    n, e, distance = 20_000, 30.0, 0.8
    spec = AcuitySpec(position_sd_deg=0.2, e2_deg=2.0, colour_sd=0.005, colour_e2_deg=1.0, size_sd=0.02)
    p = percept(np.tile(at_eccentricity(e, distance), (n, 1)))
    seen = perceive(p, spec)
    tol = 4 / math.sqrt(2 * n)  # four standard errors of a standard deviation, relative
    want = distance * math.tan(math.radians(0.2 * (1 + e / 2.0)))
    assert np.std(seen["positions"] - p["positions"], axis=0) == pytest.approx([want] * 3, rel=tol)
    assert np.std(np.log(seen["sizes"] / p["sizes"])) == pytest.approx(0.02 * (1 + e / 2.0), rel=tol)
    # green (0.4) lies 2.6 sd above 0 and 3.9 below 1: clipping takes 0.5 % of the draws, the sd barely
    colour = np.std(seen["colours"][:, 1] - p["colours"][:, 1])
    assert colour == pytest.approx(0.005 * (1 + e / 1.0), rel=0.02)


visible_masks = st.lists(st.booleans(), min_size=1, max_size=12)


@given(visible_masks, st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.integers(0, 2**32 - 1))
def test_colours_stay_in_the_unit_interval_and_velocities_and_unseen_rows_are_untouched(mask, colour, sd, seed):
    rng = np.random.default_rng(seed)
    n = len(mask)
    directions = rng.normal(size=(n, 3))
    p = percept(directions, visible=mask, colour=(colour, 1.0 - colour, 0.0))
    seen = perceive(p, AcuitySpec(colour_sd=sd, colour_e2_deg=0.5), seed=seed)
    for key in ("colours", "context_colours"):
        assert seen[key].min() >= 0.0 and seen[key].max() <= 1.0
    assert seen["velocities"] is p["velocities"] and seen["visible"] is p["visible"]
    unseen = ~np.asarray(mask)
    for key in ("positions", "colours", "context_colours", "sizes"):
        assert np.array_equal(seen[key][unseen], p[key][unseen])
        assert np.isfinite(seen[key]).all()
    assert (seen["sizes"] > 0).all()


def test_perceiving_leaves_the_given_percept_unchanged():
    p = percept([at_eccentricity(10.0), at_eccentricity(1.0)])
    before = {k: np.copy(v) for k, v in p.items() if k != "ids"}
    perceive(p)
    assert all(np.array_equal(p[k], before[k]) for k in before)


def test_the_same_seed_gives_the_same_percept_and_another_seed_another():
    p = percept([at_eccentricity(e) for e in (0.5, 10.0, 40.0, 70.0)])
    a, b, c = perceive(p, seed=7), perceive(p, seed=7), perceive(p, seed=8)
    for key in ("positions", "colours", "context_colours", "sizes"):
        assert np.array_equal(a[key], b[key])
    assert not np.array_equal(a["positions"], c["positions"]) and not np.array_equal(a["colours"], c["colours"])


# a short real run --------------------------------------------------------------------------


def run_short(**overrides):
    """Step a short cup-seriation (gaze) with its scripted policies; yield after every tick."""
    env = gazesim_env.parallel_env("cup-seriation", condition="gaze", seed=0, **SHORT, **overrides)
    policies = env.scripted_policies()
    obs, infos = env.reset(seed=0)
    for name, policy in policies.items():
        policy.reset(env.policy_rng(name))
    try:
        while env.agents:
            obs, *_, infos = env.step({a: policies[a].act(obs[a], infos[a]) for a in env.agents})
            yield env, obs
    finally:
        env.close()


def position_errors(env, agent: str) -> np.ndarray:
    """How far each visible object the agent perceives is from where the world has it, m."""
    p = env.task.agents[agent].percept
    rows = [i for i, s in enumerate(p["ids"]) if s in env.task.objects and p["visible"][i]]
    true = np.array([env.world.position(p["ids"][i]) for i in rows])
    return np.linalg.norm(p["positions"][rows] - true, axis=1)


def test_a_short_run_with_acuity_perceives_the_imitators_scene_with_noise_and_the_demonstrators_exactly():
    imitator, demonstrator, ticks = [], [], 0
    for env, obs in run_short(**ACUITY):
        ticks += 1
        imitator.extend(position_errors(env, "imitator"))
        demonstrator.extend(position_errors(env, "demonstrator"))
        seen = env.task.agents["imitator"].percept
        assert np.array_equal(obs["imitator"]["positions"], seen["positions"].astype(np.float32))
        assert np.array_equal(obs["imitator"]["colours"], seen["colours"].astype(np.float32))
    assert ticks > 100
    assert max(demonstrator) == 0.0  # the ideal sight: the world's own positions
    assert 0.003 < np.median(imitator) < 0.1  # millimetres near the fovea, centimetres in the periphery
    memory = env.task.agents["imitator"].foveal
    assert memory is not None and memory.tracked.any()  # what it fixated, it resolved


def test_a_run_with_acuity_is_deterministic():
    make = lambda: gazesim_env.parallel_env("cup-seriation", condition="gaze", **SHORT, **ACUITY)  # noqa: E731
    assert check_whole_episode_determinism(make, seed=2, scripted=True) > 100


def test_acuity_draws_nothing_from_the_gaze_reading_stream(monkeypatch):
    """With ``gaze_estimate: head``, each reading of the partner's head takes its two normals from
    the agent's perception stream exactly as without acuity: acuity has a stream of its own."""
    agents = {"imitator": {"perception": "acuity", "gaze_estimate": "head", "gaze_noise_deg": 3.0}}
    expected = np.random.default_rng(np.random.SeedSequence(0, spawn_key=(PERCEPTION_BRANCH, 1)))
    read = gaze_reading.read_partner_gaze
    readings = []

    def checked(world, partner, visible, sigma, rng, **kwargs):
        if visible:
            assert rng.bit_generator.state == expected.bit_generator.state
            expected.normal(0.0, 1.0, 2)
            readings.append(partner)
        return read(world, partner, visible, sigma, rng, **kwargs)

    monkeypatch.setattr("gazesim.agents.interaction.task.read_partner_gaze", checked)
    for _ in run_short(agents=agents):
        pass
    assert len(readings) > 20


@pytest.mark.parametrize(("scenario", "agent"), [("visual-search", "babybot"), ("ball-approach", "rover")])
def test_a_single_robot_task_refuses_acuity_instead_of_ignoring_it(scenario, agent):
    with pytest.raises(ScenarioError, match=f"agents.{agent}.perception: 'acuity' is a demonstrator–imitator option"):
        gazesim_env.parallel_env(scenario, agents={agent: {"perception": "acuity"}})


def test_the_yaml_of_the_docs_turns_acuity_on():
    doc = (Path(__file__).resolve().parents[3] / "docs" / "attention.md").read_text(encoding="utf-8")
    section = doc.split("## Sight with acuity", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```yaml\n(.*?)```", section, flags=re.S)
    scenario = apply_overrides(resolve(load_scenario("cup-seriation"), "gaze", 0), yaml.safe_load(block), label="doc")
    imitator = scenario.agents["imitator"]
    assert imitator.perception == "acuity" and imitator.acuity.colour_e2_deg == 1.0


def test_a_stimulus_out_of_sight_holds_its_last_perceived_reading_not_the_sights():
    memory = FovealMemory(2)
    first = percept([at_eccentricity(30.0), at_eccentricity(40.0)], visible=[True, False])
    seen = perceive(first, memory=memory, seed=1)
    assert not np.array_equal(seen["colours"][0], first["colours"][0])  # read peripherally
    moved = percept([at_eccentricity(30.0, 1.5), at_eccentricity(40.0, 1.5)], visible=[False, False])
    moved["colours"][:] = (0.9, 0.9, 0.9)
    later = perceive(moved, memory=memory, seed=2)
    for key in ("positions", "colours", "context_colours", "sizes"):
        assert np.array_equal(later[key][0], seen[key][0])  # what it last perceived of it
        assert np.array_equal(later[key][1], moved[key][1])  # never seen: as the sight gives it
