"""Small rotation and trajectory helpers shared by the robots and the motor layer (pure numpy)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def quat_to_matrix(q: Sequence[float]) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w), as pybullet orders it."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_multiply(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    """Hamilton product a * b of quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def quat_conjugate(q: Sequence[float]) -> tuple[float, float, float, float]:
    """Inverse of a unit quaternion."""
    return (-q[0], -q[1], -q[2], q[3])


def minimum_jerk(tau: float | np.ndarray) -> float | np.ndarray:
    """Minimum-jerk progress s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 for tau clipped to [0, 1].

    Its peak speed is 1.875 times the mean (Flash & Hogan 1985).
    """
    t = np.clip(tau, 0.0, 1.0)
    return t**3 * (10.0 - 15.0 * t + 6.0 * t * t)


class Polyline:
    """A path through waypoints, walked by arc length.

    Parameters
    ----------
    points
        (k, 3) waypoints, k >= 1.
    """

    def __init__(self, points: np.ndarray) -> None:
        self.points = np.asarray(points, dtype=float).reshape(-1, 3)
        seg = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        self.cumulative = np.concatenate([[0.0], np.cumsum(seg)])

    @property
    def length(self) -> float:
        """Total length, metres."""
        return float(self.cumulative[-1])

    def at(self, s: float) -> np.ndarray:
        """The point at fraction ``s`` in [0, 1] of the length."""
        if self.length <= 0.0:
            return self.points[-1].copy()
        d = float(np.clip(s, 0.0, 1.0)) * self.length
        k = int(np.searchsorted(self.cumulative, d, side="right")) - 1
        k = min(max(k, 0), len(self.points) - 2)
        span = self.cumulative[k + 1] - self.cumulative[k]
        u = 0.0 if span <= 0 else (d - self.cumulative[k]) / span
        return self.points[k] + u * (self.points[k + 1] - self.points[k])
