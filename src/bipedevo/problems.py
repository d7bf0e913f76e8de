"""The paper's two searches as pymoo problems, for pymoo's own algorithms over bipedevo's robots.

    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize
    import bipedevo
    from bipedevo.problems import BipedProblem

    cfg = bipedevo.load_config(preset="quick")
    res = minimize(BipedProblem(cfg, phase=2), NSGA2(pop_size=100), ("n_gen", 40), seed=1)

A solution is the chromosome's genes as reals in [0, 1] (`bipedevo.evaluate(cfg, genes=x)`),
simulated exactly as a run simulates it; pymoo minimises, so F is the objectives' negatives.
Phase 1 is f_distance alone (eq. 4); phase 2 f_efficiency and f_movability (eq. 5-6).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from bipedevo.api import evaluate, gene_count
from bipedevo.config import Config

OBJECTIVES = {1: ("distance",), 2: ("efficiency", "movability")}


class BipedProblem(Problem):  # type: ignore[misc]
    """The search of `phase` (1: distance, 2: efficiency and movability) over the config's
    chromosomes, each variable a gene in [0, 1]; `workers` threads simulate each batch."""

    def __init__(self, config: Config, phase: int = 2, workers: int | None = None):
        if phase not in OBJECTIVES:
            raise ValueError(f"phase {phase!r} is not 1 (distance) or 2 (efficiency, movability)")
        self.config, self.phase, self.workers = config, phase, workers
        self.names = OBJECTIVES[phase]
        n = gene_count(config)
        super().__init__(n_var=n, n_obj=len(self.names), xl=np.zeros(n), xu=np.ones(n))

    def _evaluate(self, x: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        scores = evaluate(self.config, genes=np.clip(x, 0.0, 1.0), workers=self.workers)
        out["F"] = -np.stack([getattr(scores, name) for name in self.names], axis=1)
