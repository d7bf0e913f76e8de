"""The two-phase co-evolution (paper Sec. II-C, Table I, Sec. III) as an explicit state machine.

Phase 1 maximises f_distance with a generational GA (roulette-wheel selection,
crossover, bit flips, optional elites). Phase 2 starts from phase 1's best 20
plus random chromosomes and runs NSGA-II with mutation only on
(f_efficiency, f_movability). The whole optimiser state is a few arrays and the
generator's state (EvolutionState): it is checkpointed after every generation,
and a resumed run continues bit for bit.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bipedevo import genome, provenance
from bipedevo.config import Config, Phase1Config, Phase2Config
from bipedevo.evaluation import plan
from bipedevo.evaluation.evaluators import Evaluation, Evaluator
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import operators, validation
from bipedevo.simulation.objectives import cost_of_transport
from bipedevo.simulation.status import Status
from bipedevo.store import RunStore, StoreError, integrity, run_id

PHASE2_OBJECTIVES = ("efficiency", "movability")
HV_REFERENCE = np.zeros(2)  # (efficiency, movability): a robot must beat both to count


@dataclass
class EvolutionState:
    """Everything the next generation depends on."""

    phase: int
    generation: int  # index of the last complete generation in this phase
    bits: np.ndarray  # (pop, total_bits) uint8: the current population
    objectives: np.ndarray  # (pop, 3): distance, efficiency, movability
    src: np.ndarray  # (pop, 2): (generation, idx) of each member's individuals row in this phase
    rng_state: dict[str, Any]
    evaluations: int = 0
    done: bool = False

    def arrays(self) -> dict[str, np.ndarray]:
        return {"bits": self.bits, "objectives": self.objectives, "src": self.src}

    def meta(self) -> dict[str, Any]:
        return {
            "phase": self.phase,
            "generation": self.generation,
            "rng_state": self.rng_state,
            "evaluations": self.evaluations,
            "done": self.done,
            "format": 1,
        }

    @classmethod
    def from_checkpoint(cls, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> EvolutionState:
        try:
            return cls(
                int(meta["phase"]),
                int(meta["generation"]),
                arrays["bits"].astype(np.uint8),
                arrays["objectives"].astype(float),
                arrays["src"].astype(np.int64),
                meta["rng_state"],
                int(meta["evaluations"]),
                bool(meta["done"]),
            )
        except KeyError as exc:
            raise StoreError(f"checkpoint is missing {exc}; it is corrupt or from another version") from exc


@dataclass
class GenerationReport:
    """What a progress display shows after each generation."""

    phase: int
    generation: int
    generations: int
    stats: dict[str, Any]
    evaluations: int
    wall_seconds: float
    elapsed: float
    remaining_generations: int = 0
    extra: dict[str, Any] = field(default_factory=dict)


def generator_at(state: Mapping[str, Any]) -> np.random.Generator:
    """The run's random stream where a checkpoint (or a replay) left it."""
    rng = np.random.Generator(np.random.PCG64())
    rng.bit_generator.state = state
    return rng


def first_generator(seed: int) -> np.random.Generator:
    """The run's one random stream at its start: every draw of both phases comes from it."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))


def phase1_offspring(
    p1: Phase1Config, bits: np.ndarray, fitness: np.ndarray, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Phase 1's next generation before it is evaluated: the indices of the elites (carried with
    their objectives) and the children. Selection reads f_distance alone, which is what lets
    studies/tools/phase2_again.py replay phase 1 from the stored distances."""
    elites = np.argsort(-fitness, kind="stable")[: p1.elites]
    children = operators.offspring_phase1(
        bits,
        fitness,
        p1.population - p1.elites,
        p1.crossover,
        p1.crossover_rate,
        p1.mutation_rate,
        rng,
        p1.fitness_scaling,
    )
    return elites, children


def phase2_seeds(bits: np.ndarray, distance: np.ndarray, count: int) -> list[int]:
    """The indices of phase 1's best distinct chromosomes by distance, at most count: a copy
    adds nothing to a population."""
    seeds: list[int] = []
    seen: set[bytes] = set()
    for i in np.argsort(-distance, kind="stable"):
        if len(seeds) >= count:  # first: count 0 seeds nothing (phase 2 starts from random robots)
            break
        key = bits[i].tobytes()
        if key not in seen:
            seen.add(key)
            seeds.append(int(i))
    return seeds


def shortfall(p2: Phase2Config, objectives: np.ndarray) -> np.ndarray | None:
    """How far each member's f_distance (objectives[:, 0]) falls short of phase2.min_distance,
    m, the constraint phase 2's operators rank by; None with the rule off (the paper's phase 2)."""
    if p2.min_distance <= 0:
        return None
    return np.maximum(p2.min_distance - objectives[:, 0], 0.0)


def _objective_matrix(ev: Evaluation) -> np.ndarray:
    o = ev.objectives
    return np.stack([o["distance"], o["efficiency"], o["movability"]], axis=1)


class Evolution:
    def __init__(
        self,
        config: Config,
        evaluator: Evaluator,
        store: RunStore,
        on_generation: Callable[[GenerationReport], None] | None = None,
    ):
        self.config = config
        self.evaluator = evaluator
        self.store = store
        self.blueprint = Blueprint(config)
        self.run = run_id(config)
        self.on_generation = on_generation
        self.started = time.perf_counter()
        self.wall_total = 0.0

    # -- the loop ------------------------------------------------------------------
    def start(self) -> EvolutionState:
        rng = first_generator(self.config.seed)
        bits = self.blueprint.layout.random(self.config.phase1.population, rng)
        return self._record(1, 0, bits, None, rng, evaluations=0)

    def resume(self) -> EvolutionState:
        """The state of the last checkpoint, after checking that the run directory is whole and
        this run's (store/integrity.py); a finished run only gets a missing summary.json back."""
        arrays, meta = self.store.load_checkpoint()
        state = EvolutionState.from_checkpoint(arrays, meta)
        if state.bits.shape[1] != self.blueprint.layout.total_bits:
            raise StoreError("checkpoint does not match the run's config (chromosome length differs)")
        integrity.verify_resumable(self.store, self.config, state.phase, state.generation, meta)
        if state.done:
            if self.store.read_summary() is None:
                self.store.write_summary(self._summary(state))
            return state
        integrity.check_engine(self.store)  # a finished run computes nothing more: any engine reads it
        self.store.truncate_after(state.phase, state.generation)
        return state

    def run_to_end(self, state: EvolutionState) -> EvolutionState:
        while not state.done:
            state = self.step(state)
        return state

    def step(self, state: EvolutionState) -> EvolutionState:
        p1, p2 = self.config.phase1, self.config.phase2
        rng = generator_at(state.rng_state)
        if state.phase == 1 and state.generation + 1 < p1.generations:
            return self._phase1_generation(state, rng)
        if state.phase == 1 and p2.generations > 0:
            return self._phase2_start(state, rng)
        if state.phase == 2 and state.generation + 1 < p2.generations:
            return self._phase2_generation(state, rng)
        return self._finish(state)

    # -- phase 1 -----------------------------------------------------------------------
    def _phase1_generation(self, state: EvolutionState, rng: np.random.Generator) -> EvolutionState:
        elites, children = phase1_offspring(self.config.phase1, state.bits, state.objectives[:, 0], rng)
        carried = (state.bits[elites], state.objectives[elites], state.src[elites])
        return self._record(1, state.generation + 1, children, carried, rng, state.evaluations)

    # -- phase 2 -----------------------------------------------------------------------
    def _phase2_start(self, state: EvolutionState, rng: np.random.Generator) -> EvolutionState:
        p2 = self.config.phase2
        seeds = phase2_seeds(state.bits, state.objectives[:, 0], p2.seeds_from_phase1)
        fresh = self.blueprint.layout.random(p2.population - len(seeds), rng)
        bits = np.concatenate([state.bits[seeds], fresh]) if seeds else fresh
        return self._record(2, 0, bits, None, rng, state.evaluations)

    def _phase2_generation(self, state: EvolutionState, rng: np.random.Generator) -> EvolutionState:
        p2 = self.config.phase2
        obj2 = state.objectives[:, 1:]
        children = operators.offspring_phase2(
            state.bits, obj2, p2.population, p2.mutation_rate, rng, shortfall(p2, state.objectives)
        )
        return self._record(
            2,
            state.generation + 1,
            children,
            (state.bits, state.objectives, state.src),
            rng,
            state.evaluations,
            survival=True,
        )

    # -- evaluation and records -------------------------------------------------------------
    def _record(
        self,
        phase: int,
        generation: int,
        new_bits: np.ndarray,
        carried: tuple[np.ndarray, np.ndarray, np.ndarray] | None,
        rng: np.random.Generator,
        evaluations: int,
        survival: bool = False,
    ) -> EvolutionState:
        """Evaluate new_bits, form the population, write its rows, checkpoint."""
        t0 = time.perf_counter()
        under = plan.episodes(self.config, phase, generation)
        if carried is not None and under.redrawn:
            # the carried members' objectives are of another generation's episodes: evaluated
            # again on this one's beside the children, as rows of this generation
            new_bits, carried = np.concatenate([carried[0], new_bits]), None
        ev = self.evaluator.evaluate(new_bits, episodes=under)
        new_obj = _objective_matrix(ev)
        offset = 0 if carried is None or survival else len(carried[0])
        rows = self._individual_rows(phase, generation, new_bits, ev, offset)
        new_src = np.stack([np.full(len(new_bits), generation), offset + np.arange(len(new_bits))], axis=1)
        if carried is None:
            bits, obj, src = new_bits, new_obj, new_src
        else:
            bits = np.concatenate([carried[0], new_bits])
            obj = np.concatenate([carried[1], new_obj])
            src = np.concatenate([carried[2], new_src])
        if survival:
            p2 = self.config.phase2
            keep = operators.survive_phase2(obj[:, 1:], p2.population, rng, shortfall(p2, obj))
            bits, obj, src = bits[keep], obj[keep], src[keep]
        short = shortfall(self.config.phase2, obj) if phase == 2 else None
        rank = operators.rank_and_crowding(obj[:, 1:], short)[0] if phase == 2 else None
        evaluations += len(new_bits)
        wall = time.perf_counter() - t0
        self.wall_total += wall
        stats = self._stats(phase, obj, ev, short)
        population = [
            {
                "run": self.run,
                "phase": phase,
                "generation": generation,
                "slot": s,
                "src_generation": int(src[s, 0]),
                "src_idx": int(src[s, 1]),
                "rank": None if rank is None else int(rank[s]),
            }
            for s in range(len(bits))
        ]
        gen_row = {
            "run": self.run,
            "phase": phase,
            "generation": generation,
            **stats,
            "evaluations": evaluations,
            "wall_seconds": wall,
            "evals_per_second": len(new_bits) / wall if wall > 0 else None,
        }
        self.store.write_generation(rows, population, gen_row)
        state = EvolutionState(phase, generation, bits, obj, src, dict(rng.bit_generator.state), evaluations)
        self.store.save_checkpoint(state.arrays(), state.meta())
        if self.on_generation is not None:
            total = self.config.phase1.generations if phase == 1 else self.config.phase2.generations
            remaining = (total - generation - 1) + (self.config.phase2.generations if phase == 1 else 0)
            self.on_generation(
                GenerationReport(
                    phase,
                    generation,
                    total,
                    stats,
                    evaluations,
                    wall,
                    time.perf_counter() - self.started,
                    remaining,
                    {"new": len(new_bits)},
                )
            )
        return state

    def _individual_rows(
        self, phase: int, generation: int, bits: np.ndarray, ev: Evaluation, offset: int
    ) -> list[dict[str, Any]]:
        r, o = ev.result, ev.objectives
        leg = self.config.body.dimensions.leg_length
        cot = cost_of_transport(r.abs_work, r.mass, r.distance, self.config.sim.physics.gravity)
        return [
            {
                "run": self.run,
                "phase": phase,
                "generation": generation,
                "idx": offset + i,
                "genome": genome.to_hex(bits[i]),
                "shank_length": float(ev.shank_length[i]),
                "thigh_length": float(leg - ev.shank_length[i]),
                "distance": float(o["distance"][i]),
                "efficiency": float(o["efficiency"][i]),
                "movability": float(o["movability"][i]),
                "torque_integral": float(r.torque_integral[i]),
                "abs_work": float(r.abs_work[i]),
                "cost_of_transport": float(cot[i]) if np.isfinite(cot[i]) else None,
                "n_steps": len(r.step_lengths[i]),
                "step_lengths": json.dumps(r.step_lengths[i].tolist()),
                "n_touchdowns": len(r.touchdowns[i]),
                "sim_time": float(r.end_time[i]),
                "status": Status(int(r.status[i])).label,
                "reason": r.reason[i],
            }
            for i in range(len(bits))
        ]

    @staticmethod
    def _stats(phase: int, obj: np.ndarray, ev: Evaluation, short: np.ndarray | None) -> dict[str, Any]:
        failed = int(sum(Status(int(s)).failed for s in ev.result.status))
        stats: dict[str, Any] = {
            "best_distance": float(obj[:, 0].max()),
            "mean_distance": float(obj[:, 0].mean()),
            "best_efficiency": None,
            "mean_efficiency": None,
            "best_movability": None,
            "mean_movability": None,
            "front_size": None,
            "hypervolume": None,
            "failed": failed,
        }
        if phase == 2:
            front = operators.front(obj[:, 1:], short)
            stats.update(
                best_efficiency=float(obj[:, 1].max()),
                mean_efficiency=float(obj[:, 1].mean()),
                best_movability=float(obj[:, 2].max()),
                mean_movability=float(obj[:, 2].mean()),
                front_size=len(front),
                hypervolume=operators.hypervolume(obj[front, 1:], HV_REFERENCE),
            )
        return stats

    # -- the end ---------------------------------------------------------------------------------
    def _finish(self, state: EvolutionState) -> EvolutionState:
        self.store.write_summary(self._summary(state))
        state.done = True
        self.store.save_checkpoint(state.arrays(), state.meta())
        return state

    def _summary(self, state: EvolutionState) -> dict[str, Any]:
        """summarize()'s, with the preferred solution chosen by validation where the config
        asks for it (evolution/validation.py). The front's validation episodes run on this
        machine's cores, a Ray run's too: a front is at most a population, about as much work as
        one robust generation, and the count needs each episode's ending, which an evaluator's
        combined objectives do not keep."""
        summary = {**summarize(self.store, state), "code": provenance.identity()}
        if self.config.choice.rule == "validated" and summary["front"]:
            candidates = summary["front"]
            if self.config.choice.pool == "population":
                candidates = pool_members(self.store, summary["front"])
            slots = [m["slot"] for m in candidates]
            # a local evaluator's threads (a resume's --workers included); Ray's: every core here
            threads = int(getattr(self.evaluator, "threads", 0))
            summary["preferred"], summary["validation"] = validation.validate_front(
                self.config, candidates, state.bits[slots], threads
            )
        return summary


def _member(store: RunStore, phase: int, src: np.ndarray) -> dict[str, Any]:
    row = store.individual(phase, int(src[0]), int(src[1]))
    assert row is not None  # a population's member is a row of its generation
    out = {k: v for k, v in row.items() if k != "run"}
    out["step_lengths"] = json.loads(out["step_lengths"])
    return out


FINAL_POPULATION = """
SELECT slot, src_generation, src_idx FROM population
WHERE phase = 2 AND generation = (SELECT MAX(generation) FROM population WHERE phase = 2)
ORDER BY slot
"""


def final_population(store: RunStore) -> list[tuple[int, int, int]]:
    """The stored final phase-2 population: (slot, generation, idx) of each member's row."""
    return [
        (int(r["slot"]), int(r["src_generation"]), int(r["src_idx"])) for r in store.query(FINAL_POPULATION)
    ]


def pool_members(
    store: RunStore, front: list[dict[str, Any]], population: list[tuple[int, int, int]] | None = None
) -> list[dict[str, Any]]:
    """What `choice.pool = "population"` chooses from: the front, in the paper's
    order, then the final population's other distinct chromosomes ((slot, generation, idx)
    each; by default the store's, final_population()), by the same order (best f_movability,
    then f_efficiency, then slot). The front is the trade-off between eq. 5 and 6 on the
    episodes evolution saw; a robot a little behind it on both can walk on through
    perturbations that stop every front member (studies/LOG.md, "The weakest perturbation in
    the choice")."""
    seen = {m["genome"] for m in front}
    rest = []
    for slot, generation, idx in final_population(store) if population is None else population:
        m = _member(store, 2, np.array([generation, idx]))
        if m["genome"] in seen:
            continue
        seen.add(m["genome"])
        m["slot"] = slot
        rest.append(m)
    rest.sort(key=lambda m: (-m["movability"], -m["efficiency"], m["slot"]))
    return [*front, *rest]


def summarize(store: RunStore, state: EvolutionState) -> dict[str, Any]:
    """summary.json: phase 1's best, the final front and the preferred solution (paper Sec. III)."""
    config = store.load_config()
    summary: dict[str, Any] = {
        "run": run_id(config),
        "evaluations": state.evaluations,
        "phase": state.phase,
        "generation": state.generation,
    }
    if state.phase == 1:
        best = int(np.argmax(state.objectives[:, 0]))
        summary.update(phase1_best=_member(store, 1, state.src[best]), preferred=None, front=[])
        return summary
    p1_last = store.query("SELECT MAX(generation) AS g FROM generations WHERE phase = 1")[0]["g"]
    if p1_last is not None:
        best_row = store.query(
            "SELECT p.src_generation AS g, p.src_idx AS i FROM population p JOIN individuals d "
            "ON d.phase = 1 AND d.generation = p.src_generation AND d.idx = p.src_idx "
            "WHERE p.phase = 1 AND p.generation = ? ORDER BY d.distance DESC, p.slot LIMIT 1",
            (p1_last,),
        )[0]
        summary["phase1_best"] = _member(store, 1, np.array([best_row["g"], best_row["i"]]))
    front_idx = operators.front(state.objectives[:, 1:], shortfall(config.phase2, state.objectives))
    members, seen = [], set()
    for s in sorted(front_idx, key=lambda s: (-state.objectives[s, 2], -state.objectives[s, 1], s)):
        m = _member(store, 2, state.src[s])
        if m["genome"] in seen:
            continue
        seen.add(m["genome"])
        m["slot"] = int(s)
        members.append(m)
    summary["front"] = members
    # the preferred solution: the front's best f_movability (ties: best f_efficiency, then slot)
    summary["preferred"] = members[0] if members else None
    return summary
