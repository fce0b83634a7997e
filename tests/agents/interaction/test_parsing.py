"""The imitator parses the scene before it plans (:meth:`ImitatorPolicy._parse`): it looks at
each object until it has read it stably — the same colour and size on two ticks in view, as
a foveal reading under acuity is and a peripheral one, drawn afresh each tick, is not."""

from __future__ import annotations

import numpy as np

from gazesim.agents.interaction.imitator import ImitatorPolicy
from gazesim.agents.interaction.watching import Watcher
from gazesim.scenarios.schema import Stage
from gazesim.spaces import StimulusKind, build_spaces

IDS = ("cup1", "cup2", "cup3")
COLOURS = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], np.float32)


def policy() -> ImitatorPolicy:
    spaces = build_spaces(IDS, IDS, 4, 2)
    p = ImitatorPolicy(
        "imitator", "demonstrator", spaces, stage=Stage.SUBASSEMBLY, vigilance=0.9, control_period=0.025,
        table_half=(0.35, 0.6), attend_timeout_s=0.5,
    )  # fmt: skip
    p.reset()
    p.watcher = Watcher(IDS, np.full(len(IDS), int(StimulusKind.OBJECT)), "demonstrator", vigilance=0.9)
    return p


def note(p: ImitatorPolicy, obs: dict) -> None:
    assert p.stable is not None
    p.stable.update(obs["colours"], obs["sizes"], obs["visible"])


def observation(rng: np.random.Generator, noisy: set[int]) -> dict:
    colours = COLOURS.copy()
    for i in noisy:  # a peripheral reading: fresh noise on every tick
        colours[i] = np.clip(colours[i] + rng.normal(0.0, 0.2, 3), 0.0, 1.0)
    return {
        "kinds": np.full(len(IDS), int(StimulusKind.OBJECT)),
        "visible": np.ones(len(IDS), np.int8),
        "colours": colours,
        "sizes": np.array([0.06, 0.08, 0.10], np.float32),
    }


def test_an_object_read_only_peripherally_is_looked_at_then_given_up_after_the_timeout():
    p, rng = policy(), np.random.default_rng(0)
    looks: list[str | None] = []
    for k in range(30):  # 0.75 s, cup1 never read stably
        p.t = 0.025 * k
        obs = observation(rng, {0})
        note(p, obs)
        looks.append(p._parse(obs))
    assert set(p.stable.readings) == {1, 2}
    assert looks[:20] == ["cup1"] * 20 and looks[20] is None  # looked for at most attend_timeout_s (0.5 s)
    assert looks[-1] is None and p.unparsed == {0}


def test_parsing_ends_once_every_object_is_read_stably_and_keeps_that_reading():
    p, rng = policy(), np.random.default_rng(1)
    for k, noisy in enumerate([{0}, {0}, {0}, set(), set()]):  # the eye lands on cup1 at tick 3
        p.t = 0.025 * k
        obs = observation(rng, noisy)
        note(p, obs)
        look = p._parse(obs)
    assert look is None and set(p.stable.readings) == {0, 1, 2}
    later = observation(rng, {0})  # cup1 seen peripherally again: its stable reading stands
    note(p, later)
    assert np.array_equal(p.stable.readings[0][0], COLOURS[0])
    assert np.allclose(p._reading(later, 0)[:3], COLOURS[0])
