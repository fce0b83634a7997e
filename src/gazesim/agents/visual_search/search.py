"""Visual search, reach and grasp (Natale et al. 2007, fig. 14 frames 7-12; Natale et al. 2005, fig. 5 pictures 7-12).

"The robot has acquired the visual model of the object and starts searching for it in the
visual scene. It selects the blob whose features better match those of the object's main blob
and performs a saccade. After the saccade the model of the object is matched against the blob
that is being fixated and its surrounding. If the match is not positive the search continues
with another blob, otherwise the grasping starts. At the end of the grasp the robot uses haptic
information to detect whether it is holding the object or rather the action failed ... If the
action is successful the robot waits for another object, otherwise it performs another trial."

Search: the image pipeline with the model's central colour as the top-down target (S = a S_td
+ b S_bu), the object-based IOR over the places fixated (points on the table, from the depth at
each blob's centre; the torso does not move, so the world frame is a body-centred one), one
saccade to the most salient eligible blob at a time; only blobs on the table top are
candidates (our choice: the robot knows it searches the table, not its own chest). Reach (Natale et al. 2007,
"Reaching", fig. 11): the reaching map gives the posture for the fixation (pan, tilt, distance); the hand comes along
the line of sight from 10 cm nearer the eye (a waypoint, as Natale et al.'s (2007) "waypoints relative to the final
position of the arm ... to approach the object from the top"), then the closed loop on the hand
model moves the expected hand onto the fixated point in the image (eq. 8-14), then the hand
advances along the line of sight until it touches something, and closes. The haptic check
compares the weight in the hand with the weight felt during exploration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gazesim.agents.visual_search.development import BodySchema
from gazesim.agents.visual_search.exploration import adjacent_to, measurable, object_measurements
from gazesim.agents.visual_search.internal_models import arm_posture, reduced_arm
from gazesim.agents.visual_search.jacobian import closed_loop_approach
from gazesim.agents.visual_search.object_model import Match, ObjectModel
from gazesim.agents.visual_search.program import Attending, Program, move_arm, park_arm, unpark_arm, wait
from gazesim.agents.visual_search.robot import Babybot, View
from gazesim.agents.visual_search.scene import WORKSPACE
from gazesim.attention.image import BlobFrame, BlobIOR, ImagePipeline, next_saccade, opponent_colour, to_cartesian

__all__ = ["Detection", "blob_places", "give_up_hold", "reach_and_grasp", "search"]


@dataclass(frozen=True, eq=False)
class Detection:
    """How a search ended: ``found`` (the model matched at the fixation), the saccades made,
    the scene object of the blob the model matched (by pybullet's mask: for the scores only),
    the view."""

    found: bool
    saccades: int
    fixated: str
    probability: float
    view: View | None
    trace: tuple[dict, ...] = ()
    """Per fixation after a saccade: the saccade's number, what was fixated (pybullet's mask at
    the image centre) and whose blob was matched, whether it was B_c's colour, the parts seen
    around it, P(O | M), the verdict, the saccade winner's saliency."""


def blob_places(view: View, frame: BlobFrame) -> np.ndarray:
    """Where each blob is: the world point seen at its saccade target (:attr:`Blobs.anchor`,
    its centre of mass moved onto it), from the depth there, (n, 3)."""
    w, h = view.size  # the pipeline ran on this view: its pixels are the view's
    uv = frame.blobs.anchor
    u = np.clip(np.rint(uv[:, 0]).astype(int), 0, w - 1)
    v = np.clip(np.rint(uv[:, 1]).astype(int), 0, h - 1)
    xy = np.stack([(2 * u + 1) / w - 1.0, 1.0 - (2 * v + 1) / h], axis=1)
    rays = view.pose.ray(xy)
    depth = view.depth[v, u] / (rays @ view.pose.forward)
    return view.pose.position + rays * depth[:, None]


IOR_COLOUR = 80.0
"""RGB distance (0-255) within which a blob at an inhibited place still shows the colour
recorded there (Natale et al. 2007 do not give it): a block's faces differ by about 60 between
the light and the shade, and the blob seen in the periphery takes a face the fovea did not."""
IOR_PLACE = 0.05
"""Metres within which a blob is at an inhibited place: the points a blob's anchor falls on
differ by a few centimetres from one viewpoint to another; objects lie farther apart."""

START_GAZE = (-0.3, 0.16)
"""Where on the table the eye is when a search starts: the empty far end, beyond the
workspace, so that finding the toy takes at least one saccade."""


def _match_here(model: ObjectModel, blobs, hand_colour: np.ndarray | None = None) -> tuple[Match, int]:
    """The model matched at the fovea: the fixated blob as B_c and the blobs around it
    (Natale et al. 2007: "after the saccade the model of the object is matched against the
    blob that is being fixated and its surrounding"). Returns the match and the blob's row."""
    centre = blobs.central()
    valid = object_measurements(blobs, model.colour_tolerance, hand_colour)
    return model.match(blobs.mean_rgb, centre, adjacent_to(blobs.labels, centre, len(blobs)), valid=valid), centre


def _inhibited(ior: BlobIOR, colours: np.ndarray, places: np.ndarray) -> np.ndarray:
    """(n,) bool: the blobs at a place of the IOR list that show the colour stored for it
    (Natale et al. 2007, "IOR": "inhibition occurs only if the blob presents the same color that
    is stored in the list; in case the object moves or its color changes the location becomes
    available for fixation"). Every blob within :data:`IOR_PLACE` of a listed place with its
    colour (within :data:`IOR_COLOUR`) is inhibited, so that a block seen as two faces is not
    visited face by face; a record stays in the first-in first-out list until five newer
    fixations push it out. The list is not pruned when the nearest blob to a place shows another
    colour (:meth:`BlobIOR.inhibited` does that): from another viewpoint the nearest blob to a
    toy's body is often its cabin or a wheel, and releasing the body then let the eye circle a
    many-coloured toy for the whole search."""
    where, colour = ior.list.positions, ior.list.colours
    out = np.zeros(len(colours), bool)
    if len(where):
        with np.errstate(invalid="ignore"):
            near = np.linalg.norm(places[:, None, :] - where[None, :, :], axis=2) <= IOR_PLACE
            same = np.linalg.norm(colours[:, None, :] - colour[None, :, :], axis=2) <= IOR_COLOUR
        out |= (near & same).any(axis=1)
    return out


CORRECTIVE_REACH = 0.15
"""How near the fovea (normalised image units) a blob of B_c's colour must be for a corrective
saccade when the eye has landed on the table beside it."""


def _corrective(model: ObjectModel, blobs, centre: int, hand_colour: np.ndarray | None, size: int) -> np.ndarray:
    """(n,) bool: the targets of a corrective saccade, the blobs of B_c's colour next to the
    fixated blob when that is of another colour: any, when the fixated blob is a proto-object
    (the eye landed on the toy's other part), those within :data:`CORRECTIVE_REACH` of the
    fovea when it is a piece of the table (the eye landed just beside the blob it aimed at).
    Our choice: a saccade that misses is followed by a small one onto the part the model is of;
    it counts as a saccade, and the model is matched after it, at the fovea."""
    valid = object_measurements(blobs, model.colour_tolerance, hand_colour)
    around = adjacent_to(blobs.labels, centre, len(blobs)) & valid
    if not valid[centre]:
        xy = (2.0 * blobs.anchor + 1.0) / size - 1.0
        around &= np.hypot(xy[:, 0], xy[:, 1]) <= CORRECTIVE_REACH
    out = np.zeros(len(blobs), bool)
    rows = np.flatnonzero(around)
    if len(rows):
        out[rows[model.assign(blobs.mean_rgb[rows]) == model.central_prototype]] = True
    return out


def _blob_object(bot: Babybot, view: View, frame: BlobFrame, pipe: ImagePipeline, row: int) -> str:
    """The scene object a blob is of (for the scores only): the body owning most of the
    pixels the blob covers in pybullet's mask, ``"none"`` for the table, floor and wall."""
    under = to_cartesian(frame.blobs.labels == row + 1, pipe.lp, fill=False).astype(bool)
    uids = view.mask[under]
    uids = uids[uids >= 0]
    if not uids.size:
        return "none"
    label = bot.world.segmentation_labels().get(int(np.bincount(uids).argmax()))
    return "none" if label in (None, "table", "floor") else label


def _on_table(places: np.ndarray, world) -> np.ndarray:
    """Blobs lying on the table: the search is of the table top (the robot's own body, the
    floor beyond and the wall are never candidates)."""
    hx, hy = world.config.table.half_extents
    top = world.table_top
    with np.errstate(invalid="ignore"):
        return (
            (np.abs(places[:, 0]) <= hx)
            & (np.abs(places[:, 1]) <= hy)
            & (places[:, 2] >= top - 0.02)
            & (places[:, 2] <= top + 0.2)
        )


def _observe(
    bot: Babybot, pipe: ImagePipeline, target: np.ndarray, attending: Attending, settle: int, phase: str
) -> Program[tuple[BlobFrame, View]]:
    pipe.reset()
    size = pipe.lp.shape[0]
    frame = view = None
    for _ in range(settle):
        yield phase
        view = bot.look(size)
        frame = pipe.process(view.rgb, target=target)
        attending.update(bot, view)
    assert frame is not None and view is not None
    return frame, view


def search(
    bot: Babybot,
    model: ObjectModel,
    pipe: ImagePipeline,
    attending: Attending,
    *,
    max_saccades: int = 12,
    settle: int = 3,
    rng: np.random.Generator,
    hand_colour: np.ndarray | None = None,
    phase: str = "search",
) -> Program[Detection]:
    """Saccade from blob to blob until the object model matches at the fovea after a saccade
    (none before the first: the search starts on the empty table). Returns a Detection."""
    ior = BlobIOR(5, colour_tolerance=IOR_COLOUR, position_tolerance=IOR_PLACE)
    target = opponent_colour(model.central_colour)  # B_c's colour in the opponent space of eq. 7
    top = bot.world.table_top
    (x0, x1), (y0, y1) = WORKSPACE
    bot.look_at(np.array([START_GAZE[0], START_GAZE[1], top]))
    yield from wait(phase, lambda: bot.body.neck_speed() < 0.05, ticks=40, least=4)
    saccades = 0
    trace: list[dict] = []
    while True:
        frame, view = yield from _observe(bot, pipe, target, attending, settle, phase)
        blobs = frame.blobs
        centre = blobs.central()
        if saccades:  # the model is matched after a saccade, at the blob it brought to the fovea
            match, row = _match_here(model, blobs, hand_colour)
            seen = _blob_object(bot, view, frame, pipe, row)
            trace.append(
                {
                    "saccade": saccades,
                    "fixated": attending.target,
                    "blob_of": seen,
                    "central": match.central_matches,
                    "parts": len(match.prototypes),
                    "probability": round(match.probability, 4),
                    "detected": match.detected,
                    "saliency": round(attending.saliency, 4),
                }
            )
            if match.detected or saccades >= max_saccades:
                return Detection(match.detected, saccades, seen, match.probability, view, tuple(trace))
        places = blob_places(view, frame)
        eligible = ~_inhibited(ior, blobs.mean_rgb, places) & _on_table(places, bot.world)
        eligible &= measurable(blobs, model.colour_tolerance)  # proto-objects, not pieces of the table
        eligible[centre] = False
        if saccades and not match.central_matches:
            beside = _corrective(model, blobs, centre, hand_colour, view.size[0]) & _on_table(places, bot.world)
            beside[centre] = False
            if beside.any():  # a corrective saccade: the eye landed beside the blob it aimed at
                eligible = beside
        k, _ = next_saccade(frame, eligible=eligible)
        if k < 0 or not np.isfinite(places[k]).all():
            point = np.array([rng.uniform(x0, x1), rng.uniform(y0, y1), top])
            attending.saliency = 0.0
        else:
            point = places[k]
            ior.record(blobs.mean_rgb[k], point)  # the place visited, with its blob's colour
            attending.saliency = float(frame.saliency[k]) / 255.0
        bot.look_at(point)
        saccades += 1
        yield from wait(phase, lambda: bot.body.neck_speed() < 0.05, ticks=30, least=3)


def reach_and_grasp(
    bot: Babybot,
    schema: BodySchema,
    view: View,
    attending: Attending,
    *,
    rng: np.random.Generator,
    fine_approach: bool = True,
    phase_reach: str = "reach",
    phase_grasp: str = "grasp",
) -> Program[bool]:
    """Reach for the fixated point, touch, close the hand, lift. Returns True if something is held."""
    pan, tilt = view.head
    dist = view.fovea_distance()
    q_final = schema.reach(np.array([pan, tilt, dist]))
    q_near = schema.reach(np.array([pan, tilt, dist - 0.1]))
    yield from unpark_arm(bot, phase_reach)
    yield from move_arm(bot, q_near, phase_reach, ticks=30)
    yield from move_arm(bot, q_final, phase_reach, ticks=16)
    q = bot.q_arm()
    if fine_approach:
        lo, hi = bot.body.arm_limits(bot.hand)

        def expected(r: np.ndarray) -> np.ndarray:
            return schema.hand.predict_position(arm_posture(r), view.head)

        r, _ = closed_loop_approach(
            expected,
            reduced_arm(q),
            np.zeros(2),
            rng=rng,
            gain=0.5,
            steps=6,
            tolerance=0.02,
            lower=reduced_arm(lo),
            upper=reduced_arm(hi),
        )
        q = arm_posture(r)
        yield from move_arm(bot, q, phase_reach, ticks=10)
    base = schema.reach(np.array([pan, tilt, dist]))
    for extra in (0.01, 0.02, 0.03, 0.04, 0.05, 0.06):
        if bot.touching():
            break
        step = schema.reach(np.array([pan, tilt, dist + extra])) - base
        yield from move_arm(bot, q + step, phase_grasp, ticks=4, settle=8)
    held = bot.grasp()
    yield from wait(phase_grasp, lambda: False, ticks=4)
    yield from move_arm(bot, q_near, phase_grasp, ticks=16)
    return held


def give_up_hold(bot: Babybot, attending: Attending, *, phase: str) -> Program[None]:
    """Open the hand where it is and park the arm (after a failed check)."""
    bot.release()
    yield from park_arm(bot, phase)
    attending.clear()
