"""The multi-agent API passes PettingZoo's own test suite and gazesim's conformance checks."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, render_test, seed_test

from gazesim import env as gazesim_env
from gazesim.conformance import check_whole_episode_determinism
from gazesim.scenarios import builtin_names

SHORT = {"timing": {"demonstration_s": 1.5, "settle_s": 0.25, "imitation_s": 1.0}}


def short_parallel(**kwargs):
    return gazesim_env.parallel_env("cup-seriation", condition="gaze", **SHORT, **kwargs)


def short_aec(**kwargs):
    return gazesim_env.env("cup-seriation", condition="gaze", **SHORT, **kwargs)


@pytest.mark.parametrize("sight", ["analytic", "rays"])
def test_parallel_api(sight):
    # 200 cycles: past the demonstration (60 ticks) and the settling into the imitation
    parallel_api_test(short_parallel(world={"sight": sight}), num_cycles=200)


# api_test's advice (use one Box, not a Dict observation) comes as UserWarnings; Dict
# observations are legitimate in PettingZoo, so the advice is not an error here.
@pytest.mark.filterwarnings("ignore::UserWarning:pettingzoo.test.api_test")
def test_aec_api():
    api_test(short_aec(), num_cycles=40)


@pytest.mark.parametrize("sight", ["analytic", "rays"])
def test_parallel_seed(sight):
    parallel_seed_test(lambda: short_parallel(world={"sight": sight}), num_cycles=40)


def test_aec_seed():
    seed_test(short_aec, num_cycles=40)


def test_max_cycles_is_honoured():
    from pettingzoo.test import max_cycles_test

    max_cycles_test(gazesim_env)


@pytest.mark.parametrize("name", ["translation", "push-hit", "describe", "crowded-table"])
def test_parallel_api_of_the_other_interaction_scenarios(name):
    parallel_api_test(gazesim_env.parallel_env(name, **SHORT), num_cycles=150)


def test_render_modes():
    render_test(short_aec)


def test_rgb_array_frame_is_an_image():
    env = short_parallel(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    env.close()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.std() > 5, "the scene camera frame is blank"


def test_metadata_and_agents():
    env = short_parallel()
    assert env.metadata["name"] == "gazesim_v0"
    assert env.metadata["is_parallelizable"] is True
    assert set(env.metadata["render_modes"]) == {"human", "rgb_array"}
    assert env.possible_agents == ["demonstrator", "imitator"]
    assert env.observation_space("imitator") is env.observation_space("imitator")
    env.close()


@pytest.fixture(scope="session")
def tiny_transport_model(tmp_path_factory):
    """A seconds-scale block-transport model (one action, one position pair)."""
    from gazesim.scenarios import load_scenario, resolve
    from gazesim.tasks import task_class

    folder = tmp_path_factory.mktemp("models") / "block-transport"
    scenario = resolve(load_scenario("block-transport"), "default", 0)
    return task_class("block-transport").train(scenario, folder, settings="tiny")


def short(name: str, model) -> dict:
    """Overrides that keep an episode of a built-in scenario short."""
    from gazesim.scenarios import load_scenario

    kind = load_scenario(name).task.kind
    if kind == "ball-approach":
        return {"task": {"kind": kind, "rho_cm": [25], "theta_deg": [60, 120]}}
    if kind == "visual-search":
        return {"task": {"kind": kind, "sessions_per_target": 1, "hand_samples": 5, "reach_samples": 5}}
    if kind == "block-transport":
        return {"task": {"kind": kind, "model": str(model), "actions": ["II"], "positions": ["CC", "LC"]}}
    return SHORT


@pytest.mark.parametrize("name", builtin_names())
def test_whole_episode_determinism_for_every_builtin(name, tiny_transport_model):
    """Two envs, same seed, same seeded random actions (an imitator never asking to finish):
    identical to the last step, the end of the episode."""
    make = lambda: gazesim_env.parallel_env(name, **short(name, tiny_transport_model))  # noqa: E731
    steps = check_whole_episode_determinism(make, seed=3, hold={"finish": 0}, max_steps=6000)
    assert 10 < steps < 6000, steps  # the episode ended (by itself or its time limit), before the cap


def test_whole_episode_determinism_with_the_reference_sight():
    """``sight: rays`` (pybullet's rays, the reference) is as deterministic as the default."""
    make = lambda: gazesim_env.parallel_env("cup-seriation", world={"sight": "rays"}, **SHORT)  # noqa: E731
    steps = check_whole_episode_determinism(make, seed=3, hold={"finish": 0}, max_steps=3000)
    assert 10 < steps < 3000, steps


@pytest.mark.slow
def test_whole_episode_determinism_with_the_scripted_policies():
    """The whole cup-seriation, demonstration and imitation, with the scripted policies."""
    steps = check_whole_episode_determinism(
        lambda: gazesim_env.parallel_env("cup-seriation", condition="gaze", seed=1), seed=1, scripted=True
    )
    assert steps > (16.6 + 0.75 + 4) * 40  # the demonstration (16.6 s), the settling and four moves


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="render_mode='video'"):
        short_parallel(render_mode="video")
    with pytest.raises(ValueError, match="max_cycles=0"):
        short_parallel(max_cycles=0)


THREE = """
name: two-watchers
world:
  humanoids:
    - {name: demonstrator, role: demonstrator, position: [-0.47, 0.0], yaw_deg: 0}
    - {name: imitator, role: imitator, position: [0.47, 0.0], yaw_deg: 180}
    - {name: imitator2, role: imitator, position: [0.0, 0.75], yaw_deg: -90}
agents:
  demonstrator: {role: demonstrator, gaze_signal: false, attention: {preset: demonstrator}}
  imitator: {role: imitator, attention: {preset: gaze}}
  imitator2: {role: imitator, gaze_signal: false, attention: {preset: no-gaze}}
task:
  steps:
    - {action: place-into, object: cup1, target: cup2}
timing: {demonstration_s: 1.0, settle_s: 0.25, imitation_s: 0.5}
"""


def test_several_imitators_watch_one_demonstrator(tmp_path):
    path = tmp_path / "three.yaml"
    path.write_text(THREE)
    env = gazesim_env.parallel_env(str(path))
    parallel_api_test(env, num_cycles=30)
    observations, _ = env.reset(seed=0)
    assert env.agents == ["demonstrator", "imitator", "imitator2"]
    observations, *_ = env.step({a: {**env.action_space(a).sample(), "look": 0} for a in env.agents})
    assert observations["imitator"]["partner_gaze_available"] == 1
    assert observations["imitator2"]["partner_gaze_available"] == 0
    # each watcher sees the demonstrator's hands among its stimuli
    for name in ("imitator", "imitator2"):
        assert "demonstrator.hand.right" in env.stimuli(name)
    env.close()
