"""Winner-take-all selection of the focus of attention (the attention-framework paper, n.d., eq. 5)."""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import ArrayLike

from gazesim.attention._checks import as_float_array, check_shape

__all__ = ["winner_take_all"]

_NEG_INF = np.array(-np.inf)  # a 0-d array: cheaper in np.where than a Python float


def winner_take_all(
    saliency: ArrayLike,
    *,
    eligible: ArrayLike | None = None,
    current: int | None = None,
    rng: np.random.Generator | None = None,
) -> int:
    """The index of the winning saliency unit, or -1 when no unit is eligible (the attention-framework paper, n.d., eq.
    5).

    Eq. 5 makes unit i the winner when its saliency exceeds every other's. Ties, which eq. 5
    leaves without a winner, are broken deterministically: the current winner keeps the focus
    if it is among the tied units, otherwise the lowest index wins -- or, when ``rng`` is
    given, a tied unit drawn from it.

    Parameters
    ----------
    saliency : (n,) array
    eligible : (n,) bool array, optional
        Units that may win (e.g. the visible stimuli); default all.
    current : int, optional
        Index of the present winner.
    rng : numpy.random.Generator, optional

    Returns
    -------
    int

    Examples
    --------
    >>> winner_take_all([0.2, 0.9, 0.9])
    1
    >>> winner_take_all([0.2, 0.9, 0.9], current=2)
    2
    >>> winner_take_all([0.2, 0.9], eligible=[True, False])
    0
    """
    s = as_float_array("saliency", saliency)
    check_shape("saliency", s, (None,))
    mask = np.ones(len(s), bool) if eligible is None else np.asarray(eligible)
    check_shape("eligible", mask, (len(s),))
    if mask.dtype != np.bool_:
        raise ValueError(f"eligible: expected a bool array, got dtype {mask.dtype}")
    if current is not None and not 0 <= current < len(s):
        raise ValueError(f"current={current}: out of range for {len(s)} units")
    return select(s, mask, -1 if current is None else current, rng)


def select(s: np.ndarray, mask: np.ndarray, current: int, rng: np.random.Generator | None) -> int:
    """:func:`winner_take_all` without the checks (the hot path of AttentionSystem)."""
    if not len(s):
        return -1
    masked = np.where(mask, s, _NEG_INF)  # float64 even for a narrower s: the same order, the same ties
    best = int(masked.argmax())
    top = masked[best]
    if top == -np.inf:  # nothing eligible (an eligible saliency is finite)
        return -1
    if current >= 0 and masked[current] == top:
        return current
    if rng is not None:
        tied = np.flatnonzero(masked == top)
        if len(tied) > 1:
            return int(rng.choice(tied))
    return best


@numba.njit(cache=True, nogil=True)
def _saliency_winner(
    drive: np.ndarray, seen: np.ndarray, gain: float, visible: np.ndarray, shut: int, current: int, out: np.ndarray
) -> int:  # pragma: no cover - compiled
    """Eq. 4's saliency V_SA = F(drive - g V_I) into ``out``, then eq. 5's winner among the
    visible units as :func:`select` picks it without an ``rng``; ``shut`` (-1: none), a unit
    being shut down, reads 0 and cannot win. The same numbers as ``scipy.special.expit`` and
    ``select`` over the masked array give."""
    n = drive.shape[0]
    for i in range(n):
        if gain == 1.0:
            x = drive[i] - seen[i]
        elif gain != 0.0:
            x = drive[i] - gain * seen[i]
        else:
            x = drive[i]
        out[i] = 1.0 / (1.0 + math.exp(-x))
    if shut >= 0:
        out[shut] = 0.0
    if n == 0:
        return -1
    # argmax of the saliencies with the ineligible units at -inf: the first maximum (or NaN)
    best, top = -1, -np.inf
    for i in range(n):
        value = out[i] if visible[i] and i != shut else -np.inf
        if value != value:
            best, top = i, value
            break
        if best < 0 or value > top:
            best, top = i, value
    if top == -np.inf:
        return -1
    if current >= 0 and visible[current] and current != shut and out[current] == top:
        return current
    return best
