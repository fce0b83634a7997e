"""What an agent sees: the stimuli in its field of view and not occluded, with their features.

One ``rayTestBatch`` per call covers every stimulus: ``OCCLUSION_SAMPLES`` rays from the eye to
points of the stimulus (visible when one of them first hits the stimulus itself, seed 004
eq. 1) and ``CONTEXT_POINTS`` rays through a ring at ``CONTEXT_SCALE`` times its radius around
it (the ring's radius scales the stimulus's bounding sphere, so a context ray never
touches the stimulus itself), perpendicular to the line of sight, whose first hits give the context colours (seed 004
eq. 2: table top, another object, a hand, or the background when nothing is hit).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

OCCLUSION_SAMPLES = 3
CONTEXT_POINTS = 6
CONTEXT_SCALE = 1.3
CONTEXT_REACH = 0.35
"""How far past the ring a context ray looks before it reports the background, metres."""

KIND_CODES = {"object": 0, "hand": 1, "agent": 2}


@dataclass(frozen=True)
class StimulusSet:
    """The fixed list of stimuli one agent perceives, with their constant features.

    ``kinds`` holds the codes of ``KIND_CODES``; ``targets`` holds the (body uid, link index) a ray must hit for a stimulus to count as
    seen; ``radii`` and ``half_heights`` size the sample points.
    """

    ids: tuple[str, ...]
    kinds: np.ndarray
    colours: np.ndarray
    sizes: np.ndarray
    radii: np.ndarray
    half_heights: np.ndarray
    targets: np.ndarray


def _frame(directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit side and up vectors perpendicular to each line of sight (n, 3)."""
    dx, dy, dz = directions[:, 0], directions[:, 1], directions[:, 2]
    norm = np.hypot(dx, dy)
    ok = norm > 1e-6
    safe = np.where(ok, norm, 1.0)
    # side = d x z (horizontal); up = side x d
    sx, sy = np.where(ok, dy / safe, 0.0), np.where(ok, -dx / safe, 1.0)
    side = np.stack([sx, sy, np.zeros_like(sx)], axis=1)
    up = np.stack([sy * dz, -sx * dz, sx * dy - sy * dx], axis=1)
    return side, up


def ray_plan(
    eye: np.ndarray, positions: np.ndarray, stimuli: StimulusSet
) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of every ray: per stimulus, the occlusion rays then the context rays."""
    delta = positions - eye
    dist = np.maximum(np.linalg.norm(delta, axis=1, keepdims=True), 1e-6)
    d = delta / dist
    side, up = _frame(d)
    r = stimuli.radii[:, None]
    hh = stimuli.half_heights[:, None]
    samples = np.stack(
        [positions + 0.5 * hh * up, positions + 0.6 * r * side, positions - 0.6 * r * side], axis=1
    )
    ends_occ = samples + (d * np.maximum(r, hh))[:, None, :]
    angles = np.arange(CONTEXT_POINTS) * (2.0 * np.pi / CONTEXT_POINTS)
    ring = (
        np.cos(angles)[None, :, None] * side[:, None, :]
        + np.sin(angles)[None, :, None] * up[:, None, :]
    ) * (CONTEXT_SCALE * np.hypot(r, hh))[:, :, None]
    through = positions[:, None, :] + ring - eye
    length = np.linalg.norm(through, axis=2, keepdims=True)
    ends_ctx = eye + through * (1.0 + CONTEXT_REACH / length)
    ends = np.concatenate([ends_occ, ends_ctx], axis=1).reshape(-1, 3)
    starts = np.broadcast_to(eye, ends.shape)
    return starts, ends


def cast(client: int, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One batched ray test: hit body uids, hit link indices and hit positions."""
    hits = p.rayTestBatch(starts.tolist(), ends.tolist(), numThreads=1, physicsClientId=client)
    uids = np.fromiter((h[0] for h in hits), dtype=np.int64, count=len(hits))
    links = np.fromiter((h[1] for h in hits), dtype=np.int64, count=len(hits))
    where = np.array([h[3] for h in hits], dtype=float).reshape(-1, 3)
    return uids, links, where


def in_field_of_view(eye: np.ndarray, forward: np.ndarray, positions: np.ndarray, fov_deg: float) -> np.ndarray:
    """True where the direction to a stimulus is within half the field of view of ``forward``."""
    delta = positions - eye
    cos = delta @ forward / np.maximum(np.linalg.norm(delta, axis=1), 1e-9)
    return cos >= np.cos(np.radians(fov_deg) / 2.0)
