"""What every config module shares: the error type, the range a number must lie in, and how
one table is laid over another."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any


class ConfigError(ValueError):
    """A configuration value that does not exist, has the wrong type or is out of range."""


def bounds(lo: float | None = None, hi: float | None = None, *, open_lo: bool = False) -> Any:
    """Field metadata: the closed interval [lo, hi] a number must lie in (lo open if asked)."""
    return {"range": (lo, hi, open_lo)}


def merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """base with override's keys laid over it, table by table."""
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out
