"""Starting and resuming a run in a run directory: the glue between store, evaluator and evolution."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from bipedevo.config import Config
from bipedevo.evaluators import make_evaluator
from bipedevo.evolution import Evolution, EvolutionState, GenerationReport
from bipedevo.progress import Progress
from bipedevo.store import RunStore


def _drive(
    config: Config, store: RunStore, progress: Progress, resume: bool, workers: int | None
) -> dict[str, Any]:
    evaluator = make_evaluator(config, workers)
    start = time.perf_counter()
    try:
        with progress:
            evo = Evolution(config, evaluator, store, progress)
            state: EvolutionState = evo.resume() if resume else evo.start()
            state = evo.run_to_end(state)
    finally:
        evaluator.close()
    wall = time.perf_counter() - start
    summary = store.read_summary() or {}
    store.write_timing(
        {
            "wall_seconds": wall,
            "evaluations": state.evaluations,
            "evaluations_per_second": state.evaluations / wall if wall > 0 else None,
            "resumed": resume,
        }
    )
    store.close()
    return summary


def run(
    config: Config,
    out: str | Path,
    force: bool = False,
    progress: Progress | None = None,
    workers: int | None = None,
) -> dict[str, Any]:
    """A new run into out; returns summary.json's content."""
    store = RunStore(out)
    store.create(config, force=force)
    return _drive(config, store, progress or Progress("quiet"), resume=False, workers=workers)


def resume(out: str | Path, progress: Progress | None = None, workers: int | None = None) -> dict[str, Any]:
    """Continue the run in out from its last complete generation."""
    store = RunStore(out)
    config = store.load_config()
    return _drive(config, store, progress or Progress("quiet"), resume=True, workers=workers)


__all__ = ["GenerationReport", "resume", "run"]
