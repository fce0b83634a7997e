"""Sight with acuity: what an agent perceives of a stimulus depends on its eccentricity.

With ``perception: ideal`` (the default) an agent reads the simulation as the attention-framework
paper (n.d.) does: every visible stimulus's exact position, colour and size.
``perception: acuity`` degrades each visible stimulus's reading with its eccentricity *e*, the
angle between the agent's line of sight (its eye's forward axis) and the direction from its eye
to the stimulus:

- **position**: 3-d Gaussian noise of standard deviation ``distance · tan(σ_pos(e))`` per axis,
  where σ_pos(e) = σ_pos0 · (1 + e / E2) is the linear law of peripheral vision (Strasburger,
  Rentschler & Jüttner 2011), the form they review for acuity-type tasks, with E2 of about
  1–3°;
- **colour** (the stimulus's RGB and its context readings): Gaussian noise of standard deviation
  σ_col0 · (1 + e / E2_col), clipped to [0, 1], with a smaller E2 than acuity's, because colour
  sensitivity falls faster with eccentricity than acuity does (red–green sensitivity falls
  steeply: Mullen & Kingdom 2002; colour discrimination thresholds rise with eccentricity:
  Hansen, Pracejus & Gegenfurtner 2009);
- **size**: multiplicative (log-normal) noise, ``size · exp(σ_size(e) · z)``, with
  σ_size(e) = σ_size0 · (1 + e / E2), σ_size0 a Weber fraction;
- **motion** is left exact: it is detected across the whole field, its sensitivity falling much
  more slowly with eccentricity than acuity (McKee & Nakayama 1984), so velocities pass through;
- **identity** (colour and size without noise) only near the fovea, or carried by tracking: a
  visible stimulus within ``foveal_radius_deg`` of the line of sight is *resolved*, its colour
  and size read exactly and stored (:class:`FovealMemory`); while it stays visible on every tick
  the agent keeps that stored reading (it is *tracked*); a tick out of sight ends the tracking,
  and it is read peripherally until it is foveated again.

Only visible stimuli are read; an invisible one's row holds its last perceived reading, or, if
it was never seen, is left as the sight gives it (the
attention system gives it no colour or motion contrast; the readers that still use such rows are
listed in ``docs/attention.md``, "Sight with acuity"). Which row is which object is still given:
the agent is never wrong about identity, only about features — a known limitation. The parameter values are inputs (``AcuitySpec``), not
numbers taken from the papers; the papers give the form of each law and its direction.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # the scenario schema pulls in the world's config; this module needs only the fields
    from gazesim.scenarios.schema import AcuitySpec

__all__ = [
    "MAX_LOG_SIZE_SD",
    "MAX_POSITION_SD_DEG",
    "FovealMemory",
    "eccentricity_deg",
    "linear_law",
    "perceive_with_acuity",
    "position_sd_m",
    "size_log_sd",
]

MAX_POSITION_SD_DEG = 45.0
"""Cap on σ_pos(e), degrees (noise as large as the distance): keeps the tangent finite for any
parameters. Not reached with the defaults inside a 150° field of view."""

MAX_LOG_SIZE_SD = 2.0
"""Cap on σ_size(e) (a factor of e² per standard deviation): keeps sizes finite. Not reached with
the defaults inside a 150° field of view."""


def eccentricity_deg(eye: np.ndarray, forward: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """The angle between the line of sight and the direction from the eye to each position.

    Parameters
    ----------
    eye : (3,) float
        The eye's position (world frame).
    forward : (3,) float
        The line of sight (the eye's forward axis; need not be unit length).
    positions : (n, 3) float
        The stimuli's positions.

    Returns
    -------
    (n,) float
        Eccentricities in degrees, in [0, 180]; 0 for a position at the eye itself.

    Raises
    ------
    ValueError
        If ``forward`` is zero or a shape is wrong.
    """
    eye, forward = np.asarray(eye, float), np.asarray(forward, float)
    positions = np.asarray(positions, float)
    if eye.shape != (3,) or forward.shape != (3,):
        raise ValueError(f"eye, forward: expected shape (3,), got {eye.shape} and {forward.shape}")
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"positions: expected shape (n, 3), got {positions.shape}")
    norm = float(np.linalg.norm(forward))
    if norm == 0.0:
        raise ValueError("forward: expected a non-zero direction")
    d = positions - eye
    f = forward / norm
    # atan2 of the sine and cosine parts: exact near 0 and 180 degrees, where acos is not
    along = d @ f
    across = np.linalg.norm(np.cross(d, f), axis=1)
    return np.degrees(np.arctan2(across, along))


def linear_law(e_deg: np.ndarray | float, sd0: float, e2_deg: float) -> np.ndarray:
    """The linear law of peripheral vision, sd(e) = sd0 · (1 + e / E2) (Strasburger,
    Rentschler & Jüttner 2011): a threshold at eccentricity e is its foveal value sd0 grown by
    one foveal value every E2 degrees, so it doubles at e = E2.

    Parameters
    ----------
    e_deg : float or array
        Eccentricity, degrees (>= 0).
    sd0 : float
        The value at the fovea (e = 0), >= 0.
    e2_deg : float
        E2, the eccentricity at which the value has doubled, degrees (> 0).

    Returns
    -------
    array
        sd(e), of ``e_deg``'s shape.

    Examples
    --------
    >>> linear_law([0.0, 2.0, 4.0], 0.1, 2.0).round(6).tolist()
    [0.1, 0.2, 0.3]
    """
    if sd0 < 0 or not math.isfinite(sd0):
        raise ValueError(f"sd0={sd0!r}: expected a finite value >= 0")
    if e2_deg <= 0 or not math.isfinite(e2_deg):
        raise ValueError(f"e2_deg={e2_deg!r}: expected a finite value > 0")
    return sd0 * (1.0 + np.asarray(e_deg, float) / e2_deg)


def position_sd_m(e_deg: np.ndarray, distance_m: np.ndarray, *, sd0_deg: float, e2_deg: float) -> np.ndarray:
    """Standard deviation per axis of a perceived position, metres: ``distance · tan(σ_pos(e))``,
    σ_pos(e) the :func:`linear_law` (Strasburger et al. 2011) of ``sd0_deg`` and ``e2_deg``,
    capped at :data:`MAX_POSITION_SD_DEG`."""
    sigma = np.minimum(linear_law(e_deg, sd0_deg, e2_deg), MAX_POSITION_SD_DEG)
    return np.asarray(distance_m, float) * np.tan(np.radians(sigma))


def size_log_sd(e_deg: np.ndarray, *, sd0: float, e2_deg: float) -> np.ndarray:
    """Standard deviation of the log of a perceived size: the :func:`linear_law` (Strasburger
    et al. 2011) of the foveal Weber fraction ``sd0``, capped at :data:`MAX_LOG_SIZE_SD`."""
    return np.minimum(linear_law(e_deg, sd0, e2_deg), MAX_LOG_SIZE_SD)


class FovealMemory:
    """What an agent keeps between ticks under acuity: each stimulus's colour and size as it
    read them when it last resolved the stimulus in its fovea, and whether it still tracks it
    (visible on every tick since).

    Parameters
    ----------
    n : int
        The number of stimuli (rows) the agent perceives.
    """

    def __init__(self, n: int) -> None:
        self.colours = np.full((n, 3), np.nan)
        self.sizes = np.full(n, np.nan)
        self.tracked = np.zeros(n, bool)
        # the last perceived reading of each row (positions, colours, context, sizes), which
        # stands for a row not visible now; None until the first tick
        self.last: dict[str, np.ndarray] | None = None
        self.ever_seen = np.zeros(n, bool)

    def stand_in(self, visible: np.ndarray, reading: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """``reading`` (this tick's perceived arrays) with every row not visible now, but seen
        before, given its last perceived reading instead of the sight's exact one; the visible
        rows are remembered for later ticks. A row never seen keeps the sight's arrays."""
        visible = np.asarray(visible, bool)
        if self.last is None:
            self.last = {k: np.array(v, float) for k, v in reading.items()}
        stale = ~visible & self.ever_seen
        out = {}
        for key, value in reading.items():
            last = self.last[key]
            mask = stale.reshape((-1,) + (1,) * (value.ndim - 1))
            out[key] = np.where(mask, last, value)
            last[visible] = value[visible]
        self.ever_seen |= visible
        return out

    def update(self, visible: np.ndarray, resolved: np.ndarray, colours: np.ndarray, sizes: np.ndarray) -> np.ndarray:
        """Take one tick: tracking lapses for every stimulus not visible, the ``resolved`` ones
        (a subset of the visible) store ``colours`` and ``sizes`` and are tracked from now.

        Returns
        -------
        (n,) bool
            The stimuli whose stored reading stands for them this tick (a copy).
        """
        visible, resolved = np.asarray(visible, bool), np.asarray(resolved, bool)
        if visible.shape != self.tracked.shape or resolved.shape != self.tracked.shape:
            raise ValueError(f"visible, resolved: expected shape {self.tracked.shape}, got {visible.shape}")
        self.tracked &= visible
        self.colours[resolved] = colours[resolved]
        self.sizes[resolved] = sizes[resolved]
        self.tracked |= resolved & visible
        return self.tracked.copy()


def perceive_with_acuity(
    percept: dict[str, Any],
    eye: np.ndarray,
    forward: np.ndarray,
    *,
    spec: AcuitySpec,
    memory: FovealMemory,
    rng: np.random.Generator,
) -> dict[str, Any]:
    """The percept an agent with acuity has of ``percept`` (the sight's exact one).

    Parameters
    ----------
    percept : dict
        The :class:`~gazesim.attention.Stimuli` fields as the sight gives them (not changed).
    eye, forward : (3,) float
        The agent's eye position and line of sight (``Humanoid.eye_pose()``).
    spec : AcuitySpec
        The acuity parameters.
    memory : FovealMemory
        The agent's foveal readings and tracking, updated in place.
    rng : numpy.random.Generator
        The agent's acuity stream. Every call draws the same count of normals
        (``n · 25``: 3 position, 3 colour, 18 context, 1 size per stimulus) whatever is
        visible or resolved, so one stimulus's noise does not depend on the others'.

    Returns
    -------
    dict
        A new percept: positions, colours, context colours and sizes of visible rows perceived,
        of rows not visible now but seen before their last perceived reading (new arrays);
        ids, kinds, velocities and visibility as given.
    """
    positions = np.asarray(percept["positions"], float)
    colours = np.asarray(percept["colours"], float)
    context = np.asarray(percept["context_colours"], float)
    sizes = np.asarray(percept["sizes"], float)
    visible = np.asarray(percept["visible"], bool)
    n = len(positions)
    z_position = rng.standard_normal((n, 3))
    z_colour = rng.standard_normal((n, 3))
    z_context = rng.standard_normal(context.shape)
    z_size = rng.standard_normal(n)

    e = eccentricity_deg(eye, forward, positions)
    distance = np.linalg.norm(positions - np.asarray(eye, float), axis=1)
    resolved = visible & (e <= spec.foveal_radius_deg)
    known = memory.update(visible, resolved, colours, sizes)
    peripheral = visible & ~known

    sd_pos = position_sd_m(e, distance, sd0_deg=spec.position_sd_deg, e2_deg=spec.e2_deg)
    seen_positions = np.where(visible[:, None], positions + sd_pos[:, None] * z_position, positions)

    sd_colour = linear_law(e, spec.colour_sd, spec.colour_e2_deg)
    noisy_colours = np.clip(colours + sd_colour[:, None] * z_colour, 0.0, 1.0)
    seen_colours = np.where(known[:, None], memory.colours, np.where(peripheral[:, None], noisy_colours, colours))
    noisy_context = np.clip(context + sd_colour[:, None, None] * z_context, 0.0, 1.0)
    seen_context = np.where((visible & ~resolved)[:, None, None], noisy_context, context)

    sd_size = size_log_sd(e, sd0=spec.size_sd, e2_deg=spec.e2_deg)
    noisy_sizes = sizes * np.exp(sd_size * z_size)
    seen_sizes = np.where(known, memory.sizes, np.where(peripheral, noisy_sizes, sizes))

    reading = {
        "positions": seen_positions,
        "colours": seen_colours,
        "context_colours": seen_context,
        "sizes": seen_sizes,
    }
    return {**percept, **memory.stand_in(visible, reading)}
