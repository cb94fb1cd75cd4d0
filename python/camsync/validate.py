"""Checks of scalar arguments shared by every public function: each raises ValueError naming the
argument (never TypeError, never a silent default)."""

from __future__ import annotations

import numbers
from pathlib import Path

import numpy as np

SEED_LIMIT = 2**64  # seeds are unsigned 64-bit integers in the C++ core


def _number(value, name: str) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    return float(value)


def check_finite(value, name: str) -> float:
    value = _number(value, name)
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    return value


def check_positive(value, name: str) -> float:
    value = _number(value, name)
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive number, got {value}")
    return value


def check_non_negative(value, name: str) -> float:
    value = _number(value, name)
    if not (np.isfinite(value) and value >= 0):
        raise ValueError(f"{name} must be a non-negative number, got {value}")
    return value


def check_positive_or_none(value, name: str) -> float | None:
    return None if value is None else check_positive(value, name)


def check_bool(value, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def check_seed(seed) -> int:
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral) or not 0 <= seed < SEED_LIMIT:
        raise ValueError(f"seed must be an integer in [0, 2**64), got {seed!r}")
    return int(seed)


def check_count(value, name: str, minimum: int = 0) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


class InputError(ValueError):
    """A ValueError whose subclass composes its message from its arguments: it crosses to another
    process (a worker's error) whole, as its message."""

    def __reduce__(self):
        return _from_message, (type(self), str(self))


def _from_message(cls, message: str) -> InputError:
    error = cls.__new__(cls)
    ValueError.__init__(error, message)
    return error


class MissingFile(InputError):
    """An input file that does not exist (the command line's usage error, exit code 2)."""

    def __init__(self, path, what: str = "file"):
        exists = Path(path).exists()
        super().__init__(f"{path}: not a regular file (a device, a folder or a pipe): expected a {what}" if exists
                         else f"{path}: no such {what}")


def text_lines(path, what: str) -> list[str]:
    """A text file's lines; MissingFile, or ValueError naming the file when it is not text."""
    try:
        return Path(path).read_text().splitlines()
    except FileNotFoundError:
        raise MissingFile(path, what) from None
    except (OSError, UnicodeDecodeError) as error:
        raise ValueError(f"{path}: cannot be read as text: {error}") from None
