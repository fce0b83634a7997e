"""The analytic rays: worked examples per primitive, and agreement with pybullet's rays."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gazesim.world import World, WorldConfig, raycast
from gazesim.world.shapes import HULL_MARGIN, URDF_MARGIN


def one_primitive(kind: int, size, centre=(0.0, 0.0, 0.0), rot=None, owner: int = -1):
    """A scene of one primitive in one frame (bounding sphere large enough)."""
    placed = raycast.Placed(
        centres=np.array([centre], dtype=float),
        rotations=np.array([np.eye(3) if rot is None else rot], dtype=float),
        frame_centres=np.array([centre], dtype=float),
        frame_radii=np.array([np.inf if kind == raycast.PLANE else 10.0]),
    )
    size = tuple(size) + (0.0,) * (4 - len(size)) + (np.inf,)  # no bounding sphere: always tested
    return placed, np.array([kind]), np.array([size], dtype=float), np.array([0, 1]), np.array([owner])


def cast_one(scene, start, end, looker: int = -1):
    placed, kinds, sizes, first, owners = scene
    hit, fraction = raycast.first_hits(
        np.array([start], dtype=float),
        np.array([end], dtype=float),
        np.array([looker]),
        kinds,
        sizes,
        placed,
        first,
        owners,
    )
    return int(hit[0]), float(fraction[0])


def test_a_box_is_met_at_its_near_face():
    # half extents 0.1, 0.2, 0.3 at (1, 0, 0): a ray along x from the origin enters at x = 0.9
    scene = one_primitive(raycast.BOX, (0.1, 0.2, 0.3), centre=(1.0, 0.0, 0.0))
    assert cast_one(scene, (0, 0, 0), (2, 0, 0)) == (0, pytest.approx(0.45))
    assert cast_one(scene, (0, 0.25, 0), (2, 0.25, 0))[0] == -1  # passes beside it (0.25 > 0.2)
    assert cast_one(scene, (0, 0, 0), (0.8, 0, 0))[0] == -1  # ends short of it
    assert cast_one(scene, (1, 0, 0), (2, 0, 0))[0] == -1  # starts inside: not met


def test_a_box_with_a_margin_has_rounded_edges_and_corners():
    # half extents 0.1, margin 0.02: the edges are cylinders and the corners spheres of
    # radius 0.02 about the inner box of half extents 0.08
    scene = one_primitive(raycast.BOX, (0.1, 0.1, 0.1, 0.02))
    assert cast_one(scene, (0, 0, 1), (0, 0, -1)) == (0, pytest.approx(0.45))  # a face: unchanged
    assert cast_one(scene, (0.095, 0.095, 1), (0.095, 0.095, -1))[0] == -1  # cuts the sharp corner only
    # at (0.09, 0.09) the corner sphere at (0.08, 0.08, 0.08) is met at z = 0.08 + sqrt(0.02**2 - 2 * 0.01**2)
    assert cast_one(scene, (0.09, 0.09, 1), (0.09, 0.09, -1)) == (
        0,
        pytest.approx((1 - 0.08 - (0.02**2 - 2 * 0.01**2) ** 0.5) / 2),
    )
    # parallel to an edge inside its rounding: the ray along x at (y, z) = (0.09, 0.09) enters
    # through the corner sphere at x = -0.08, the same distance in
    assert cast_one(scene, (-1, 0.09, 0.09), (1, 0.09, 0.09)) == (
        0,
        pytest.approx((1 - 0.08 - (0.02**2 - 2 * 0.01**2) ** 0.5) / 2),
    )


def test_a_rotated_box_is_met_where_its_rotation_puts_it():
    # a box of half extents (0.3, 0.05, 0.05) turned 90 degrees about z lies along y
    rot = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    scene = one_primitive(raycast.BOX, (0.3, 0.05, 0.05), centre=(1.0, 0.0, 0.0), rot=rot)
    assert cast_one(scene, (0, 0, 0), (2, 0, 0)) == (0, pytest.approx(0.95 / 2))
    assert cast_one(scene, (0, 0.25, 0), (2, 0.25, 0))[0] == 0  # within its length along y
    assert cast_one(scene, (0, 0.35, 0), (2, 0.35, 0))[0] == -1


def test_a_sphere_is_met_at_its_radius():
    scene = one_primitive(raycast.SPHERE, (0.5, 0.0, 0.0), centre=(0.0, 2.0, 0.0))
    assert cast_one(scene, (0, 0, 0), (0, 4, 0)) == (0, pytest.approx(1.5 / 4))
    # offset 0.3 from the centre line: enters at y = 2 - sqrt(0.25 - 0.09) = 1.6
    assert cast_one(scene, (0.3, 0, 0), (0.3, 4, 0)) == (0, pytest.approx(1.6 / 4))
    assert cast_one(scene, (0.51, 0, 0), (0.51, 4, 0))[0] == -1


def test_a_cylinder_is_met_on_its_side_and_its_caps():
    # radius 0.2, half length 0.5 along z, at the origin
    scene = one_primitive(raycast.CYLINDER, (0.2, 0.5, 0.0))
    assert cast_one(scene, (-1, 0, 0), (1, 0, 0)) == (0, pytest.approx(0.8 / 2))  # side at x = -0.2
    assert cast_one(scene, (0, 0, 2), (0, 0, 0)) == (0, pytest.approx(1.5 / 2))  # top cap at z = 0.5
    assert cast_one(scene, (0.1, 0, -2), (0.1, 0, 0)) == (0, pytest.approx(1.5 / 2))  # bottom cap
    assert cast_one(scene, (-1, 0, 0.6), (1, 0, 0.6))[0] == -1  # above it
    assert cast_one(scene, (0.25, 0, 2), (0.25, 0, -2))[0] == -1  # beside it, parallel to its axis


def test_a_plane_is_met_from_above_only():
    scene = one_primitive(raycast.PLANE, (0.0, 0.0, 0.0))
    assert cast_one(scene, (0, 0, 1), (0, 0, -1)) == (0, pytest.approx(0.5))
    assert cast_one(scene, (0, 0, -1), (0, 0, 1))[0] == -1


def test_the_nearest_of_several_primitives_is_the_hit_and_a_looker_sees_through_its_own():
    placed = raycast.Placed(
        centres=np.array([[1.0, 0, 0], [2.0, 0, 0]]),
        rotations=np.array([np.eye(3), np.eye(3)]),
        frame_centres=np.array([[1.0, 0, 0], [2.0, 0, 0]]),
        frame_radii=np.array([0.2, 0.2]),
    )
    kinds, sizes = np.array([raycast.SPHERE, raycast.SPHERE]), np.array([[0.1, 0, 0, 0, 0.1], [0.1, 0, 0, 0, 0.1]])
    first, owners = np.array([0, 1, 2]), np.array([3, -1])  # the first belongs to humanoid slot 3
    starts, ends = np.zeros((2, 3)), np.array([[3.0, 0, 0], [3.0, 0, 0]])
    hit, fraction = raycast.first_hits(starts, ends, np.array([0, 3]), kinds, sizes, placed, first, owners)
    assert hit.tolist() == [0, 1]  # another's eyes meet the nearer; slot 3's own eyes pass it
    np.testing.assert_allclose(fraction, [0.9 / 3, 1.9 / 3])


def _scene_rays(world: World, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Rays from eye-like points around the table to points on and above it."""
    angle = rng.uniform(0, 2 * np.pi, n)
    starts = np.c_[0.7 * np.cos(angle), 0.9 * np.sin(angle), rng.uniform(0.9, 1.3, n)]
    top = world.table_top
    targets = np.c_[rng.uniform(-0.4, 0.4, n), rng.uniform(-0.6, 0.6, n), rng.uniform(top - 0.05, top + 0.15, n)]
    ends = starts + 1.4 * (targets - starts)
    return starts, ends


def _both(world: World, starts: np.ndarray, ends: np.ndarray):
    """(uid, link) of the first hit of every ray through pybullet and analytically (no looker)."""
    hits = p.rayTestBatch(starts.tolist(), ends.tolist(), numThreads=1, physicsClientId=world.client_id)
    uids, links, fraction = world._sight.analytic.cast(starts, ends)
    theirs = [(h[0], h[1]) for h in hits]
    mine = list(zip(uids.tolist(), links.tolist()))
    return theirs, mine, np.array([h[2] for h in hits]), fraction


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_rays_meet_what_pybullet_rays_meet(seed):
    """Rays at random through the standard scene (humanoids at rest, five cups, a block, a
    ball): the same first body and link on at least 99 % of them, and at the same distance
    (within the margins) on 98 % of those."""
    with World(WorldConfig()) as world:
        world.step_physics(world.substeps)
        starts, ends = _scene_rays(world, np.random.default_rng(seed), 3000)
        theirs, mine, f_theirs, f_mine = _both(world, starts, ends)
        same = np.array([a == b for a, b in zip(theirs, mine)])
        assert same.mean() >= 0.99, same.mean()
        met = same & (np.array([a[0] for a in theirs]) >= 0)
        assert met.sum() > 1000  # most rays meet something
        apart = (np.abs(f_theirs - f_mine) * np.linalg.norm(ends - starts, axis=1))[met]
        assert np.median(apart) < 1e-9  # exact where nothing grazes
        assert np.mean(apart < HULL_MARGIN + 1e-3) >= 0.98  # the rest meet a surface at a grazing angle


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_rays_agree_after_the_robots_move_their_arms(seed):
    """Arms in random poses: the moving links (cylinders read back from pybullet's convex
    meshes, spheres with their URDF margin) agree with pybullet's rays as at rest."""
    rng = np.random.default_rng(seed)
    with World(WorldConfig()) as world:
        for h in world.humanoids:
            for side in ("left", "right"):
                for j in h.arm_joints[side]:
                    p.resetJointState(h.uid, j, rng.uniform(-1.2, 0.4), physicsClientId=world.client_id)
        starts, ends = _scene_rays(world, rng, 400)
        theirs, mine, _, _ = _both(world, starts, ends)
        assert np.mean([a == b for a, b in zip(theirs, mine)]) >= 0.98


def test_urdf_margins_are_what_pybullet_rays_see():
    """The margins of :mod:`gazesim.world.shapes`: a half-metre ray passing a hand, a head or
    an upper arm 0.5 mm outside its radius plus the margin misses it, 0.5 mm inside meets it
    (pybullet's ray cast is only that exact on spheres)."""
    with World(WorldConfig()) as world:
        h = world.humanoids[0]
        c = world.client_id
        for link, radius, margin in (
            (h.hand_link["left"], h.cfg.hand_size / 2, URDF_MARGIN),
            (h.head_link, h.cfg.head_radius, URDF_MARGIN),
            (h.link_index["upper_arm_left"], 0.03, HULL_MARGIN),
        ):
            state = p.getLinkState(h.uid, link, computeForwardKinematics=1, physicsClientId=c)
            centre, rot = np.array(state[0]), np.array(p.getMatrixFromQuaternion(state[1])).reshape(3, 3)
            side, along = rot[:, 1], rot[:, 0]
            for offset, expect in ((radius + margin + 5e-4, False), (radius + margin - 5e-4, True)):
                start = centre + offset * side - 0.25 * along
                got = p.rayTest(start.tolist(), (start + 0.5 * along).tolist(), physicsClientId=c)[0]
                assert (got[0] == h.uid and got[1] == link) is expect, (link, offset)


@pytest.mark.parametrize("agent", ["imitator", "demonstrator"])
def test_analytic_percepts_match_the_rays_at_rest(agent):
    """Both sights perceive the resting standard scene alike: every visibility flag, and the
    context colours of at least all but one stimulus."""
    with World(WorldConfig()) as world:
        world.humanoid(agent).look_at(world.position("cup3"))
        world.step_physics(3 * world.substeps)
        a = world.perceive_many([(agent, False)], sight="analytic")[0]
        r = world.perceive_many([(agent, False)], sight="rays")[0]
        assert a["ids"] == r["ids"]
        np.testing.assert_array_equal(a["visible"], r["visible"])
        np.testing.assert_allclose(a["positions"], r["positions"], atol=1e-12)
        close = np.abs(a["context_colours"] - r["context_colours"]).max(axis=(1, 2)) <= 0.05
        assert close.sum() >= len(close) - 1


def test_an_unknown_sight_is_named():
    with World(WorldConfig()) as world, pytest.raises(ValueError, match="'eyes'"):
        world.perceive_many([("imitator", False)], sight="eyes")


def test_a_scenario_names_its_sight_and_a_bad_one_is_refused():
    from gazesim.scenarios import ScenarioError, apply_overrides, load_scenario

    base = load_scenario("cup-seriation")
    assert base.world.sight == "analytic"
    assert apply_overrides(base, {"world": {"sight": "rays"}}).world.sight == "rays"
    with pytest.raises(ScenarioError, match="world.sight"):
        apply_overrides(base, {"world": {"sight": "eyes"}})
