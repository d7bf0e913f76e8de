"""Driving bipedevo's simulator from your own optimiser: ask/tell, CMA-ES and pymoo's NSGA-II.

`bipedevo.evaluate` simulates robots exactly as a run would; it takes chromosomes (bits) or genes
in [0, 1] (each gene's place in its range) and returns the paper's objectives, all maximised.
Each search below is the smallest that shows the pattern (a second of simulated walking, a few
generations): scale the budgets up for real work. Run it: python examples/own_optimiser.py
"""

from __future__ import annotations

from typing import Any

import cma
import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.optimize import minimize

import bipedevo
from bipedevo.problems import BipedProblem

CONFIG = bipedevo.load_config(preset="quick", overrides={"sim": {"episode_seconds": 1.0}})


def ask_tell(generations: int = 5, population: int = 32, seed: int = 0) -> list[float]:
    """An evosax-style ask/tell loop: a (mu, lambda) evolution strategy on the genes, the best
    distance of each generation."""
    rng = np.random.default_rng(seed)
    genes = bipedevo.gene_count(CONFIG)
    mean, sigma, best = np.full(genes, 0.5), 0.2, []
    for _ in range(generations):
        asked = np.clip(mean + sigma * rng.standard_normal((population, genes)), 0.0, 1.0)  # ask
        scores = bipedevo.evaluate(CONFIG, genes=asked).distance  # tell
        elite = asked[np.argsort(scores)[-population // 4 :]]
        mean = elite.mean(axis=0)
        best.append(float(scores.max()))
    return best


def cma_es(generations: int = 5, seed: int = 0) -> list[float]:
    """CMA-ES (pip install cma) on the genes, minimising the negated distance."""
    es = cma.CMAEvolutionStrategy(
        [0.5] * bipedevo.gene_count(CONFIG), 0.2, {"bounds": [0, 1], "seed": seed + 1, "verbose": -9}
    )
    best = []
    for _ in range(generations):
        x = np.array(es.ask())
        distance = bipedevo.evaluate(CONFIG, genes=x).distance
        es.tell(list(x), list(-distance))  # CMA-ES minimises
        best.append(float(distance.max()))
    return best


def nsga2(generations: int = 4, population: int = 24, seed: int = 1) -> Any:
    """The paper's phase 2 as a pymoo problem, solved by pymoo's NSGA-II: F holds the negated
    f_efficiency and f_movability."""
    return minimize(
        BipedProblem(CONFIG, phase=2), NSGA2(pop_size=population), ("n_gen", generations), seed=seed
    )


def main() -> None:
    print("ask/tell, best distance by generation:", [round(d, 3) for d in ask_tell()])
    print("CMA-ES, best distance by generation:", [round(d, 3) for d in cma_es()])
    front = -nsga2().F
    print(f"NSGA-II: {len(front)} robots on the front, f_efficiency up to {front[:, 0].max():.3f}")


if __name__ == "__main__":
    main()
