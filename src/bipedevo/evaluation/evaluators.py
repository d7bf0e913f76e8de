"""Where a generation is simulated: on this machine's cores (here), or on a Ray cluster
(ray_evaluator.py, which builds on this module; bipedevo/runner.py chooses between them).

An evaluator takes chromosomes and returns the named per-robot quantities of
their rollouts and the objectives computed from them. Results are identical
whichever evaluator and however many workers or chunks: every robot's rollout
is independent of the others (simulation/numpy_loop.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from bipedevo import engine
from bipedevo.config import Config
from bipedevo.evaluation import plan, scenarios
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.simulation import objectives
from bipedevo.simulation.results import RolloutResult

# the local evaluator runs at most this many robots in one batch (memory of the records)
LOCAL_BATCH = 1024


@dataclass
class Evaluation:
    result: RolloutResult
    objectives: dict[str, np.ndarray]
    shank_length: np.ndarray


class Evaluator(Protocol):
    def evaluate(
        self, bits: np.ndarray, config: Config | None = None, episodes: plan.Episodes | None = None
    ) -> Evaluation:
        """bits simulated under the evaluator's config, or under config (a sweep's seats differ),
        on `episodes` (None: the config's final ones, plan.final)."""
        ...

    def close(self) -> None: ...


def simulate(config: Config, bits: np.ndarray, threads: int, trace: bool = False) -> RolloutResult:
    """Decode chromosomes and simulate their nominal episode."""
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


Objectives = dict[str, np.ndarray]


def simulate_objectives(
    config: Config, episodes: plan.Episodes, bits: np.ndarray, threads: int
) -> tuple[RolloutResult, Objectives]:
    """The work of one chunk, wherever it runs: the nominal episode of every chromosome and its
    objectives, over the perturbed episodes too where `episodes` has them."""
    if episodes.episodes > 0:
        return scenarios.simulate(config, episodes, bits, threads)
    result = simulate(config, bits, threads)
    return result, objectives.evaluate(result)


def join(parts: list[tuple[RolloutResult, Objectives]]) -> tuple[RolloutResult, Objectives]:
    """Chunks' results in order, as one."""
    if len(parts) == 1:
        return parts[0]
    result = RolloutResult.concatenate([p[0] for p in parts])
    return result, {name: np.concatenate([p[1][name] for p in parts]) for name in parts[0][1]}


def assemble(config: Config, bits: np.ndarray, result: RolloutResult, values: Objectives) -> Evaluation:
    shank = Blueprint(config).layout.decode(bits)["shank_length"]
    return Evaluation(result, values, shank)


class LocalEvaluator:
    """The batched rollout on this machine; workers = threads (0: every core)."""

    def __init__(self, config: Config, workers: int | None = None):
        self.config = config
        self.threads = config.evaluator.workers if workers is None else workers

    def evaluate(
        self, bits: np.ndarray, config: Config | None = None, episodes: plan.Episodes | None = None
    ) -> Evaluation:
        config = config or self.config
        episodes = plan.final(config) if episodes is None else episodes
        parts = [
            simulate_objectives(config, episodes, bits[start : start + LOCAL_BATCH], self.threads)
            for start in range(0, len(bits), LOCAL_BATCH)
        ]
        return assemble(config, bits, *join(parts))

    def close(self) -> None:
        pass
