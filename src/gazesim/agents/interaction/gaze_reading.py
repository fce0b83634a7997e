"""Reading the partner's gaze from its head, instead of being told its attention's winner.

In the attention-framework paper (n.d.) the partner's gaze is a top-down unit set to 1 at the
referred location (eq. 4), read from the simulation; ``gaze_estimate: oracle`` keeps that: the
partner's previous attention winner, as an exact point, whether or not its head is in view.
``gaze_estimate: head`` is what an observer can have instead: while the partner's head is
visible to it, the direction the partner's eye points (its head's forward axis, which lags
its attention as the neck turns), perceived with angular noise, followed into the scene to the
first surface it meets; that point is the referred location (``gaze_match: surface``). With
``gaze_match: angle`` the referred location is instead the visible stimulus the perceived
direction points at most nearly (:func:`pointed_at`), if within ``gaze_match_deg`` of it: what
the gaze points at rather than where its line first meets a surface, so that an error across
the line of sight moves the referent by an angle, not by the run of a shallow ray over the
table. By default nothing is filtered:
each tick's reading stands alone. With ``gaze_filter_s`` > 0 the observer integrates its
readings over time (:class:`GazeSmoothing`): the direction it follows is an exponential average
of the readings while the head stays in view, which cuts the noise by averaging and, by the
same token, trails a turn of the partner's eyes by about that time constant (a lag).

People judge the direction of another's gaze to a few degrees: the just-noticeable deviation
of a looker's gaze from the observer's face is about 1–3° at 1–2 m (Gibson & Pick 1963;
Cline 1967), and judgements of where a face looks on a table in front of it scatter by a few
degrees more (triadic gaze; Symons, Lee, Cedrone & Nishimura 2004). The default noise,
σ = 3° about each of two axes across the line of sight, stands for that.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "GAZE_MATCH_DEG",
    "GAZE_NOISE_DEG",
    "REACH_M",
    "GazeSmoothing",
    "partner_gaze_ray",
    "perturbed_direction",
    "pointed_at",
    "read_partner_gaze",
]

GAZE_NOISE_DEG = 3.0
"""Default standard deviation of the perceived gaze direction, degrees per axis."""

GAZE_MATCH_DEG = 8.0
"""Default ``gaze_match_deg``: how far, in degrees, the perceived gaze may pass from a stimulus
that it still points at (``gaze_match: angle``; a chosen setting, swept in
``benchmarks/bench_gaze_noise.py``)."""

REACH_M = 3.0
"""How far along the perceived gaze a referred location is looked for, metres."""


def _across(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors perpendicular to ``direction`` and to each other."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(direction[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = np.cross(direction, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(direction, u)


def perturbed_direction(direction: np.ndarray, sigma_rad: float, rng: np.random.Generator) -> np.ndarray:
    """``direction`` (a unit vector) turned by two independent normal angles of standard
    deviation ``sigma_rad``, about two axes across it: the perceived direction of a gaze.

    The turn is exact for each angle (``cos a · d + sin a · u``, then the same about ``v``), so
    the angle between the true and the perceived direction is distributed as the norm of two
    normal angles (a Rayleigh distribution of scale ``sigma_rad``) for small ``sigma_rad``.
    Two numbers are drawn from ``rng`` whatever ``sigma_rad`` is, so the stream does not
    depend on the noise level.
    """
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    a, b = rng.normal(0.0, 1.0, 2) * sigma_rad
    u, v = _across(d)
    d = math.cos(a) * d + math.sin(a) * u
    d = math.cos(b) * d + math.sin(b) * v
    return d / np.linalg.norm(d)


class GazeSmoothing:
    """An observer's running estimate of its partner's gaze direction: each reading moves it a
    share ``1 - exp(-dt / tau_s)`` of the way (an exponential average of time constant
    ``tau_s`` at control period ``dt``); it starts again from the first reading after the head
    was out of view."""

    def __init__(self, tau_s: float, dt: float) -> None:
        if tau_s <= 0 or dt <= 0:
            raise ValueError(f"tau_s={tau_s}, dt={dt}: expected positive times")
        self.weight = 1.0 - math.exp(-dt / tau_s)
        self.direction: np.ndarray | None = None

    def update(self, reading: np.ndarray) -> np.ndarray:
        """The estimate after one more reading (a unit vector)."""
        if self.direction is None:
            estimate = np.asarray(reading, dtype=float)
        else:
            estimate = (1.0 - self.weight) * self.direction + self.weight * np.asarray(reading, dtype=float)
        self.direction = estimate / np.linalg.norm(estimate)
        return self.direction

    def reset(self) -> None:
        """The head went out of view: the next reading starts the estimate again."""
        self.direction = None


def partner_gaze_ray(
    world: Any,
    partner: str,
    head_visible: bool,
    sigma_deg: float,
    rng: np.random.Generator,
    *,
    smoothing: GazeSmoothing | None = None,
) -> tuple[np.ndarray, np.ndarray] | None:
    """The gaze of ``partner`` as the observer perceives it: its eye's position and forward
    axis turned by ``sigma_deg`` of angular noise (and averaged over time by ``smoothing``, if
    given); None when its head is out of view. The noise is drawn only while the head is in
    view."""
    if not head_visible:
        if smoothing is not None:
            smoothing.reset()
        return None
    eye, forward = world.humanoid(partner).eye_pose()
    seen = perturbed_direction(forward, math.radians(sigma_deg), rng)
    if smoothing is not None:
        seen = smoothing.update(seen)
    return eye, seen


def pointed_at(
    eye: np.ndarray, direction: np.ndarray, positions: np.ndarray, candidates: np.ndarray, max_angle_rad: float
) -> int | None:
    """The candidate a gaze from ``eye`` along the unit vector ``direction`` points at: the row
    of ``positions`` (n, 3) among ``candidates`` (n bool) whose direction from the eye makes
    the smallest angle with the gaze, if that angle is at most ``max_angle_rad``; else None.

    >>> pointed_at(np.zeros(3), np.array([1.0, 0.0, 0.0]),
    ...            np.array([[1.0, 0.2, 0.0], [1.0, 0.05, 0.0], [1.0, 0.0, 0.0]]),
    ...            np.array([True, True, False]), math.radians(5.0))
    1
    """
    offsets = np.asarray(positions, dtype=float) - np.asarray(eye, dtype=float)
    norms = np.linalg.norm(offsets, axis=1)
    usable = np.asarray(candidates, dtype=bool) & (norms > 0)
    if not usable.any():
        return None
    cosines = np.full(len(offsets), -np.inf)
    cosines[usable] = offsets[usable] @ np.asarray(direction, dtype=float) / norms[usable]
    best = int(np.argmax(cosines))
    return best if cosines[best] >= math.cos(max_angle_rad) else None


def read_partner_gaze(
    world: Any,
    partner: str,
    head_visible: bool,
    sigma_deg: float,
    rng: np.random.Generator,
    *,
    smoothing: GazeSmoothing | None = None,
) -> np.ndarray | None:
    """Where the observer sees ``partner`` look: the first surface along its eye's forward
    axis, perceived with ``sigma_deg`` of angular noise (and averaged over time by
    ``smoothing``, if given); None when its head is out of view or the gaze meets nothing
    within :data:`REACH_M` (``gaze_match: surface``). The noise is drawn only while the head is
    in view."""
    ray = partner_gaze_ray(world, partner, head_visible, sigma_deg, rng, smoothing=smoothing)
    if ray is None:
        return None
    eye, seen = ray
    return world.first_hit(partner, eye, eye + REACH_M * seen)
