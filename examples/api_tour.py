"""A tour of the Python API (docs/api.md): configure, run, look inside, replay, and use the
simulator from an optimiser of your own. The tests run it on a tiny budget.

    python examples/api_tour.py [run-directory]
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

import bipedevo


def tour(out: Path, generations: int = 4, population: int = 12, episode: float = 1.0) -> dict[str, Any]:
    # 1. a config: a preset and overrides by dotted key, validated as `--set` is
    cfg = bipedevo.load_config(
        preset="quick",
        overrides={
            "phase1.population": population,
            "phase1.generations": generations,
            "phase1.elites": 2,
            "phase2.population": population,
            "phase2.generations": max(1, generations // 2),
            "phase2.seeds_from_phase1": 4,
            "sim.episode_seconds": episode,
        },
    )
    print(f"{bipedevo.genome_length(cfg)} bits per chromosome")

    # 2. a run, and what it holds: objects for robots, DataFrames for the history
    run = bipedevo.run(cfg, out, force=True)
    best = run.preferred
    assert best is not None
    print(f"preferred robot {best.id}: {best.distance:.3f} m, {best.n_steps} steps")
    print(f"its shank {best.shank_length:.3f} m; the front holds {len(run.front)} robots")
    history = run.generations()
    print(history[["phase", "generation", "best_distance", "front_size"]].tail(3).to_string(index=False))
    individuals = run.individuals("phase = 1")
    print(f"{len(individuals)} phase-1 evaluations, median distance {individuals['distance'].median():.3f} m")

    # 3. replay a robot: the episode as arrays
    episode_trace = best.replay()
    print(f"replayed {episode_trace.qpos.shape[0]} control steps; distance {episode_trace.distance:.3f} m")

    # 4. the simulator for your own optimiser: random search over chromosomes (ask, then tell)
    rng = np.random.default_rng(0)
    n_bits = bipedevo.genome_length(cfg)
    best_bits, best_distance = None, -1.0
    for _ in range(3):
        asked = rng.integers(0, 2, (population, n_bits), dtype=np.uint8)
        scores = bipedevo.evaluate(cfg, asked)
        i = int(np.argmax(scores.distance))
        if scores.distance[i] > best_distance:
            best_bits, best_distance = asked[i], float(scores.distance[i])
    print(f"random search: best distance {best_distance:.3f} m")
    return {
        "run": run,
        "history": history,
        "trace": episode_trace,
        "search_best": best_distance,
        "bits": best_bits,
    }


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp()) / "tour"
    tour(target)
