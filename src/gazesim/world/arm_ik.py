"""Inverse kinematics of the humanoid's 4-joint arm (shoulder pitch, roll, yaw; elbow).

Damped least squares on the analytic Jacobian, with joint limits and a weak pull towards the
rest pose in the arm's null space (the elbow's swivel), warm-started from the previous solution.
pybullet's ``calculateInverseKinematics`` is not used: it ignores ``currentPositions`` when it
evaluates the hand (seeded calls came back with the hand far off target), so it cannot be
reseeded without teleporting the arm, and a per-tick warm start is costly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


def rot_x(a: float) -> np.ndarray:
    """Rotation about x by ``a`` radians."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Rotation about y by ``a`` radians."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    """Rotation about z by ``a`` radians."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class ArmKinematics:
    """Geometry of one arm in the world frame.

    Parameters
    ----------
    shoulder
        World position of the shoulder joints (all three share it).
    base_rot
        World rotation of the torso.
    upper_arm, reach
        Shoulder-to-elbow length and elbow-to-hand-centre length, metres.
    lower, upper, rest
        Joint limits and rest angles, radians, in the order pitch, roll, yaw, elbow.
    """

    shoulder: np.ndarray
    base_rot: np.ndarray
    upper_arm: float
    reach: float
    lower: np.ndarray
    upper: np.ndarray
    rest: np.ndarray

    _shoulder: tuple[float, float, float] = field(init=False, repr=False, compare=False)
    _axis0: tuple[float, float, float] = field(init=False, repr=False, compare=False)
    _upper_vec: np.ndarray = field(init=False, repr=False, compare=False)
    _reach_vec: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # what forward() reuses every call: the shoulder and the first joint axis as floats,
        # the two links as vectors
        sx, sy, sz = (float(v) for v in self.shoulder)
        ax, ay, az = (float(v) for v in self.base_rot[:, 1])
        object.__setattr__(self, "_shoulder", (sx, sy, sz))
        object.__setattr__(self, "_axis0", (ax, ay, az))
        object.__setattr__(self, "_upper_vec", np.array([0.0, 0.0, -self.upper_arm]))
        object.__setattr__(self, "_reach_vec", np.array([0.0, 0.0, -self.reach]))

    def _chain(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Hand centre, elbow and the rotations after the first three joints."""
        q0, q1, q2, q3 = q.tolist()
        r1 = self.base_rot @ rot_y(q0)
        r2 = r1 @ rot_x(q1)
        r3 = r2 @ rot_z(q2)
        elbow = self.shoulder + r3 @ self._upper_vec
        hand = elbow + (r3 @ rot_y(q3)) @ self._reach_vec
        return hand, elbow, r1, r2, r3

    def _jacobian(
        self, hand: np.ndarray, elbow: np.ndarray, r1: np.ndarray, r2: np.ndarray, r3: np.ndarray
    ) -> np.ndarray:
        """The 4 x 3 Jacobian rows (joint axis x (hand - joint origin)), in plain floats (a
        numpy cross product costs ~10 us a call)."""
        hx, hy, hz = hand.tolist()
        sx, sy, sz = self._shoulder
        ex, ey, ez = elbow.tolist()
        m1, m2, m3 = r1.tolist(), r2.tolist(), r3.tolist()
        rows = []
        for (ax, ay, az), (ox, oy, oz) in (
            (self._axis0, (sx, sy, sz)),
            ((m1[0][0], m1[1][0], m1[2][0]), (sx, sy, sz)),
            ((m2[0][2], m2[1][2], m2[2][2]), (sx, sy, sz)),
            ((m3[0][1], m3[1][1], m3[2][1]), (ex, ey, ez)),
        ):
            dx, dy, dz = hx - ox, hy - oy, hz - oz
            rows.append([ay * dz - az * dy, az * dx - ax * dz, ax * dy - ay * dx])
        return np.array(rows)

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Hand centre and the 4 x 3 Jacobian rows (d hand / d q_i) for angles ``q``."""
        hand, elbow, r1, r2, r3 = self._chain(np.asarray(q, dtype=float))
        return hand, self._jacobian(hand, elbow, r1, r2, r3)

    def solve(
        self,
        target: np.ndarray,
        seed: np.ndarray,
        *,
        iterations: int = 40,
        tol: float = 5e-4,
        damping: float = 0.02,
        rest_gain: float = 0.05,
    ) -> tuple[np.ndarray, float]:
        """Angles that put the hand at ``target``, and the remaining distance, metres."""
        q = np.clip(np.asarray(seed, dtype=float), self.lower, self.upper)
        damped = _damping(damping)
        eye4 = _EYE4
        tx, ty, tz = np.asarray(target, dtype=float).tolist()
        err = math.inf
        for _ in range(iterations):
            chain = self._chain(q)
            hx, hy, hz = chain[0].tolist()
            e = (tx - hx, ty - hy, tz - hz)
            err = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
            if err < tol:
                break
            jac = self._jacobian(*chain).T  # 3 x 4
            jjt = jac @ jac.T + damped
            pinv = jac.T @ np.linalg.inv(jjt)
            step = pinv @ np.array(e) + rest_gain * (eye4 - pinv @ jac) @ (self.rest - q)
            scale = min(1.0, 0.5 / max(max(map(abs, step.tolist())), 1e-9))
            q = np.clip(q + scale * step, self.lower, self.upper)
        else:
            hx, hy, hz = self._chain(q)[0].tolist()
            e = (tx - hx, ty - hy, tz - hz)
            err = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        return q, err


_EYE4 = np.eye(4)
_DAMPED: dict[float, np.ndarray] = {}


def _damping(damping: float) -> np.ndarray:
    """``damping**2 * I3`` (the same array every call with that damping)."""
    damped = _DAMPED.get(damping)
    if damped is None:
        damped = _DAMPED.setdefault(damping, (damping * damping) * np.eye(3))
    return damped
