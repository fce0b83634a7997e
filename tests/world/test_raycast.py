"""The analytic rays: worked examples per primitive, and agreement with pybullet's rays."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gazesim.world import World, WorldConfig, raycast


def one_primitive(kind: int, size, centre=(0.0, 0.0, 0.0), yaw: float = 0.0, owner: int = -1):
    """A scene of one primitive, the only shape of its frame (turned ``yaw`` about z), with the
    frame's box in the broadphase as :mod:`gazesim.world.shapes` gives it."""
    size = np.array(tuple(size) + (0.0,) * (4 - len(size)) + (np.inf,), dtype=float)  # reach: always tested
    if kind == raycast.SPHERE:
        size[3] = size[0]  # a sphere's margin is its radius
    extent = {raycast.BOX: size[:3], raycast.SPHERE: np.full(3, size[0]), raycast.CYLINDER: size[[0, 0, 1]]}
    half = extent.get(kind, np.full(3, np.inf))
    placed = raycast.place(
        np.array([centre], dtype=float),
        np.array([[0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)]]),
        np.array([0]),
        np.zeros((1, 3)),
        np.eye(3)[None],
        np.zeros((1, 3)),
        np.array([np.inf if kind == raycast.PLANE else 10.0]),
        np.zeros((1, 3)),
        np.array([half], dtype=float),
    )
    return placed, np.array([kind]), size[None], np.array([0, 1]), np.array([owner])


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
    # half extents 0.1, 0.2, 0.3 at (1, 0, 0), margin 1 mm: a ray along x from the origin
    # reaches the face x = 0.9 in one step (the distance over the speed) and is met there
    scene = one_primitive(raycast.BOX, (0.1, 0.2, 0.3, 0.001), centre=(1.0, 0.0, 0.0))
    assert cast_one(scene, (0, 0, 0), (2, 0, 0)) == (0, pytest.approx(0.45, abs=1e-12))
    assert cast_one(scene, (0, 0.25, 0), (2, 0.25, 0))[0] == -1  # passes beside it (0.25 > 0.2)
    assert cast_one(scene, (0, 0, 0), (0.8, 0, 0))[0] == -1  # ends short of it
    assert cast_one(scene, (1, 0, 0), (2, 0, 0))[0] == -1  # starts inside: not met


def _pybullet_shape(client: int, kind: int, size, yaw: float) -> None:
    """The same shape as :func:`one_primitive` builds, made by pybullet (a static body)."""
    if kind == raycast.BOX:
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(size[:3]), physicsClientId=client)
    else:
        col = p.createCollisionShape(p.GEOM_SPHERE, radius=size[0], physicsClientId=client)
    orn = [0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)]
    p.createMultiBody(0, col, -1, [0, 0, 0], orn, physicsClientId=client)


def _meets_exactly(kind: int, size, yaw: float, a: np.ndarray, b: np.ndarray) -> bool:
    """Whether the segment a-b meets the shape itself (a sphere at the origin, or a box turned
    ``yaw`` about z), by plain geometry."""
    if kind == raycast.SPHERE:
        d = b - a
        t = np.clip(-(a @ d) / (d @ d), 0.0, 1.0)
        return bool(np.linalg.norm(a + t * d) <= size[0])
    c, s = np.cos(yaw), np.sin(yaw)
    turn = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # world to box
    return bool(raycast._meets_box(*(turn @ a), *(turn @ (b - a)), *size[:3]))


@pytest.mark.parametrize(
    ("kind", "size", "yaw"),
    [
        (raycast.BOX, (0.1, 0.1, 0.1, 0.001), np.pi / 4),
        (raycast.BOX, (0.1, 0.05, 0.0015, 0.001), 0.3),
        (raycast.SPHERE, (0.05,), 0.0),
    ],
)
def test_near_misses_are_met_as_pybullet_meets_them(kind, size, yaw):
    """Rays just off a shape's surface, at random slants: met exactly where pybullet's ray
    meets them, some of them though they pass outside the shape (Bullet's cast reports a ray
    that comes within 1 mm while approaching it, if the broadphase box lets it in)."""
    rng = np.random.default_rng(7)
    scene = one_primitive(kind, size, yaw=yaw)
    c, sn = np.cos(yaw), np.sin(yaw)
    turn = np.array([[c, -sn, 0.0], [sn, c, 0.0], [0.0, 0.0, 1.0]])  # box to world
    client = p.connect(p.DIRECT)
    ours, theirs, outside = [], [], []
    try:
        _pybullet_shape(client, kind, size, yaw)
        for _ in range(500):
            gap, tilt = rng.uniform(-0.0005, 0.002), rng.uniform(-0.1, 0.1)
            if kind == raycast.SPHERE:  # tangent to the sphere at a random point, pushed out by the gap
                normal = rng.normal(size=3)
                normal /= np.linalg.norm(normal)
                point = (size[0] + gap) * normal
            else:  # along a random face, pushed out by the gap
                axis, sign = rng.integers(3), rng.choice([-1.0, 1.0])
                local = rng.uniform(-1.0, 1.0, 3) * np.asarray(size[:3])
                local[axis] = sign * (size[axis] + gap)
                normal = turn[:, axis] * sign
                point = turn @ local
            along = np.cross(normal, rng.normal(size=3))
            along /= np.linalg.norm(along)
            along = along - tilt * normal  # a little toward the shape or away from it
            a, b = point - 0.3 * along, point + 0.3 * along
            ours.append(cast_one(scene, a, b)[0] == 0)
            theirs.append(p.rayTestBatch([a.tolist()], [b.tolist()], physicsClientId=client)[0][0] >= 0)
            outside.append(not _meets_exactly(kind, size, yaw, a, b))
    finally:
        p.disconnect(client)
    ours, theirs, outside = np.array(ours), np.array(theirs), np.array(outside)
    assert (ours == theirs).mean() >= 0.995
    assert (ours & outside).sum() >= 10  # met though it passes outside the shape
    assert (~ours & outside).sum() >= 10  # and missed


def test_a_rotated_box_is_met_where_its_rotation_puts_it():
    # a box of half extents (0.3, 0.05, 0.05) turned 90 degrees about z lies along y
    scene = one_primitive(raycast.BOX, (0.3, 0.05, 0.05, 0.001), centre=(1.0, 0.0, 0.0), yaw=np.pi / 2)
    assert cast_one(scene, (0, 0, 0), (2, 0, 0)) == (0, pytest.approx(0.95 / 2, abs=1e-12))
    assert cast_one(scene, (0, 0.25, 0), (2, 0.25, 0))[0] == 0  # within its length along y
    assert cast_one(scene, (0, 0.35, 0), (2, 0.35, 0))[0] == -1


def test_a_sphere_is_met_at_its_radius():
    scene = one_primitive(raycast.SPHERE, (0.5, 0.0, 0.0), centre=(0.0, 2.0, 0.0))
    assert cast_one(scene, (0, 0, 0), (0, 4, 0)) == (0, pytest.approx(1.5 / 4, abs=1e-12))
    assert cast_one(scene, (0.51, 0, 0), (0.51, 4, 0))[0] == -1


def test_a_cylinder_is_met_on_its_side_and_its_caps():
    # radius 0.2, half length 0.5 along z, at the origin, margin 1 mm
    scene = one_primitive(raycast.CYLINDER, (0.2, 0.5, 0.0, 0.001))
    assert cast_one(scene, (-1, 0, 0), (1, 0, 0)) == (0, pytest.approx(0.8 / 2, abs=1e-12))  # side at x = -0.2
    assert cast_one(scene, (0, 0, 2), (0, 0, 0)) == (0, pytest.approx(1.5 / 2, abs=1e-12))  # top cap at z = 0.5
    assert cast_one(scene, (0.1, 0, -2), (0.1, 0, 0)) == (0, pytest.approx(1.5 / 2, abs=1e-12))  # bottom cap
    assert cast_one(scene, (-1, 0, 0.6), (1, 0, 0.6))[0] == -1  # above it
    assert cast_one(scene, (0.25, 0, 2), (0.25, 0, -2))[0] == -1  # beside it, parallel to its axis


def test_a_prism_is_met_on_its_faces_not_its_circumscribed_cylinder():
    # a square prism (4 sides) whose core has its vertices at radius 0.2 on the axes, grown by
    # a 1 mm margin: its faces lie 0.2 / sqrt 2 + 0.001 from the axis
    face = 0.2 / np.sqrt(2) + 0.001
    scene = one_primitive(raycast.PRISM, (0.201, 0.501, 4.0, 0.001))
    assert cast_one(scene, (1, 1, 0), (-1, -1, 0)) == (
        0,
        pytest.approx((np.sqrt(2) - face) / (2 * np.sqrt(2)), abs=1e-9),
    )
    # along y at x = 0.15 it meets the face x - y = 0.2 + 0.001 sqrt 2 at y = -0.0514 (the
    # circumscribed cylinder would be met at y = -0.132)
    hit, fraction = cast_one(scene, (0.15, -1, 0), (0.15, 1, 0))
    assert hit == 0
    assert fraction == pytest.approx((1 + 0.15 - 0.2 - 0.001 * np.sqrt(2)) / 2, abs=1e-9)
    assert cast_one(scene, (0.1, -1, 0.6), (0.1, 1, 0.6))[0] == -1  # above it


def test_a_plane_is_met_from_above_only():
    scene = one_primitive(raycast.PLANE, (0.0, 0.0, 0.0))
    assert cast_one(scene, (0, 0, 1), (0, 0, -1)) == (0, pytest.approx(0.5))
    assert cast_one(scene, (0, 0, -1), (0, 0, 1))[0] == -1


def test_the_nearest_of_several_primitives_is_the_hit_and_a_looker_sees_through_its_own():
    placed = raycast.place(
        np.array([[1.0, 0, 0], [2.0, 0, 0]]),
        np.array([[0.0, 0, 0, 1], [0.0, 0, 0, 1]]),
        np.array([0, 1]),
        np.zeros((2, 3)),
        np.array([np.eye(3), np.eye(3)]),
        np.zeros((2, 3)),
        np.array([0.2, 0.2]),
        np.zeros((2, 3)),
        np.full((2, 3), 0.1),
    )
    kinds, sizes = np.array([raycast.SPHERE, raycast.SPHERE]), np.array([[0.1, 0, 0, 0.1, 0.1], [0.1, 0, 0, 0.1, 0.1]])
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
    ball): the same first body and link on at least 99.8 % of them, at the same distance to
    1e-9 m on most and to 0.05 mm on 99 % (Bullet's cast on curved shapes stops a little
    short of where the exact distance would)."""
    with World(WorldConfig()) as world:
        world.step_physics(world.substeps)
        starts, ends = _scene_rays(world, np.random.default_rng(seed), 3000)
        theirs, mine, f_theirs, f_mine = _both(world, starts, ends)
        same = np.array([a == b for a, b in zip(theirs, mine)])
        assert same.mean() >= 0.998, same.mean()
        met = same & (np.array([a[0] for a in theirs]) >= 0)
        assert met.sum() > 1000  # most rays meet something
        apart = (np.abs(f_theirs - f_mine) * np.linalg.norm(ends - starts, axis=1))[met]
        assert np.median(apart) < 1e-9
        assert np.quantile(apart, 0.99) < 5e-5


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_rays_agree_after_the_robots_move_their_arms(seed):
    """Arms in random poses: the moving links (prisms read back from pybullet's convex meshes,
    spheres, boxes) agree with pybullet's rays as at rest."""
    rng = np.random.default_rng(seed)
    with World(WorldConfig()) as world:
        for h in world.humanoids:
            for side in ("left", "right"):
                for j in h.arm_joints[side]:
                    p.resetJointState(h.uid, j, rng.uniform(-1.2, 0.4), physicsClientId=world.client_id)
        starts, ends = _scene_rays(world, rng, 400)
        theirs, mine, _, _ = _both(world, starts, ends)
        assert np.mean([a == b for a, b in zip(theirs, mine)]) >= 0.995


def test_links_are_met_as_pybullet_meets_them_about_their_surface():
    """A half-metre ray passing a hand, a head or an upper arm from 0.5 mm inside its radius
    to 2.5 mm outside it, beside it along the link's axes (and between them for a sphere): met
    or missed as pybullet's ray is, and met at 0.5 mm inside and missed at 2.5 mm outside."""
    with World(WorldConfig()) as world:
        h = world.humanoids[0]
        c = world.client_id
        for link, radius, sphere in (
            (h.hand_link["left"], h.cfg.hand_size / 2, True),
            (h.head_link, h.cfg.head_radius, True),
            (h.link_index["upper_arm_left"], 0.03, False),  # a prism along the link's z
        ):
            state = p.getLinkState(h.uid, link, computeForwardKinematics=1, physicsClientId=c)
            centre, rot = np.array(state[0]), np.array(p.getMatrixFromQuaternion(state[1])).reshape(3, 3)
            along = rot[:, 0]
            for side in (rot[:, 1], (rot[:, 1] + rot[:, 2]) / np.sqrt(2) if sphere else -rot[:, 1]):
                for offset in (-5e-4, 5e-4, 1.5e-3, 2.5e-3):
                    start = centre + (radius + offset) * side - 0.25 * along
                    end = start + 0.5 * along
                    got = p.rayTest(start.tolist(), end.tolist(), physicsClientId=c)[0]
                    theirs = got[0] == h.uid and got[1] == link
                    uid, link_met, _ = world._sight.analytic.cast(start[None], end[None])
                    mine = int(uid[0]) == h.uid and int(link_met[0]) == link
                    assert mine == theirs, (link, offset)
                    if offset < 0:
                        assert mine, link
                    if offset > 2e-3:
                        assert not mine, link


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
