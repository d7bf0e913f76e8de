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
        # the paper's one episode: these runs test the machinery; the preset's own plan is the
        # golden runs' to hold (tests/golden), and plans have tests of their own
        "robustness": {"plan": "nominal"},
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


def robust(flat: dict[str, Any]) -> dict[str, Any]:
    """A flat table of robust-evaluation settings under version 3's names as version 4's
    sections: the choice's keys (robustness.preferred, validation_*; config/versions.py's
    MOVED) to `[choice]` under their own, the ranges to `[robustness.ranges]`, and `episodes`
    with `factors` as the plan ("one": the curriculum, else drawn episodes). The tests of the
    choice were written over one flat table of both, and read better so."""
    from bipedevo.config.versions import MOVED, RANGE_KEYS

    moved = {old[-1]: new[-1] for old, new in MOVED.items()}
    rest = {k: v for k, v in flat.items() if k not in moved}
    choice = {moved[k]: v for k, v in flat.items() if k in moved}
    ranges = {k: rest.pop(k) for k in RANGE_KEYS if k in rest}
    factors, episodes = rest.pop("factors", "all"), rest.pop("episodes", 0)
    if rest:
        raise ValueError(f"no plan of config version 4 is {rest}")
    robustness: dict[str, Any] = {"ranges": ranges}
    if episodes:
        robustness.update(plan="curriculum-v1" if factors == "one" else "drawn-v1", episodes=episodes)
    return {"robustness": robustness, "choice": choice}


# the walker that shipped as `example` until the planar presets selected on two timesteps: the
# quick preset's seed-0 robot of config version 1 (MuJoCo's soft floor), kept for the figures
# measured on it outside the project and in studies/LOG.md (it falls at 1/4 of the timestep)
SOFT_FLOOR_WALKER = Path(__file__).resolve().parent / "data" / "soft-floor-walker"
