"""Object-level features: the contrast units of the attention-framework paper (n.d.), eq. 1-3 and the top-down units of
eq. 4.

Every contrast unit goes through the sigmoid F(x) = 1 / (1 + e^-x) ("used for all units",
the attention-framework paper (n.d.), eq. 3), so a unit with no contrast reads F(0) = 0.5, not 0; the weight solver
states its feature ranges in these post-sigmoid terms. Top-down units read 1 on their stimulus and 0
elsewhere (the attention-framework paper, n.d., below eq. 4).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import ArrayLike
from scipy.special import expit

from gazesim.attention._checks import as_float_array, check_positive, check_shape
from gazesim.attention.stimuli import CONTEXT_POINTS, Stimuli, StimulusKind, TopDown

try:  # np.einsum without its Python wrapper, which costs more than the sum for a few stimuli
    from numpy._core.multiarray import c_einsum as _einsum
except ImportError:  # pragma: no cover - a numpy that moved it
    _einsum = np.einsum

__all__ = [
    "FEATURES",
    "SPEED_SCALE",
    "colour_contrast",
    "feature_matrix",
    "motion_contrast",
    "sigmoid",
    "skin_flag",
    "target_colour_distance",
]

FEATURES = ("colour", "motion", "skin", "gaze", "target_colour", "verbal", "task")
"""Column order of :func:`feature_matrix` and of a weight vector."""

SPEED_SCALE = 0.03
"""m/s of speed difference that make one unit of input to the motion contrast's sigmoid."""

MAX_COLOUR_DISTANCE = float(np.sqrt(3.0))
F0, F1 = float(expit(0.0)), float(expit(1.0))
_WIDE = 24  # stimuli from which the colour contrast sums the context point-major
# 0-d float64 constants: for float64 arrays the same products as with Python floats, which
# cost a weak-scalar promotion per call; arrays of another dtype keep the Python floats
_F64 = np.dtype(np.float64)
_SIXTH = np.array(1.0 / CONTEXT_POINTS)
_ZERO = np.array(0.0)
_HAND_CODE = int(StimulusKind.HAND)


def sigmoid(x: ArrayLike) -> np.ndarray:
    """The output function of every unit, F(x) = 1 / (1 + e^-x) (the attention-framework paper, n.d., eq. 3)."""
    return expit(np.asarray(x, dtype=np.float64))


def _visible_mask(visible, n: int) -> np.ndarray:
    mask = np.asarray(visible)
    check_shape("visible", mask, (n,))
    if mask.dtype != np.bool_:
        raise ValueError(f"visible: expected a bool array, got dtype {mask.dtype}")
    return mask


def colour_contrast(colours: ArrayLike, context_colours: ArrayLike, visible: ArrayLike) -> np.ndarray:
    """Colour contrast of each stimulus against its context (the attention-framework paper, n.d., eq. 1-3).

    The reading at the stimulus (eq. 1) and the mean of its N = 6 context readings (eq. 2)
    are RGB vectors, both 0 when the stimulus is not visible; the unit outputs the sigmoid of
    their Euclidean distance (eq. 3).

    Parameters
    ----------
    colours : (n, 3) array in [0, 1]
    context_colours : (n, 6, 3) array in [0, 1]
    visible : (n,) bool array

    Returns
    -------
    (n,) array in [0.5, F(sqrt(3))] = [0.5, 0.8497]; 0.5 for invisible stimuli.

    Examples
    --------
    >>> colour_contrast([[1, 0, 0]], [[[1, 0, 0]] * 6], [True])
    array([0.5])
    """
    c = as_float_array("colours", colours)
    check_shape("colours", c, (None, 3))
    ctx = as_float_array("context_colours", context_colours)
    check_shape("context_colours", ctx, (len(c), CONTEXT_POINTS, 3))
    return _colour_contrast(c, ctx, _visible_mask(visible, len(c)))


def _colour_contrast(c: np.ndarray, ctx: np.ndarray, visible: np.ndarray) -> np.ndarray:
    n, points = ctx.shape[0], ctx.shape[1]
    if n >= _WIDE and c.dtype is _F64 and ctx.dtype is _F64 and c.flags.c_contiguous and ctx.flags.c_contiguous:
        # The same sums as np.add.reduce(ctx, axis=1), point after point, over a point-major
        # copy: a reduction over the middle axis runs 3n inner loops of length N.
        by_point = ctx.reshape(n, points * 3).T.copy().reshape(points, 3, n)
        mean = np.add.reduce(by_point, axis=0).T * (1.0 / points)
        diff = np.subtract(c, mean, out=np.empty(c.shape))  # C order, as einsum's loop expects
    else:
        sums = np.add.reduce(ctx, axis=1)  # eq. 2, the mean of N readings
        diff = c - sums * (_SIXTH if sums.dtype is _F64 and points == CONTEXT_POINTS else 1.0 / points)
    distance = np.sqrt(_einsum("ij,ij->i", diff, diff))
    return expit(distance * visible)


def motion_contrast(velocities: ArrayLike, visible: ArrayLike, *, speed_scale: float = SPEED_SCALE) -> np.ndarray:
    """Motion contrast: how much faster a stimulus moves than the others (the attention-framework paper, n.d., eq. 3).

    The context of stimulus i is the mean speed of the other visible stimuli ("the speeds of
    all objects in the visual image"); the unit outputs F(max(0, s_i - mean_j s_j) /
    speed_scale). The contrast is one-sided (rectified) where eq. 3 takes a distance: with a
    distance, a static cup would gain motion contrast from the demonstrator's moving hand and,
    with two movers, tie them, and no weights could satisfy "any moving object beats any
    static object" (the attention-framework paper, n.d., section 3.2). Invisible stimuli read speed 0 (eq. 1) and are
    left out of the others' context.

    Parameters
    ----------
    velocities : (n, 3) array, m/s
    visible : (n,) bool array
    speed_scale : float > 0, m/s
        The speed difference that gives one unit of sigmoid input.

    Returns
    -------
    (n,) array in [0.5, 1]; exactly 0.5 in a static scene.

    Examples
    --------
    >>> motion_contrast([[0.3, 0, 0], [0, 0, 0], [0, 0, 0]], [True, True, True]).round(3)
    array([1. , 0.5, 0.5])
    """
    v = as_float_array("velocities", velocities)
    check_shape("velocities", v, (None, 3))
    scale = check_positive("speed_scale", speed_scale)
    return _motion_contrast(v, _visible_mask(visible, len(v)), scale)


def _motion_contrast(v: np.ndarray, visible: np.ndarray, scale: float) -> np.ndarray:
    speed = np.sqrt(_einsum("ij,ij->i", v, v))
    speed = speed * visible  # eq. 1: an invisible stimulus reads 0 (and its contrast then <= 0)
    others = max(int(np.count_nonzero(visible)) - 1, 1)
    # s_i - (sum_j s_j - s_i) / others: the excess over the others' mean speed (eq. 2)
    contrast = speed * (1.0 + 1.0 / others) - float(np.add.reduce(speed)) / others
    return expit(np.maximum(contrast, _ZERO if contrast.dtype is _F64 else 0.0) * (1.0 / scale))


@numba.njit(cache=True, nogil=True)
def _expit(x: float) -> float:  # pragma: no cover - compiled
    """F(x) = 1 / (1 + e^-x) of one value (eq. 3), as ``scipy.special.expit`` computes it."""
    return 1.0 / (1.0 + math.exp(-x))


@numba.njit(cache=True, nogil=True)
def _pairwise_block(a: np.ndarray, lo: int, n: int) -> float:  # pragma: no cover - compiled
    """numpy's pairwise summation of ``a[lo:lo + n]`` for n <= 128: eight running sums."""
    if n < 8:
        res = -0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i, whole = lo + 8, lo + n - n % 8
    while i < whole:
        r0, r1, r2, r3 = r0 + a[i], r1 + a[i + 1], r2 + a[i + 2], r3 + a[i + 3]
        r4, r5, r6, r7 = r4 + a[i + 4], r5 + a[i + 5], r6 + a[i + 6], r7 + a[i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for j in range(i, lo + n):
        res += a[j]
    return res


@numba.njit(cache=True, nogil=True)
def _pairwise_sum(a: np.ndarray, lo: int, n: int) -> float:  # pragma: no cover - compiled
    """The sum of ``a[lo:lo + n]`` in the order of numpy's pairwise summation, so that
    ``0.0 + _pairwise_sum(a, 0, len(a))`` equals ``np.add.reduce`` of a contiguous float64
    vector to the bit: blocks of at most 128 added up along the tree of halves (each a
    multiple of 8 long) numpy recurses through, walked here with a stack (a recursive
    function does not load from numba's cache)."""
    if n <= 128:
        return _pairwise_block(a, lo, n)
    nodes = np.empty((128, 3), dtype=np.int64)  # (start, length, halves already pushed)
    sums = np.empty(128)
    top, held = 0, 0
    nodes[0, 0], nodes[0, 1], nodes[0, 2] = lo, n, 0
    while top >= 0:
        start, length, split = nodes[top, 0], nodes[top, 1], nodes[top, 2]
        if length <= 128:
            sums[held] = _pairwise_block(a, start, length)
            held += 1
            top -= 1
        elif split:  # both halves summed: combine them, left + right
            sums[held - 2] = sums[held - 2] + sums[held - 1]
            held -= 1
            top -= 1
        else:
            half = length // 2
            half -= half % 8
            nodes[top, 2] = 1
            nodes[top + 1, 0], nodes[top + 1, 1], nodes[top + 1, 2] = start + half, length - half, 0
            nodes[top + 2, 0], nodes[top + 2, 1], nodes[top + 2, 2] = start, half, 0
            top += 2
    return sums[0]


@numba.njit(cache=True, nogil=True)
def _square_norm(x0: float, x1: float, x2: float) -> float:  # pragma: no cover - compiled
    """x . x of a 3-vector in the order ``np.einsum("ij,ij->i", x, x)`` adds its terms."""
    return (x0 * x0 + x2 * x2) + x1 * x1


@numba.njit(cache=True, nogil=True)
def _contrast_drive(
    colours: np.ndarray,
    context: np.ndarray,
    velocities: np.ndarray,
    kinds: np.ndarray,
    visible: np.ndarray,
    scale: float,
    weights: np.ndarray,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """The bottom-up part of eq. 4's drive, sum_j w_j V_j over the colour, motion and skin
    units, into ``out``: the same numbers as :func:`_colour_contrast`, :func:`_motion_contrast`
    and the skin unit combined with numpy (``weights``: w_colour, w_motion, w_skin F(0),
    w_skin F(1)), without their temporaries."""
    n, points = context.shape[0], context.shape[1]
    seen = 0
    for i in range(n):
        seen += visible[i]
    others = max(seen - 1, 1)
    # eq. 1: an invisible stimulus reads speed 0; its motion contrast is then <= 0
    for i in range(n):
        speed = math.sqrt(_square_norm(velocities[i, 0], velocities[i, 1], velocities[i, 2]))
        out[i] = speed * (1.0 if visible[i] else 0.0)
    total = 0.0 + _pairwise_sum(out, 0, n)
    gain, mean_share, per_scale = 1.0 + 1.0 / others, 1.0 / points, 1.0 / scale
    for i in range(n):
        # eq. 2-3, motion: the excess of s_i over the others' mean speed, rectified
        contrast = out[i] * gain - total / others
        if contrast < 0.0:
            contrast = 0.0
        motion = _expit(contrast * per_scale)
        # eq. 1-3, colour: the reading against the mean of its N context readings
        r0, r1, r2 = context[i, 0, 0], context[i, 0, 1], context[i, 0, 2]
        for m in range(1, points):
            r0, r1, r2 = r0 + context[i, m, 0], r1 + context[i, m, 1], r2 + context[i, m, 2]
        d0 = colours[i, 0] - r0 * mean_share
        d1 = colours[i, 1] - r1 * mean_share
        d2 = colours[i, 2] - r2 * mean_share
        colour = _expit(math.sqrt(_square_norm(d0, d1, d2)) * (1.0 if visible[i] else 0.0))
        drive = colour * weights[0]
        drive += motion * weights[1]
        drive += weights[3] if (kinds[i] == _HAND_CODE and visible[i]) else weights[2]
        out[i] = drive


def skin_flag(kinds: ArrayLike, *, visible: ArrayLike | None = None) -> np.ndarray:
    """The skin-colour unit: F(1) for a visible hand, F(0) for anything else (the attention-framework paper, n.d., eq.
    4).

    Parameters
    ----------
    kinds : (n,) int array of :class:`StimulusKind`
    visible : (n,) bool array, optional (default: all visible)

    Returns
    -------
    (n,) array with values F(0) = 0.5 and F(1) = 0.7311.
    """
    k = np.asarray(kinds)
    check_shape("kinds", k, (None,))
    hands = k == StimulusKind.HAND
    if visible is not None:
        hands &= _visible_mask(visible, len(k))
    return np.where(hands, F1, F0)


def target_colour_distance(
    colours: ArrayLike, target_colour: ArrayLike, *, visible: ArrayLike | None = None
) -> np.ndarray:
    """Distance between each stimulus colour and a target colour (Natale et al. 2007, "S_top-down").

    Natale et al. (2007) biases the saliency map by the distance between a blob's mean colour and the
    target's; here a stimulus's colour is its reading (0 when invisible, the attention-framework paper (n.d.), eq. 1).

    Returns
    -------
    (n,) array of Euclidean RGB distances in [0, sqrt(3)].
    """
    c = as_float_array("colours", colours)
    check_shape("colours", c, (None, 3))
    target = as_float_array("target_colour", target_colour)
    check_shape("target_colour", target, (3,))
    if visible is not None:
        c = c * _visible_mask(visible, len(c))[:, None]
    return np.sqrt(((c - target) ** 2).sum(axis=1))


def feature_matrix(
    stimuli: Stimuli, top_down: TopDown | None = None, *, speed_scale: float = SPEED_SCALE
) -> np.ndarray:
    """All units of eq. 4 for every stimulus, columns in :data:`FEATURES` order.

    Columns: colour, motion and skin contrast units (eq. 1-3); gaze following, target colour
    (1 - distance / sqrt(3), 0 when invisible or no target), verbal cue and task cues
    (top-down units, 1 on the cued stimulus).

    Returns
    -------
    (n, 7) float array.
    """
    check_positive("speed_scale", speed_scale)
    n = len(stimuli)
    x = np.zeros((n, len(FEATURES)))
    vis = stimuli.visible
    x[:, 0] = _colour_contrast(stimuli.colours, stimuli.context_colours, vis)
    x[:, 1] = _motion_contrast(stimuli.velocities, vis, speed_scale)
    x[:, 2] = skin_flag(stimuli.kinds, visible=vis)
    if top_down is not None:
        top_down.check(n)
        _top_down_columns(x, stimuli, top_down)
    return x


def _top_down_columns(x: np.ndarray, stimuli: Stimuli, top_down: TopDown) -> None:
    if top_down.gaze_index is not None:
        x[top_down.gaze_index, 3] = 1.0
    if top_down.target_colour is not None:
        d = target_colour_distance(stimuli.colours, top_down.target_colour, visible=stimuli.visible)
        x[:, 4] = (1.0 - d / MAX_COLOUR_DISTANCE) * stimuli.visible
    if top_down.named_index is not None:
        x[top_down.named_index, 5] = 1.0
    if top_down.task_indices:
        x[list(top_down.task_indices), 6] = 1.0
