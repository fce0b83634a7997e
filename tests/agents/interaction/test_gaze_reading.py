"""Reading the partner's gaze from its head (``gaze_estimate: head``): the perceived direction's
noise, and the referred location where that direction meets the scene."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from gazesim import env as gazesim_env
from gazesim.agents.interaction.gaze_reading import (
    REACH_M,
    GazeSmoothing,
    perturbed_direction,
    pointed_at,
    read_partner_gaze,
)

unit_vectors = st.tuples(*(st.floats(-1, 1) for _ in range(3))).filter(lambda v: np.linalg.norm(v) > 0.1)


@given(unit_vectors, st.floats(0.0, 0.3), st.integers(0, 2**32 - 1))
def test_a_perceived_direction_is_a_unit_vector_near_the_true_one(v, sigma, seed):
    d = np.asarray(v) / np.linalg.norm(v)
    seen = perturbed_direction(d, sigma, np.random.default_rng(seed))
    assert np.linalg.norm(seen) == pytest.approx(1.0)
    a, b = np.random.default_rng(seed).normal(0.0, 1.0, 2) * sigma
    # two exact turns of a and b about perpendicular axes: cos(angle) = cos a cos b
    assert float(seen @ d) == pytest.approx(math.cos(a) * math.cos(b), abs=1e-9)


def test_no_noise_is_the_true_direction_and_draws_as_many_numbers():
    rng = np.random.default_rng(0)
    d = np.array([0.6, 0.0, -0.8])
    assert np.allclose(perturbed_direction(d, 0.0, rng), d)
    assert rng.normal() == np.random.default_rng(0).normal(size=3)[2]  # two drawn, whatever the noise


def test_the_angular_error_is_rayleigh_with_the_given_sigma():
    rng = np.random.default_rng(1)
    d = np.array([0.877, 0.0, -0.479])
    d /= np.linalg.norm(d)
    sigma = math.radians(3.0)
    angles = np.array([math.acos(min(1.0, float(perturbed_direction(d, sigma, rng) @ d))) for _ in range(4000)])
    assert angles.mean() == pytest.approx(sigma * math.sqrt(math.pi / 2), rel=0.04)  # Rayleigh mean
    assert np.median(angles) == pytest.approx(sigma * math.sqrt(2 * math.log(2)), rel=0.05)


@pytest.mark.parametrize("sight", ["analytic", "rays"])
def test_the_referred_location_is_where_the_partners_eye_points(sight):
    env = gazesim_env.parallel_env("cup-seriation", condition="gaze", seed=0, world={"sight": sight})
    env.reset(seed=0)
    world = env.world
    head = world.humanoid("demonstrator")
    eye, forward = head.eye_pose()
    cup = world.position("cup3")
    head.look_at(cup)
    for _ in range(20):
        world.step_physics()
    eye, forward = head.eye_pose()
    exact = read_partner_gaze(world, "demonstrator", True, 0.0, np.random.default_rng(0))
    assert exact is not None
    assert np.linalg.norm(np.cross(exact - eye, forward)) < 1e-6  # on the eye's forward axis
    assert np.linalg.norm(exact[:2] - cup[:2]) < 0.045  # in cup3 (radius 0.042), which it looks at
    noisy = [read_partner_gaze(world, "demonstrator", True, 3.0, np.random.default_rng(s)) for s in range(30)]
    spread = np.array([np.linalg.norm(p - exact) for p in noisy if p is not None])
    distance = float(np.linalg.norm(exact - eye))
    assert 0.3 * distance * math.radians(3.0) < np.median(spread) < 3 * distance * math.radians(3.0)
    assert read_partner_gaze(world, "demonstrator", False, 3.0, np.random.default_rng(0)) is None  # head unseen
    away = world.first_hit("demonstrator", eye, eye + REACH_M * np.array([0.0, 0.0, 1.0]))
    assert away is None  # looking at the sky meets nothing
    env.close()


def test_smoothing_moves_its_estimate_a_share_of_the_way_and_starts_again_after_a_reset():
    smoothing = GazeSmoothing(tau_s=1.0, dt=math.log(2.0))  # weight 1 - exp(-ln 2) = 0.5
    assert smoothing.weight == pytest.approx(0.5)
    assert np.allclose(smoothing.update(np.array([1.0, 0.0, 0.0])), [1.0, 0.0, 0.0])
    half = smoothing.update(np.array([0.0, 1.0, 0.0]))  # halfway, renormalised
    assert np.allclose(half, [math.sqrt(0.5), math.sqrt(0.5), 0.0])
    smoothing.reset()
    assert np.allclose(smoothing.update(np.array([0.0, 0.0, 1.0])), [0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="tau_s=0"):
        GazeSmoothing(tau_s=0.0, dt=0.025)


@pytest.mark.parametrize("tau_s", [0.1, 0.25, 0.5])
def test_smoothing_cuts_the_readings_scatter_as_an_exponential_average_does(tau_s):
    """Readings of a fixed direction with 3 deg of noise: the smoothed estimate scatters by about
    sqrt(w / (2 - w)) of the raw readings' scatter (the stationary variance of an exponential
    average of weight w), against the raw readings as the contrast."""
    dt, sigma = 0.025, math.radians(3.0)
    d = np.array([1.0, 0.0, 0.0])
    rng = np.random.default_rng(7)
    smoothing = GazeSmoothing(tau_s, dt)
    raw, smooth = [], []
    for _ in range(6000):
        seen = perturbed_direction(d, sigma, rng)
        raw.append(math.acos(min(1.0, float(seen @ d))))
        smooth.append(math.acos(min(1.0, float(smoothing.update(seen) @ d))))
    w = smoothing.weight
    ratio = math.sqrt(np.mean(np.square(smooth[500:])) / np.mean(np.square(raw[500:])))
    assert ratio == pytest.approx(math.sqrt(w / (2.0 - w)), rel=0.15)
    assert ratio < 0.6


def test_pointed_at_a_worked_scene():
    # the eye at the origin looks along +x; three cups 1 m away, 0.05 and 0.2 m to the side
    # (2.86 and 11.3 degrees) and one straight ahead that is not a candidate (the partner's head)
    positions = np.array([[1.0, 0.2, 0.0], [1.0, 0.05, 0.0], [1.0, 0.0, 0.0]])
    candidates = np.array([True, True, False])
    forward = np.array([1.0, 0.0, 0.0])
    assert pointed_at(np.zeros(3), forward, positions, candidates, math.radians(8.0)) == 1
    assert pointed_at(np.zeros(3), forward, positions, candidates, math.radians(2.8)) is None  # 2.86 > 2.8
    assert pointed_at(np.zeros(3), forward, positions, np.zeros(3, bool), math.radians(45.0)) is None


@given(
    st.lists(st.tuples(*(st.floats(-2, 2) for _ in range(3))), min_size=1, max_size=8),
    unit_vectors,
    st.floats(0.01, 1.5),
)
def test_pointed_at_is_the_candidate_nearest_in_angle_within_the_tolerance(points, v, tolerance):
    positions = np.array(points) + np.array([0.0, 0.0, 3.0])  # none at the eye
    d = np.asarray(v) / np.linalg.norm(v)
    candidates = np.arange(len(positions)) % 2 == 0
    angles = [
        math.acos(max(-1.0, min(1.0, float((p - 0.0) @ d / np.linalg.norm(p))))) if c else math.inf
        for p, c in zip(positions, candidates, strict=True)
    ]
    found = pointed_at(np.zeros(3), d, positions, candidates, tolerance)
    if found is None:
        assert min(angles) > tolerance - 1e-9
    else:
        assert candidates[found] and angles[found] <= tolerance + 1e-9
        assert angles[found] <= min(angles) + 1e-9
