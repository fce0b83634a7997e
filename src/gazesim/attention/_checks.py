"""Input checks shared by the attention functions: a ValueError that names the argument."""

from __future__ import annotations

import numpy as np

__all__ = ["as_float_array", "check_non_negative", "check_positive", "check_shape"]


def as_float_array(name: str, value, *, ndim: int | None = None) -> np.ndarray:
    """``value`` as a float64 array (a copy when converted), finite, else a ValueError."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: expected numbers, got {type(value).__name__}") from exc
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{name}: expected a {ndim}-d array, got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name}: expected finite values, found NaN or infinity")
    return arr


def check_shape(name: str, arr: np.ndarray, shape: tuple[int | None, ...]) -> None:
    """Raise a ValueError naming ``name`` unless ``arr.shape`` matches (None: any length)."""
    ok = arr.ndim == len(shape) and all(s is None or s == a for s, a in zip(shape, arr.shape))
    if not ok:
        dims = ["n" if s is None else str(s) for s in shape]
        want = "(" + ", ".join(dims) + ("," if len(dims) == 1 else "") + ")"
        raise ValueError(f"{name}: expected shape {want}, got {arr.shape}")


def check_positive(name: str, value: float) -> float:
    """``value`` as a float if it is finite and > 0, else a ValueError naming ``name``."""
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name}={value!r}: expected a finite value > 0")
    return v


def check_non_negative(name: str, value: float) -> float:
    """``value`` as a float if it is finite and >= 0, else a ValueError naming ``name``."""
    v = float(value)
    if not np.isfinite(v) or v < 0.0:
        raise ValueError(f"{name}={value!r}: expected a finite value >= 0")
    return v
