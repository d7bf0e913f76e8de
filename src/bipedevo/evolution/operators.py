"""The paper-specific GA parts as small pymoo components, and the pymoo plumbing they share.

pymoo supplies crossover, bit-flip mutation, non-dominated sorting, crowding,
binary tournaments and the hypervolume; what the paper adds is
fitness-proportionate (roulette-wheel) selection for phase 1. Every operator
draws from the numpy Generator it is handed: there is no global random state.

Phase 2's operators take an optional `shortfall` (phase2.min_distance, a departure from Sec.
II-C): how far each member falls short of a distance, a constraint violation. Members without
one are ranked as the paper ranks them; any member with one is ranked behind them all, the
smaller the shortfall the better (Deb's constrained domination, as pymoo's NSGA-II applies it).
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
from pymoo.algorithms.moo.nsga2 import binary_tournament
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.core.selection import Selection
from pymoo.indicators.hv import HV
from pymoo.operators.crossover.pntx import SinglePointCrossover, TwoPointCrossover
from pymoo.operators.crossover.ux import UniformCrossover
from pymoo.operators.mutation.bitflip import BitflipMutation
from pymoo.operators.selection.tournament import TournamentSelection
from pymoo.operators.survival.rank_and_crowding import RankAndCrowding
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

CROSSOVERS = {
    "one_point": SinglePointCrossover,
    "two_point": TwoPointCrossover,
    "uniform": UniformCrossover,
}


class BitProblem(Problem):  # type: ignore[misc]
    """Only the shape of the search space: evaluation happens outside pymoo, in batches."""

    def __init__(self, n_var: int, n_obj: int, n_ieq_constr: int = 0):
        super().__init__(n_var=n_var, n_obj=n_obj, n_ieq_constr=n_ieq_constr, xl=0, xu=1, vtype=bool)


def scale_fitness(fitness: np.ndarray, scaling: str) -> np.ndarray:
    """Non-negative selection weights from raw fitness (Goldberg 1989, ch. 3; Grefenstette's GENESIS)."""
    f = np.maximum(np.asarray(fitness, float), 0.0)
    if scaling == "window":
        return f - f.min()
    if scaling == "linear":  # f' = a f + b with mean' = mean and max' = 2 mean, kept >= 0
        mean, top = f.mean(), f.max()
        if top <= mean:
            return np.ones_like(f)
        a = mean / (top - mean)
        return np.maximum(a * (f - mean) + mean, 0.0)
    return f


class RouletteWheelSelection(Selection):  # type: ignore[misc]
    """Fitness-proportionate selection (paper Sec. II-C): P(i) = f_i / sum f.

    Reads the (non-negative) selection weights from F = -weights (pymoo
    minimises). With every weight zero, the choice is uniform.
    """

    def _do(
        self,
        problem: Any,
        pop: Any,
        n_select: int,
        n_parents: int,
        *args: Any,
        random_state: np.random.Generator,
        **kwargs: Any,
    ) -> np.ndarray:
        fitness = np.maximum(-pop.get("F")[:, 0], 0.0)
        total = fitness.sum()
        p = fitness / total if total > 0 else np.full(len(pop), 1.0 / len(pop))
        return random_state.choice(len(pop), size=(n_select, n_parents), p=p)


def population(
    bits: np.ndarray, objectives: np.ndarray | None = None, shortfall: np.ndarray | None = None
) -> Population:
    """A pymoo population of chromosomes; objectives are maximised, so F = -objectives. A
    shortfall becomes the inequality constraint G = shortfall <= 0 (pymoo's CV = max(G, 0))."""
    pop = Population.new(X=bits.astype(bool))
    if objectives is not None:
        pop.set("F", -np.asarray(objectives, float).reshape(len(bits), -1))
    if shortfall is not None:
        pop.set("G", np.asarray(shortfall, float).reshape(len(bits), 1))
    return pop


def _problem(n_var: int, objectives: np.ndarray, shortfall: np.ndarray | None) -> BitProblem:
    return BitProblem(n_var, objectives.shape[1], 0 if shortfall is None else 1)


def offspring_phase1(
    bits: np.ndarray,
    fitness: np.ndarray,
    n: int,
    crossover: str,
    crossover_rate: float,
    mutation_rate: float,
    rng: np.random.Generator,
    scaling: str = "none",
) -> np.ndarray:
    """n children: roulette-wheel parents (on scaled fitness), crossover, bit flips."""
    problem = BitProblem(bits.shape[1], 1)
    pop = population(bits, scale_fitness(fitness, scaling))
    matings = (n + 1) // 2
    parents = RouletteWheelSelection().do(problem, pop, matings, 2, to_pop=False, random_state=rng)
    children = CROSSOVERS[crossover](prob=crossover_rate).do(problem, pop, parents, random_state=rng)
    children = BitflipMutation(prob=1.0, prob_var=mutation_rate).do(problem, children, random_state=rng)
    return np.asarray(children.get("X"), np.uint8)[:n]


def rank_and_crowding(
    objectives: np.ndarray, shortfall: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """NSGA-II's non-dominated rank and crowding distance of each member (maximised objectives).
    With a shortfall, the members without one are ranked among themselves; those with one come
    after the last of them, one rank per distinct shortfall, smallest first, crowding 0 (a
    tournament between them compares shortfalls, never crowding)."""
    if shortfall is not None:
        short = np.asarray(shortfall, float) > 0
        rank, crowd = np.zeros(len(objectives), int), np.zeros(len(objectives))
        after = 0
        if not short.all():
            rank[~short], crowd[~short] = rank_and_crowding(np.asarray(objectives)[~short])
            after = int(rank[~short].max()) + 1
        if short.any():
            rank[short] = after + np.unique(np.asarray(shortfall)[short], return_inverse=True)[1]
        return rank, crowd
    pop = population(np.zeros((len(objectives), 1), np.uint8), objectives)
    # keeping everyone splits no front, so survival draws nothing; a fixed generator
    # makes sure no hidden unseeded one is made
    RankAndCrowding().do(
        BitProblem(1, objectives.shape[1]),
        pop,
        n_survive=len(pop),
        random_state=np.random.default_rng(0),
    )
    return np.asarray(pop.get("rank"), int), np.asarray(pop.get("crowding"), float)


def offspring_phase2(
    bits: np.ndarray,
    objectives: np.ndarray,
    n: int,
    mutation_rate: float,
    rng: np.random.Generator,
    shortfall: np.ndarray | None = None,
) -> np.ndarray:
    """n children: binary tournaments on (domination, crowding), then bit flips only (Table I);
    with a shortfall, a tournament with a member short of the distance goes to the smaller one."""
    problem = _problem(bits.shape[1], objectives, shortfall)
    pop = population(bits, objectives, shortfall)
    rank, crowd = rank_and_crowding(objectives, shortfall)
    pop.set("rank", rank)
    pop.set("crowding", crowd)
    algorithm = SimpleNamespace(tournament_type="comp_by_dom_and_crowding", random_state=rng)
    parents = TournamentSelection(func_comp=binary_tournament).do(
        problem, pop, n, 1, to_pop=False, random_state=rng, algorithm=algorithm
    )
    children = Population.new(X=np.asarray(pop.get("X"))[parents[:, 0]].copy())
    children = BitflipMutation(prob=1.0, prob_var=mutation_rate).do(problem, children, random_state=rng)
    return np.asarray(children.get("X"), np.uint8)


def survive_phase2(
    objectives: np.ndarray, n: int, rng: np.random.Generator, shortfall: np.ndarray | None = None
) -> np.ndarray:
    """Indices of the n survivors of NSGA-II's rank-and-crowding survival; with a shortfall, the
    members without one survive first, then the smallest shortfalls (pymoo's feasibility split)."""
    pop = population(np.zeros((len(objectives), 1), np.uint8), objectives, shortfall)
    survivors = RankAndCrowding().do(
        _problem(1, objectives, shortfall), pop, n_survive=n, random_state=rng, return_indices=True
    )
    return np.asarray(survivors, int)


def front(objectives: np.ndarray, shortfall: np.ndarray | None = None) -> np.ndarray:
    """Indices of the first front: the non-dominated members, or with a shortfall the
    non-dominated members of those without one (the members of rank 0 in rank_and_crowding)."""
    if shortfall is None:
        return non_dominated(objectives)
    return np.flatnonzero(rank_and_crowding(objectives, shortfall)[0] == 0)


def non_dominated(objectives: np.ndarray) -> np.ndarray:
    """Indices of the members no other member dominates (maximised objectives)."""
    return np.asarray(NonDominatedSorting().do(-np.asarray(objectives, float), only_non_dominated_front=True))


def hypervolume(objectives: np.ndarray, reference: np.ndarray) -> float:
    """Area dominated by the set and dominating the reference point (maximised objectives)."""
    F = -np.asarray(objectives, float)
    ref = -np.asarray(reference, float)
    keep = (ref > F).all(axis=1)
    if not keep.any():
        return 0.0
    return float(HV(ref_point=ref)(F[keep]))
