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


def test_parallel_api():
    parallel_api_test(short_parallel(), num_cycles=60)


# api_test's advice (use one Box, not a Dict observation) comes as UserWarnings; Dict
# observations are legitimate in PettingZoo, so the advice is not an error here.
@pytest.mark.filterwarnings("ignore::UserWarning:pettingzoo.test.api_test")
def test_aec_api():
    api_test(short_aec(), num_cycles=40)


def test_parallel_seed():
    parallel_seed_test(short_parallel, num_cycles=40)


def test_aec_seed():
    seed_test(short_aec, num_cycles=40)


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


@pytest.mark.parametrize("name", builtin_names())
def test_whole_episode_determinism_for_every_builtin(name):
    """Two envs, same seed, same seeded random actions: identical to the last step."""
    steps = check_whole_episode_determinism(
        lambda: gazesim_env.parallel_env(name, **SHORT), seed=3
    )
    assert steps >= 40


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="render_mode='video'"):
        short_parallel(render_mode="video")
    with pytest.raises(ValueError, match="max_cycles=0"):
        short_parallel(max_cycles=0)
