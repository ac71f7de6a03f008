"""Argument checks shared by the environments.

Every check raises ``ValueError`` (or ``TypeError`` for a wrong type) whose message names the
argument and says what would be accepted, so a typo in ``gymnasium.make(...)`` is easy to fix.
"""
from __future__ import annotations

import numbers

import numpy as np


def check_choice(name: str, value, choices) -> str:
    if value not in choices:
        raise ValueError(f"{name}={value!r} is not supported; choose one of {sorted(choices)}")
    return value


def check_int(name: str, value, minimum: int, maximum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, got {type(value).__name__} {value!r}")
    if value < minimum or (maximum is not None and value > maximum):
        upper = f" and <= {maximum}" if maximum is not None else ""
        raise ValueError(f"{name}={value} is out of range; it must be >= {minimum}{upper}")
    return int(value)


def check_positive(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not np.isfinite(value):
        raise TypeError(f"{name} must be a finite number, got {value!r}")
    if value <= 0:
        raise ValueError(f"{name}={value} must be > 0")
    return float(value)


def check_bool(name: str, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def check_point(name: str, value, low, high) -> np.ndarray:
    """A point inside the box [low, high] (arrays of the same length)."""
    low, high = np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)
    try:
        point = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a sequence of {low.size} numbers, got {value!r}") from None
    if point.shape != low.shape or not np.all(np.isfinite(point)):
        raise ValueError(f"{name} must be {low.size} finite numbers, got {value!r}")
    if np.any(point < low) or np.any(point > high):
        raise ValueError(f"{name}={point.tolist()} lies outside the allowed box {low.tolist()}..{high.tolist()}")
    return point
