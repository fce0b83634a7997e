"""The per-stimulus cull of the ray pass (``raycast._candidates``): it keeps every frame one of
the stimulus's rays can meet, and drops what lies behind the eye, beyond the rays or off the
cone — so casting against the kept frames gives the same hits as against all of them."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gazesim.world import raycast


def candidates(eye, centre, ball, length, frame_centres, frame_radii, owners=None, looker=-1, groups=None) -> list[int]:
    """The kept frames; ``groups`` (one per frame, -1 for none) are tested as one first."""
    frame_centres = np.asarray(frame_centres, dtype=float)
    frame_radii = np.asarray(frame_radii, dtype=float)
    owners = np.full(len(frame_centres), -1) if owners is None else np.asarray(owners)
    groups = np.full(len(frame_centres), -1) if groups is None else np.asarray(groups)
    n_groups = int(groups.max()) + 1
    group_centres, group_radii = np.empty((n_groups, 3)), np.empty(n_groups)
    raycast.group_spheres(groups, frame_centres, frame_radii, group_centres, group_radii)
    out = np.empty(len(frame_centres), dtype=np.int64)
    n = raycast._candidates(
        *map(float, eye), *map(float, centre), ball, length, looker, owners, frame_centres, frame_radii,
        groups, group_centres, group_radii, np.zeros(n_groups, dtype=np.int64), out,
    )  # fmt: skip
    return out[:n].tolist()


def segment_distance(start, end, point) -> float:
    v = end - start
    t = np.clip(np.dot(point - start, v) / np.dot(v, v), 0.0, 1.0)
    return float(np.linalg.norm(point - (start + t * v)))


def test_a_worked_scene_keeps_the_frames_on_the_way_and_drops_the_rest():
    # eye at the origin looking along +x at a stimulus 1 m away, rays within 0.1 m of it,
    # at most 1.5 m long; the cone's half angle is asin(0.1) = 5.74 deg
    frames = [
        (0.5, 0.0, 0.0),  # 0: on the axis, halfway: kept
        (0.5, 0.2, 0.0),  # 1: 0.2 m off the axis at 0.5 m, the cone's radius there 0.05 m: dropped
        (0.5, 0.09, 0.0),  # 2: 0.09 m off, 0.04 m from the cone's surface, radius 0.05: kept
        (-0.3, 0.0, 0.0),  # 3: behind the eye: dropped
        (1.7, 0.0, 0.0),  # 4: on the axis beyond 1.5 m + its radius: dropped
        (1.52, 0.0, 0.0),  # 5: on the axis, its sphere reaches back to 1.47 m: kept
        (0.0, 0.0, 0.02),  # 6: holds the eye: kept
    ]
    radii = [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]
    assert candidates((0, 0, 0), (1, 0, 0), 0.1, 1.5, frames, radii) == [0, 2, 5, 6]


def test_unbounded_frames_are_kept_and_the_lookers_own_dropped():
    frames = [(0.5, 0.0, 0.0), (0.0, 9.0, 0.0), (0.6, 0.0, 0.0)]
    radii = [0.05, np.inf, 0.05]
    got = candidates((0, 0, 0), (1, 0, 0), 0.1, 1.5, frames, radii, owners=[3, -1, -1], looker=3)
    assert got == [1, 2]


def test_an_eye_inside_the_ball_keeps_every_frame_but_its_own():
    frames = [(5.0, 0.0, 0.0), (0.0, -5.0, 0.0), (0.0, 0.0, 5.0)]
    got = candidates((0, 0, 0), (0.05, 0, 0), 0.1, 1.0, frames, [0.1] * 3, owners=[-1, 0, -1], looker=0)
    assert got == [0, 2]


def test_a_group_off_the_cone_is_dropped_whole_and_one_on_it_tested_frame_by_frame():
    frames = [(0.5, 0.5, 0.0), (0.5, 0.6, 0.0), (0.5, 0.0, 0.0), (0.5, 0.2, 0.0)]
    # group 0: two frames 0.5 m off the axis; group 1: one on the axis, one 0.2 m off (dropped)
    got = candidates((0, 0, 0), (1, 0, 0), 0.1, 1.5, frames, [0.05] * 4, groups=[0, 0, 1, 1])
    assert got == [2]


def test_a_groups_sphere_bounds_its_frames():
    frames = np.array([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (5.0, 5.0, 5.0)])
    centres, radii = np.empty((1, 3)), np.empty(1)
    raycast.group_spheres(np.array([0, 0, -1]), frames, np.array([0.1, 0.3, 9.0]), centres, radii)
    assert np.allclose(centres[0], (0.5, 0.0, 0.0)) and radii[0] == pytest.approx(0.8)


point = st.tuples(*[st.floats(-2.0, 2.0)] * 3)


@settings(max_examples=200, deadline=None)
@given(
    eye=point,
    centre=point,
    ball=st.floats(0.01, 0.5),
    past=st.floats(0.0, 0.5),
    seed=st.integers(0, 2**32 - 1),
)
def test_every_frame_a_ray_through_the_ball_can_meet_is_kept(eye, centre, ball, past, seed):
    """Rays from the eye through any point of the ball, stopping there or up to ``past``
    beyond it, as the occlusion and context rays do: a frame whose bounding sphere one of them
    passes is among the candidates."""
    rng = np.random.default_rng(seed)
    eye, centre = np.asarray(eye), np.asarray(centre)
    length = np.linalg.norm(centre - eye) + ball + past
    frames = centre + rng.uniform(-1.5, 1.5, (40, 3))
    radii = rng.uniform(0.01, 0.4, 40)
    groups = rng.integers(-1, 4, 40)  # some frames in one of four groups, some in none
    kept = set(candidates(eye, centre, ball, length, frames, radii, groups=groups))
    for _ in range(60):
        towards = rng.normal(size=3)
        towards = centre + towards / np.linalg.norm(towards) * ball * rng.uniform() ** (1 / 3)
        span = towards - eye
        if np.linalg.norm(span) < 1e-9:
            continue
        end = towards + span / np.linalg.norm(span) * rng.uniform(0.0, past)
        for f in range(len(frames)):
            if segment_distance(eye, end, frames[f]) <= radii[f]:
                assert f in kept, (f, frames[f], radii[f])


def test_height_ranges_bound_each_kind_of_primitive():
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)
    about_x = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])  # 45 deg about x
    kinds = np.array([raycast.BOX, raycast.BOX, raycast.SPHERE, raycast.CYLINDER, raycast.PLANE])
    sizes = np.array(
        [[0.1, 0.2, 0.3, 0.0, 1.0], [0.1, 0.2, 0.3, 0.0, 1.0], [0.05, 0, 0, 0, 1.0], [0.04, 0.1, 0, 0, 1.0], [0] * 5]
    )
    centres = np.array([[0, 0, 1.0], [0, 0, 1.0], [0, 0, 2.0], [0, 0, 0.5], [0, 0, 0.0]])
    rotations = np.array([np.eye(3), about_x, np.eye(3), about_x, np.eye(3)])
    lo, hi = np.empty(5), np.empty(5)
    raycast.z_extents(kinds, sizes, centres, rotations, lo, hi)
    half = np.array([0.3, (0.2 + 0.3) * s, 0.05, (0.04 + 0.1) * s])  # |R[2, i]| times each half extent
    assert np.allclose(hi[:4] - centres[:4, 2], half + raycast._CULL_SLACK)
    assert np.allclose(centres[:4, 2] - lo[:4], half + raycast._CULL_SLACK)
    assert lo[4] == -np.inf and hi[4] == np.inf


def test_a_ray_passing_above_a_box_skips_it_and_one_dipping_into_it_meets_it():
    scene = (
        raycast.place(
            np.zeros((1, 3)),
            np.array([[0.0, 0, 0, 1]]),
            np.array([0]),
            np.zeros((1, 3)),
            np.eye(3)[None],
            np.zeros((1, 3)),
            np.array([np.inf]),
            np.zeros((1, 3)),
            np.array([[0.5, 0.5, 0.1]]),
        ),  # fmt: skip
        np.array([raycast.BOX]),
        np.array([[0.5, 0.5, 0.1, 0.001, np.inf]]),
        np.array([0, 1]),
        np.array([-1]),
    )
    placed, kinds, sizes, first, owners = scene

    def cast(start, end):
        hit, fraction = raycast.first_hits(
            np.array([start], float), np.array([end], float), np.array([-1]), kinds, sizes, placed, first, owners
        )
        return int(hit[0]), float(fraction[0])

    assert cast((-1, 0, 0.2), (1, 0, 0.2)) == (-1, 1.0)
    hit, fraction = cast((-1, 0, 0.2), (1, 0, 0.0))  # enters the top face at z = 0.1, x = 0
    assert hit == 0 and fraction == pytest.approx(0.5)
