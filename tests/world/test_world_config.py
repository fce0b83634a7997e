"""The scene configuration: defaults, validation messages, mirroring."""

import pytest
from pydantic import ValidationError

from gazesim.world.config import (
    BlockConfig,
    CupConfig,
    WorldConfig,
    mirrored,
    standard_scene,
)


def _cup(cid: str, xy: tuple[float, float], r: float = 0.03) -> CupConfig:
    return CupConfig(id=cid, radius=r, height=0.06, colour=(1, 0, 0), position=xy)


def test_standard_scene_is_the_default() -> None:
    cfg = standard_scene()
    assert cfg == WorldConfig()
    assert [c.id for c in cfg.cups] == ["cup1", "cup2", "cup3", "cup4", "cup5"]
    radii = [c.radius for c in cfg.cups]
    assert radii == sorted(radii) and len(set(radii)) == 5
    assert all(c.position[0] < 0 for c in cfg.cups), "cups start on the demonstrator's half"
    roles = {h.role: h for h in cfg.humanoids}
    assert roles["demonstrator"].position[0] < 0 < roles["imitator"].position[0]
    assert cfg.substeps == 6


@pytest.mark.parametrize(
    ("update", "match"),
    [
        pytest.param({"cups": [_cup("cup3", (0.9, 0.1))]}, r"cup3 at \(0.9, 0.1\) is off the table top \(x in \[-0.35, 0.35\]\)", id="off-x"),
        pytest.param({"cups": [_cup("cup1", (0.0, 0.49))]}, r"cup1 .* off the table top \(y in", id="off-y"),
        pytest.param(
            {"cups": [_cup("cup2", (0.0, 0.0))], "blocks": [BlockConfig(id="block-red", position=(0.03, 0.0))]},
            "cup2 and block-red overlap", id="overlap",
        ),
        pytest.param({"cups": [_cup("cup1", (0.0, 0.2)), _cup("cup1", (0.0, -0.2))]}, "duplicate ids: cup1", id="duplicate"),
        pytest.param({"control_hz": 50}, "not a multiple of control_hz", id="rates"),
    ],
)
def test_layout_errors_name_the_objects(update: dict, match: str) -> None:
    data = {**WorldConfig().model_dump(), **{k: ([x.model_dump() for x in v] if isinstance(v, list) else v) for k, v in update.items()}}
    with pytest.raises(ValidationError, match=match):
        WorldConfig.model_validate(data)


@pytest.mark.parametrize(
    "bad",
    [
        pytest.param({"radius": -0.01}, id="negative-radius"),
        pytest.param({"colour": (1.2, 0, 0)}, id="colour-range"),
        pytest.param({"handle": True}, id="unknown-key"),
    ],
)
def test_cup_fields_are_bounded(bad: dict) -> None:
    fields = {"id": "cup1", "radius": 0.03, "height": 0.06, "colour": (1, 0, 0), "position": (0, 0)}
    with pytest.raises(ValidationError):
        CupConfig(**{**fields, **bad})


def test_mirrored_flips_objects_not_robots() -> None:
    cfg = WorldConfig()
    m = mirrored(cfg)
    for a, b in zip(cfg.cups, m.cups, strict=True):
        assert b.position == (-a.position[0], a.position[1])
    assert m.humanoids == cfg.humanoids
    assert mirrored(m) == cfg
