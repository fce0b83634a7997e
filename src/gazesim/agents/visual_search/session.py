"""One session of Natale et al. (2007), fig. 14: the toy in the hand, exploration, release, search, reach, grasp.

A session's result says what Table 1 of Natale et al. (2007) count: whether the first detection of the search
was the target (recognised) and after how many saccades, and whether the robot ended up holding
the target after its haptic check (grasp success), with the trials it took.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from gazesim.agents.visual_search.development import BodySchema
from gazesim.agents.visual_search.exploration import explore, place_in_hand, put_down
from gazesim.agents.visual_search.object_model import ObjectModel
from gazesim.agents.visual_search.program import Attending, Program, park_arm
from gazesim.agents.visual_search.robot import Babybot
from gazesim.agents.visual_search.search import give_up_hold, reach_and_grasp, search
from gazesim.attention.image import ImagePipeline, PipelineConfig

__all__ = ["SessionConfig", "SessionResult", "run_session", "yaw_quaternion"]


@dataclass(frozen=True)
class SessionConfig:
    """The parameters of a session (Natale et al. 2007 leave most of them open)."""

    image_size: int = 128
    explore_poses: int = 8
    frames_per_pose: int = 4
    settle_frames: int = 2
    max_saccades: int = 12
    max_trials: int = 2
    colour_tolerance: float = 0.25
    threshold: float = 0.7
    weight_tolerance: float = 0.15
    fine_approach: bool = True
    look_above: float = 0.0
    pipeline: PipelineConfig = PipelineConfig(compensation=0.5)
    """The image pipeline: the magnification compensation at half strength (Natale et al.
    2007 give none; at full strength the edges of a fixated toy fall under the watershed's
    marker level in the fovea and the toy merges with the table into one too-large blob)."""


@dataclass(frozen=True)
class SessionResult:
    """What one session scored (JSON-able through :meth:`as_dict`)."""

    session: int
    target: str
    detected: bool
    recognised: bool
    saccades: int
    first_detection: str
    detection_probability: float
    grasped: bool
    trials: int
    held: str
    explored_frames: int
    model_frames: int
    replaced: bool
    start_s: float
    end_s: float
    searches: tuple[tuple[dict, ...], ...] = ()
    """Each trial's search: per fixation, what the eye landed on and the model's verdict."""
    background_similarity: float | None = None
    """The object model's :meth:`~ObjectModel.background_similarity` (None: no parts)."""
    parts_per_frame: float = 0.0
    """The object model's :attr:`~ObjectModel.parts_per_frame`."""

    def as_dict(self) -> dict:
        return asdict(self)


def yaw_quaternion(deg: float) -> np.ndarray:
    h = math.radians(deg) / 2
    return np.array([0.0, 0.0, math.sin(h), math.cos(h)])


def _lay_out(world, layout: dict[str, tuple[float, float, float]], skip: str) -> None:
    """The experimenter arranges the table (every object upright at its place)."""
    for object_id, (x, y, yaw) in layout.items():
        if object_id != skip:
            world.place(object_id, world.rest_position(object_id, (x, y)), yaw_quaternion(yaw))


def _upright(world, object_id: str) -> bool:
    return float(world.object_axes(object_id)[2, 2]) > math.cos(math.radians(30.0))


def run_session(
    bot: Babybot,
    schema: BodySchema,
    target: str,
    layout: dict[str, tuple[float, float, float]],
    attending: Attending,
    cfg: SessionConfig,
    rng: np.random.Generator,
    *,
    index: int = 0,
) -> Program[SessionResult]:
    """The whole of Natale et al. (2007), fig. 14 for ``target``; returns a :class:`SessionResult`."""
    world = bot.world
    start = world.time
    _lay_out(world, layout, target)
    weight = yield from place_in_hand(bot, target, attending, rng)
    model = ObjectModel(colour_tolerance=cfg.colour_tolerance, threshold=cfg.threshold)
    pipe = ImagePipeline((cfg.image_size, cfg.image_size), cfg.pipeline)
    used = 0
    if weight > 0:
        used = yield from explore(
            bot,
            schema.hand,
            model,
            pipe,
            attending,
            poses=cfg.explore_poses,
            frames=cfg.frames_per_pose,
            settle=cfg.settle_frames,
            look_above=cfg.look_above,
            hand_colour=schema.hand_colour,
        )
    rest = yield from put_down(bot, layout[target][:2], attending)
    replaced = rest is None or not _upright(world, target)
    if replaced:  # the experimenter puts a toy that fell over back on its place
        x, y, yaw = layout[target]
        world.place(target, world.rest_position(target, (x, y)), yaw_quaternion(yaw))
    recognised, saccades, first, probability, grasped, held, trials = False, 0, "none", 0.0, False, "none", 0
    detected = False
    traces: list[list[dict]] = []
    if used:
        for trial in range(1, cfg.max_trials + 1):
            trials = trial
            found = yield from search(
                bot,
                model,
                pipe,
                attending,
                max_saccades=cfg.max_saccades,
                settle=cfg.settle_frames,
                rng=rng,
                hand_colour=schema.hand_colour,
            )
            traces.append(list(found.trace))
            if trial == 1:
                detected = found.found
                first = found.fixated if found.found else "none"
                recognised = found.found and found.fixated == target
                saccades, probability = found.saccades, found.probability
            if not found.found:
                break
            assert found.view is not None
            got = yield from reach_and_grasp(
                bot, schema, found.view, attending, rng=rng, fine_approach=cfg.fine_approach
            )
            felt = bot.held_weight()
            if got and abs(felt - weight) <= cfg.weight_tolerance * weight:
                held = bot.body.holding(bot.hand) or "none"
                grasped = held == target
                break
            yield from give_up_hold(bot, attending, phase="grasp")
    bot.release()
    yield from park_arm(bot, "done")
    return SessionResult(
        session=index,
        target=target,
        detected=bool(detected),
        recognised=bool(recognised),
        saccades=int(saccades),
        first_detection=first,
        detection_probability=float(probability),
        grasped=bool(grasped),
        trials=trials,
        held=held,
        explored_frames=int(used),
        model_frames=int(model.frames) if used else 0,
        replaced=bool(replaced),
        start_s=float(start),
        end_s=float(world.time),
        searches=tuple(tuple(t) for t in traces),
        background_similarity=_finite_or_none(model.background_similarity() if used else float("nan")),
        parts_per_frame=float(model.parts_per_frame) if used else 0.0,
    )


def _finite_or_none(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None
