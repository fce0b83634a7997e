"""What an agent sees: the Stimuli fields, field of view, occlusion, context colours, images."""

import numpy as np
import pytest

from gazesim.world import BlockConfig, CupConfig, World, WorldConfig


def _look(world: World, agent: str, point: np.ndarray, ticks: int = 12) -> None:
    world.humanoid(agent).look_at(point)
    for _ in range(ticks):
        world.step_physics()


def test_perceive_fills_the_stimuli_fields(sighted_world: World) -> None:
    world = sighted_world
    _look(world, "imitator", world.position("cup3"))
    out = world.perceive("imitator")
    n = len(out["ids"])
    assert out["ids"] == world.object_ids + ("demonstrator.hand.left", "demonstrator.hand.right", "demonstrator")
    assert out["kinds"].dtype == np.int8 and out["kinds"].tolist() == [0] * 7 + [1, 1, 2]
    for key, shape in [
        ("positions", (n, 3)),
        ("velocities", (n, 3)),
        ("colours", (n, 3)),
        ("context_colours", (n, 6, 3)),
        ("sizes", (n,)),
        ("visible", (n,)),
    ]:
        assert out[key].shape == shape, key
    assert out["visible"].dtype == bool and out["visible"].all()
    assert ((out["context_colours"] >= 0) & (out["context_colours"] <= 1)).all()
    np.testing.assert_allclose(out["positions"][2], world.position("cup3"))
    np.testing.assert_allclose(out["colours"][7], world.humanoid("demonstrator").cfg.hand_colour)
    own = world.perceive("imitator", include_own_hands=True)["ids"]
    assert "imitator.hand.left" in own and "imitator" not in own


def test_context_colours_read_the_surround(sighted_world: World) -> None:
    world = sighted_world
    _look(world, "imitator", world.position("cup1"))
    out = world.perceive("imitator")
    table = np.array(world.config.table.colour)
    ring = out["context_colours"][0]
    assert (np.abs(ring - table).sum(axis=1) < 1e-9).sum() >= 4, ring
    assert not np.any(np.all(np.isclose(ring, world.colour("cup1")), axis=1)), "a ring never hits its own cup"


def test_stimuli_outside_the_field_of_view_are_not_visible(sighted_world: World) -> None:
    world = sighted_world
    h = world.humanoid("imitator")
    _look(world, "imitator", np.array([h.cfg.position[0], 2.0, 1.1]), ticks=30)
    out = world.perceive("imitator")
    eye, forward = h.eye_pose()
    to = out["positions"] - eye
    angle = np.degrees(np.arccos(to @ forward / np.linalg.norm(to, axis=1)))
    outside = angle > h.cfg.fov_deg / 2
    assert outside[: len(world.object_ids)].sum() >= 5  # looking sideways: most are behind the edge
    assert not out["visible"][outside].any()


@pytest.mark.parametrize("sight", ["analytic", "rays"])
def test_occluder_hides_what_is_behind_it(sight: str) -> None:
    cfg = WorldConfig(
        sight=sight,
        cups=[CupConfig(id="cup1", radius=0.04, height=0.07, colour=(0, 0, 1), position=(0.0, 0.0))],
        blocks=[BlockConfig(id="screen", size=(0.02, 0.3, 0.3), position=(0.15, 0.0))],
        ball=None,
    )
    with World(cfg) as world:
        for agent in world.agent_names:
            world.humanoid(agent).look_at(world.position("cup1"))
        for _ in range(12):
            world.step_physics()
        seen_by_imitator = dict(zip(world.perceive("imitator")["ids"], world.perceive("imitator")["visible"]))
        seen_by_demonstrator = dict(
            zip(world.perceive("demonstrator")["ids"], world.perceive("demonstrator")["visible"])
        )
        assert not seen_by_imitator["cup1"]
        assert seen_by_imitator["screen"]
        assert seen_by_demonstrator["cup1"]


def test_camera_images(world: World) -> None:
    _look(world, "imitator", world.position("cup3"))
    rgb, seg = world.camera_image("imitator", 64, 48)
    assert rgb.shape == (48, 64, 3) and rgb.dtype == np.uint8
    assert seg.shape == (48, 64)
    labels = world.segmentation_labels()
    assert "cup3" in {labels.get(int(u)) for u in np.unique(seg)}
    scene = world.scene_image(80, 60)
    assert scene.shape == (60, 80, 3) and scene.dtype == np.uint8 and scene.std() > 0


def test_the_eye_sees_past_its_own_chest_to_a_near_cup(sighted_world: World) -> None:
    world = sighted_world
    # looking steeply down at the nearest cup, the rays graze the looker's own torso: it is
    # transparent to its own eyes (before, cup1 flickered out of view on every other tick)
    seen = []
    for _ in range(6):
        _look(world, "demonstrator", world.position("cup1"), ticks=4)
        out = world.perceive("demonstrator", include_own_hands=True)
        seen.append(bool(out["visible"][out["ids"].index("cup1")]))
    assert all(seen)


def test_a_percept_keeps_its_values_after_the_next_call() -> None:
    """The analytic sight writes each call's percepts into arrays of that call: a later
    call, of any agents, leaves an earlier percept as it was."""
    world = World(WorldConfig(sight="analytic"))
    try:
        requests = [("demonstrator", False), ("imitator", True)]
        first = world.perceive_many(requests)
        kept = [{k: np.copy(v) for k, v in p.items() if k != "ids"} for p in first]
        world.humanoid("demonstrator").reach("right", world.position("cup1"))
        for _ in range(12):
            world.step_physics()
        world.perceive_many(requests)
        world.perceive_many(requests[::-1])
        for percept, copy in zip(first, kept, strict=True):
            for key, value in copy.items():
                np.testing.assert_array_equal(percept[key], value, err_msg=key)
        for (name, own), percept in zip(requests, world.perceive_many(requests), strict=True):
            alone = world.perceive(name, include_own_hands=own)
            np.testing.assert_array_equal(percept["positions"], alone["positions"])
            np.testing.assert_array_equal(percept["visible"], alone["visible"])
    finally:
        world.close()
