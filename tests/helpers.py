"""Shared test helpers: a tiny config that still exercises both phases."""

from __future__ import annotations

from typing import Any

from bipedevo import config
from bipedevo.config import Config


def tiny(**overrides: Any) -> Config:
    base = {
        "seed": 7,
        "sim": {"episode_seconds": 1.0},
        "phase1": {"population": 12, "generations": 4, "elites": 2},
        "phase2": {"population": 12, "generations": 3, "seeds_from_phase1": 4},
    }
    return config.load(preset="quick", overrides=config.merge(base, overrides))
