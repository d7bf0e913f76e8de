"""What every config section shares: the error type and the range a number must lie in."""

from __future__ import annotations

from typing import Any


class ConfigError(ValueError):
    """A configuration value that does not exist, has the wrong type or is out of range."""


def bounds(lo: float | None = None, hi: float | None = None, *, open_lo: bool = False) -> Any:
    """Field metadata: the closed interval [lo, hi] a number must lie in (lo open if asked)."""
    return {"range": (lo, hi, open_lo)}
