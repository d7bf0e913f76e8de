"""Shared test helpers: a tiny config that still exercises both phases."""

from __future__ import annotations

import sqlite3
from pathlib import Path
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


def generations_written(db: Path) -> int:
    """How many generations a (possibly running) run has written; 0 before its database exists."""
    try:
        # read-only: a plain connect would create an empty run.sqlite before the run does, and
        # the run would then refuse its directory as one that already holds a run
        con = sqlite3.connect(f"{Path(db).resolve().as_uri()}?mode=ro", uri=True, timeout=0.1)
        try:
            return int(con.execute("SELECT COUNT(*) FROM generations").fetchone()[0])
        finally:
            con.close()
    except sqlite3.Error:
        return 0
