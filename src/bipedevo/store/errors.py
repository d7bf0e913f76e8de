"""The one error type of the run store."""

from __future__ import annotations


class StoreError(RuntimeError):
    """A run directory that cannot be used as asked: it exists, it is incomplete, or it is corrupt."""
