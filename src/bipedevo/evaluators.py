"""Where a generation is simulated: on this machine's cores (here), or on a Ray cluster
(ray_evaluator.py, which builds on this module; runner.py chooses between them).

An evaluator takes chromosomes and returns the named per-robot quantities of
their rollouts and the objectives computed from them. Results are identical
whichever evaluator and however many workers or chunks: every robot's rollout
is independent of the others (sim.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from bipedevo import engine, objectives
from bipedevo.config import Config
from bipedevo.phenotype import Blueprint
from bipedevo.results import RolloutResult

# the local evaluator runs at most this many robots in one batch (memory of the records)
LOCAL_BATCH = 1024


@dataclass
class Evaluation:
    result: RolloutResult
    objectives: dict[str, np.ndarray]
    shank_length: np.ndarray


class Evaluator(Protocol):
    def evaluate(self, bits: np.ndarray) -> Evaluation: ...

    def close(self) -> None: ...


def simulate(config: Config, bits: np.ndarray, threads: int, trace: bool = False) -> RolloutResult:
    """Decode chromosomes and simulate them: the work of one chunk, wherever it runs."""
    bp = Blueprint(config)
    ph = bp.decode(bits)
    return engine.rollout(
        ph.morphologies,
        ph.initial,
        bp.controller,
        ph.params,
        ph.controller_state,
        config.sim,
        threads=threads,
        trace=trace,
        terminate=config.sim.terminate,
    )


def assemble(config: Config, bits: np.ndarray, result: RolloutResult) -> Evaluation:
    shank = Blueprint(config).layout.decode(bits)["shank_length"]
    return Evaluation(result, objectives.evaluate(result), shank)


class LocalEvaluator:
    """The batched rollout on this machine; workers = threads (0: every core)."""

    def __init__(self, config: Config, workers: int | None = None):
        self.config = config
        self.threads = config.evaluator.workers if workers is None else workers

    def evaluate(self, bits: np.ndarray) -> Evaluation:
        parts = [
            simulate(self.config, bits[start : start + LOCAL_BATCH], self.threads)
            for start in range(0, len(bits), LOCAL_BATCH)
        ]
        result = parts[0] if len(parts) == 1 else RolloutResult.concatenate(parts)
        return assemble(self.config, bits, result)

    def close(self) -> None:
        pass
