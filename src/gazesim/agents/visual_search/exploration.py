"""Learning about an object (Natale et al. 2007, fig. 14 frames 1-6; Natale et al. 2005, fig. 5 pictures 1-4).

"The action starts when an object is placed in the robot's hand and the robot detects pressure
in the palm. This elicits a clutching action of the fingers ... The robot moves the arm to
bring the object close to the cameras and begins its exploration. The object is placed in four
positions with different orientations and backgrounds. During the exploration, the robot
tracks the hand/object; when the object is stationary and fixation is achieved, a few frames
are acquired and the model of the object trained ... At the end of the exploration the object
is released."

Here the experimenter's hand is a teleport of the toy onto the open palm; the clutch is the
world's grasp (a fixed constraint once the hand touches the toy); the four positions are
stereotyped (preprogrammed) arm moves to points in front of the eye, each with the wrist
turning the toy by a quarter turn more; the eye tracks the hand by the hand model; each frame
is one observation of the object model (the central blob at the fovea, the blobs adjacent to
it, the others). The release puts the toy down at its place in the session's layout.
"""

from __future__ import annotations

import math

import numpy as np

from gazesim.agents.visual_search.internal_models import HandModel
from gazesim.agents.visual_search.object_model import ObjectModel, colour_feature
from gazesim.agents.visual_search.program import Attending, Program, move_arm, park_arm, track_hand, unpark_arm, wait
from gazesim.agents.visual_search.robot import Babybot, solve_arm
from gazesim.attention.image import ImagePipeline, blob_adjacency

__all__ = [
    "EXPLORE_POINTS",
    "RECEIVE_POINT",
    "adjacent_to",
    "explore",
    "measurable",
    "object_measurements",
    "place_in_hand",
    "put_down",
]

RECEIVE_POINT = np.array([0.2, 0.12, 0.95])
"""Where the open hand waits for the toy (world frame, in front of the robot's right side)."""
EXPLORE_POINTS = (
    np.array([0.16, 0.1, 0.99]),
    np.array([0.2, 0.2, 0.95]),
    np.array([0.14, 0.02, 0.97]),
    np.array([0.19, 0.14, 1.03]),
    np.array([0.05, 0.1, 0.9]),
    np.array([0.1, 0.22, 0.88]),
    np.array([0.0, 0.15, 0.92]),
    np.array([0.08, 0.02, 0.88]),
)
"""The places the hand holds the toy at: four close to the eye (about 0.3 m in front of it,
Natale et al.'s (2007) "four positions with different orientations and backgrounds"), then four
low over the table, 0.43-0.48 m from the eye and seen from above, as the search will see the
toy lying on the table (our addition: a model learned only at 0.3 m and side-on has not seen
the blobs the toy makes at the search's distances)."""
TURNS = (0.0, 35.0, -35.0, 70.0, 110.0, -70.0, 160.0, -120.0)
"""How far the wrist turns the toy at each place from the orientation it was given in, degrees."""
HELD_MARGIN = 0.1
"""A blob whose depth is more than this beyond the hand's place (metres, by vergence) is not
the held toy: it is background, and counts for P(M | ~O)."""


def _yaw(deg: float) -> np.ndarray:
    h = math.radians(deg) / 2
    return np.array([0.0, 0.0, math.sin(h), math.cos(h)])


def measurable(blobs, tolerance: float) -> np.ndarray:
    """(n,) bool: the proto-objects that can be measurements of the object model: valid
    (neither too small nor too large) and not a fragment of a too-large region of the frame
    (a blob of the colour of the table top or the wall is a piece of the table top or the
    wall, however small)."""
    feats = colour_feature(blobs.mean_rgb)
    ground = feats[~blobs.valid & (blobs.count >= 16)]  # the too-large regions (16+ cells)
    out = blobs.valid.copy()
    if len(ground):
        d = np.linalg.norm(feats[:, None, :] - ground[None, :, :], axis=2)
        out &= d.min(axis=1) > tolerance
    return out


def adjacent_to(labels: np.ndarray, row: int, n: int) -> np.ndarray:
    """(n,) bool: the blobs sharing a boundary with blob ``row``."""
    pairs = blob_adjacency(labels)
    out = np.zeros(n, bool)
    out[pairs[pairs[:, 0] == row, 1]] = True
    out[pairs[pairs[:, 1] == row, 0]] = True
    return out


def place_in_hand(
    bot: Babybot, target: str, attending: Attending, rng: np.random.Generator, *, phase: str = "placed"
) -> Program[float]:
    """Open hand in front, the toy set on the palm, the clutch when the palm feels it.
    Returns the weight felt in the hand (kg), 0.0 if the clutch failed."""
    yield from unpark_arm(bot, phase)
    q, _ = solve_arm(bot.body, bot.hand, RECEIVE_POINT, bot.q_arm())
    yield from move_arm(bot, q, phase, ticks=20)
    world = bot.world
    body = world.object_body(target)
    hand = bot.body.hand_position(bot.hand)
    centre = hand + np.array([0.0, 0.0, bot.body.cfg.hand_size / 2 + body.height / 2 + 0.002])
    world.place(target, centre, _yaw(float(rng.uniform(-180, 180))))
    attending.clear()
    felt = yield from wait(phase, lambda: target in bot.touching(), ticks=30)
    if not felt or not bot.grasp():
        return 0.0
    yield from wait(phase, lambda: False, ticks=4)
    return bot.held_weight()


def explore(
    bot: Babybot,
    hand_model: HandModel,
    model: ObjectModel,
    pipe: ImagePipeline,
    attending: Attending,
    *,
    poses: int = 8,
    frames: int = 4,
    settle: int = 2,
    look_above: float = 0.0,
    hand_colour: np.ndarray | None = None,
    phase: str = "explore",
) -> Program[int]:
    """Hold the toy at ``poses`` places and orientations; train the object model on ``frames``
    frames at each, once the toy is still and fixated: the eye tracks the hand, then moves onto
    the nearest proto-object. A frame whose fixated blob is background (too large, a piece of a
    too-large region, or beyond the hand by depth) or has the hand's own colour (``hand_colour``,
    learned while segmenting the hand) is not a view of the object and is skipped. In a frame,
    the parts are the blobs adjacent to the fixated one at the held toy's depth, and the
    background the blobs farther than the hand by :data:`HELD_MARGIN` (the held toy's own
    blobs that do not touch the central one are neither); the hand's colour is neither.
    Returns the frames used."""
    size = pipe.lp.shape[0]
    used = 0
    start_yaw = 0.0
    held = bot.body.holding(bot.hand)
    if held is not None:
        q = bot.world.orientation(held)
        start_yaw = math.degrees(2 * math.atan2(q[2], q[3]))
    for k, point in enumerate(EXPLORE_POINTS[:poses]):
        bot.body.turn_held(bot.hand, _yaw(start_yaw + TURNS[k % len(TURNS)]))
        q, _ = solve_arm(bot.body, bot.hand, point, bot.q_arm())
        yield from move_arm(bot, q, phase, ticks=16)
        yield from track_hand(bot, hand_model, phase, tolerance=0.05, ticks=50, offset=np.array([0.0, look_above]))
        near = float(np.linalg.norm(point - bot.body.eye_pose()[0])) + HELD_MARGIN
        yield from _onto_the_object(bot, pipe, hand_colour, model.colour_tolerance, near, phase)
        pipe.reset()
        for f in range(settle + frames):
            yield phase
            view = bot.look(size)
            frame = pipe.process(view.rgb)
            attending.update(bot, view, saliency=0.0)
            if f < settle:
                continue
            blobs = frame.blobs
            centre = blobs.central()
            ok, held = _held_blobs(blobs, hand_colour, model.colour_tolerance, view, near)
            if not (ok & held)[centre]:
                continue  # the eye is on the background or on the hand itself
            model.observe(blobs.mean_rgb, centre, blob_adjacency(blobs.labels), valid=ok, held=held)
            used += 1
    return used


def object_measurements(blobs, tolerance: float, hand_colour: np.ndarray | None) -> np.ndarray:
    """(n,) bool: the :func:`measurable` blobs not of the hand's colour (the robot knows its
    hand's colour from segmenting it; a blob of that colour is not taken as evidence for or
    against an object, in exploration and in search alike)."""
    ok = measurable(blobs, tolerance)
    if hand_colour is not None:
        ok &= np.linalg.norm(colour_feature(blobs.mean_rgb) - colour_feature(hand_colour), axis=1) > tolerance
    return ok


def _held_blobs(
    blobs, hand_colour: np.ndarray | None, tolerance: float, view, near: float
) -> tuple[np.ndarray, np.ndarray]:
    """(measurable and not the hand's colour, nearer than ``near`` metres): the proto-objects
    that are measurements, and those at the held toy's depth."""
    ok = object_measurements(blobs, tolerance, hand_colour)
    h, w = view.depth.shape
    u = np.clip(np.rint(blobs.anchor[:, 0]).astype(int), 0, w - 1)
    v = np.clip(np.rint(blobs.anchor[:, 1]).astype(int), 0, h - 1)
    return ok, view.depth[v, u] < near


def _onto_the_object(
    bot: Babybot,
    pipe: ImagePipeline,
    hand_colour: np.ndarray | None,
    tolerance: float,
    near: float,
    phase: str,
    *,
    reach: float = 0.35,
) -> Program[None]:
    """A small saccade from the hand to the nearest proto-object that can be the toy in it
    (within ``reach``, normalised image units, of the centre), unless one is fixated already."""
    size = pipe.lp.shape[0]
    pipe.reset()
    yield phase
    view = bot.look(size)
    blobs = pipe.process(view.rgb).blobs
    ok, held = _held_blobs(blobs, hand_colour, tolerance, view, near)
    ok &= held
    if ok[blobs.central()] or not ok.any():
        return
    xy = np.stack([(2 * blobs.anchor[:, 0] + 1) / size - 1.0, 1.0 - (2 * blobs.anchor[:, 1] + 1) / size], axis=1)
    off = np.where(ok, np.hypot(xy[:, 0], xy[:, 1]), np.inf)
    k = int(np.argmin(off))
    if off[k] <= reach:
        bot.look_towards(xy[k], distance=view.fovea_distance())
        yield from wait(phase, lambda: bot.body.neck_speed() < 0.05, ticks=20, least=3)


def put_down(
    bot: Babybot,
    xy: tuple[float, float],
    attending: Attending,
    *,
    phase: str = "release",
) -> Program[np.ndarray | None]:
    """Drop the held toy over ``xy`` (Natale et al. 2007, fig. 14 frame 7: "the robot drops the object"): carry
    it there a few centimetres above the table, open the hand, pull the hand back from under
    it, park the arm. Returns where the toy came to rest (its centre), or None if none was held."""
    held = bot.body.holding(bot.hand)
    if held is None:
        yield from park_arm(bot, phase)
        return None
    top = bot.world.table_top
    above = np.array([xy[0], xy[1], top + bot.body.cfg.hand_size / 2 + 0.03])
    q, _ = solve_arm(bot.body, bot.hand, above + np.array([0.0, 0.0, 0.1]), bot.q_arm())
    yield from move_arm(bot, q, phase, ticks=24)
    q, _ = solve_arm(bot.body, bot.hand, above, q)
    yield from move_arm(bot, q, phase, ticks=12)
    bot.release()
    attending.clear()
    back = above + 0.12 * (bot.body.shoulder_position(bot.hand) - above) / np.linalg.norm(
        bot.body.shoulder_position(bot.hand) - above
    )
    back[2] = above[2]
    q, _ = solve_arm(bot.body, bot.hand, back, q)
    yield from move_arm(bot, q, phase, ticks=6, settle=4)
    yield from park_arm(bot, phase)
    yield from wait(phase, lambda: np.linalg.norm(bot.world.velocity(held)) < 0.01, ticks=30)
    return bot.world.position(held)
