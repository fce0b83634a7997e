"""Winner-take-all selection of the focus of attention (the attention-framework paper, n.d., eq. 5)."""

from __future__ import annotations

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
