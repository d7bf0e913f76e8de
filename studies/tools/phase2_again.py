"""Phase 2 again from a run's phase 1, with other settings, into a new run directory: the
A/B of a phase-2 setting with phase 1 held fixed.

    python scripts/phase2_again.py RUN_DIR OUT_DIR KEY=VALUE [KEY=VALUE ...]
        [--fresh-stream] [--from-checkpoint]

e.g. `python scripts/phase2_again.py runs/paper-oscillator-seed0 runs/p2-signed-seed0
'sim.step_length="signed"'`. Phase 1 selects on f_distance alone, so a setting that only moves eq. 5
or eq. 6 (the step length, say) changes nothing before phase 2: the run's phase 1 is the one the
other setting's run would have had.

By default the random stream is the run's own: phase 1's operators are replayed on the stored
distances (no simulation), every generation's children checked chromosome by chromosome against the
stored ones, and phase 2 starts from the replayed generator. OUT_DIR's phase 2 is then, bit for bit,
the phase 2 of `bipedevo run` with the run's settings and KEY=VALUE (the replay is checked once more
on the source run's own phase 2: its generation 0 must be the chromosomes the replayed generator
draws). --fresh-stream draws phase 2's stream afresh from [seed, 2] instead (the first A/B did).
--from-checkpoint takes phase 1's last population and generator from RUN_DIR's checkpoint, which
must be at the end of phase 1 (a run of phase 1 only, `--set phase2.generations=0`, or one
stopped before its first phase-2 generation): the only way where the replay cannot follow phase 1, as
under a plan that draws phase 1's episodes anew (curriculum-v1) and evaluates the elites again; phase 2 is
then, bit for bit, the run's with KEY=VALUE as well. Both flags together take the checkpoint's population
and draw phase 2's stream afresh from [seed, 2]: the same phase 1 and the same episodes (they are drawn on
streams of their own), another draw of phase 2's operators, the spread of one configuration's result.
Prints the generations' best distance and movability as it goes and the preferred robot at the end.
OUT_DIR holds phase 2's rows only (phase 1's stay in RUN_DIR; its summary has no phase-1 best).
studies/LOG.md, "The oscillator at the paper's budget on the hard floor".
"""

from __future__ import annotations

import argparse
import json
import sqlite3
from pathlib import Path

import numpy as np

from bipedevo import config as config_mod
from bipedevo import genome
from bipedevo.config import Config
from bipedevo.evaluation import plan
from bipedevo.evaluation.evaluators import LocalEvaluator
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution.two_phase import (
    Evolution,
    EvolutionState,
    first_generator,
    generator_at,
    phase1_offspring,
    phase2_seeds,
)
from bipedevo.progress import Progress
from bipedevo.store import RunStore, StoreError, integrity

POPULATION = """
SELECT i.genome, i.distance, i.efficiency, i.movability, p.src_generation, p.src_idx
FROM population p JOIN individuals i
  ON i.phase = 1 AND i.generation = p.src_generation AND i.idx = p.src_idx
WHERE p.phase = 1 AND p.generation = ? ORDER BY p.slot
"""
NEW_ROWS = """
SELECT genome, distance FROM individuals
WHERE phase = ? AND generation = ? AND idx >= ? ORDER BY idx
"""


def last_population(con: sqlite3.Connection, cfg: Config, nbits: int) -> EvolutionState:
    last = cfg.phase1.generations - 1
    rows = con.execute(POPULATION, (last,)).fetchall()
    if len(rows) != cfg.phase1.population:
        raise SystemExit(f"phase 1's last population has {len(rows)} members, not the config's")
    return EvolutionState(
        1,
        last,
        np.stack([genome.from_hex(r[0], nbits) for r in rows]),
        np.array([r[1:4] for r in rows], float),
        np.array([r[4:6] for r in rows], np.int64),
        {},
    )


def _stored(
    con: sqlite3.Connection, phase: int, generation: int, first: int, nbits: int
) -> tuple[np.ndarray, np.ndarray]:
    rows = con.execute(NEW_ROWS, (phase, generation, first)).fetchall()
    return np.stack([genome.from_hex(r[0], nbits) for r in rows]), np.array([r[1] for r in rows], float)


def replay_phase1(con: sqlite3.Connection, cfg: Config) -> np.random.Generator:
    """The generator as the run left phase 1: Evolution.start's and phase1_offspring's draws, fed
    the stored distances; raises if a replayed chromosome differs from the stored one."""
    bp, p1 = Blueprint(cfg), cfg.phase1
    nbits = bp.layout.total_bits
    rng = first_generator(cfg.seed)
    bits = bp.layout.random(p1.population, rng)
    stored_bits, fitness = _stored(con, 1, 0, 0, nbits)
    if not np.array_equal(bits, stored_bits):
        raise SystemExit("replay: phase 1's generation 0 differs from the stored one")
    for generation in range(1, p1.generations):
        elites, children = phase1_offspring(p1, bits, fitness, rng)
        stored_bits, child_fitness = _stored(con, 1, generation, p1.elites, nbits)
        if not np.array_equal(children, stored_bits):
            raise SystemExit(f"replay: phase 1's generation {generation} differs from the stored one")
        bits = np.concatenate([bits[elites], children])
        fitness = np.concatenate([fitness[elites], child_fitness])
    return rng


def check_phase2_start(
    con: sqlite3.Connection, cfg: Config, rng: np.random.Generator, last: EvolutionState
) -> None:
    """The source run's phase-2 generation 0 past its seeds is what the replayed generator draws."""
    bp, p2 = Blueprint(cfg), cfg.phase2
    probe = generator_at(rng.bit_generator.state)
    if not con.execute("SELECT 1 FROM individuals WHERE phase = 2 LIMIT 1").fetchall():
        raise SystemExit(
            "the source run has no phase 2 to check the replay against (stopped after phase 1?): "
            "--from-checkpoint takes phase 1 from its checkpoint instead"
        )
    stored, _ = _stored(con, 2, 0, 0, bp.layout.total_bits)
    seeds = phase2_seeds(last.bits, last.objectives[:, 0], p2.seeds_from_phase1)
    fresh = bp.layout.random(p2.population - len(seeds), probe)
    if not np.array_equal(stored[len(stored) - len(fresh) :], fresh):
        raise SystemExit("replay: the source run's phase 2 did not start from the replayed generator")


def checkpoint_at_phase1_end(source: Path, cfg: Config) -> EvolutionState:
    """The source's checkpoint, refused unless it holds phase 1's last generation (unfinished, or
    finished by a run of phase 1 only) and the run directory is whole and this config's (the
    checks a resume makes, store/integrity.py)."""
    store = RunStore(source, readonly=True)
    try:
        arrays, meta = store.load_checkpoint()
        state = EvolutionState.from_checkpoint(arrays, meta)
        integrity.verify_resumable(store, cfg, state.phase, state.generation, meta)
    except StoreError as exc:
        raise SystemExit(f"{source}: {exc}") from exc
    finally:
        store.close()
    last = cfg.phase1.generations - 1
    # done there only where the run has no phase 2 (`phase2.generations = 0`): its end saved the
    # state phase 1 left, the generator untouched
    done_there = cfg.phase2.generations == 0
    if (state.phase, state.generation, state.done) != (1, last, done_there):
        at = f"phase {state.phase}, generation {state.generation}{' (finished)' if state.done else ''}"
        raise SystemExit(f"{source}'s checkpoint is at {at}, not at the end of phase 1 (generation {last})")
    if state.bits.shape != (cfg.phase1.population, Blueprint(cfg).layout.total_bits):
        raise SystemExit(f"{source}'s checkpoint does not hold a population of this config's chromosomes")
    state.done = False  # phase 2 is OUT_DIR's to run
    return state


def fresh_phase2_stream(seed: int) -> dict[str, object]:
    """Phase 2's generator drawn afresh from [seed, 2], not from where phase 1 left the run's."""
    return dict(np.random.default_rng([seed, 2]).bit_generator.state)


def phase1_from_rows(source: Path, own: Config, cfg: Config, fresh_stream: bool) -> EvolutionState:
    """Phase 1's last population from the source's rows, with the generator replayed (checked
    chromosome by chromosome and against the source's own phase 2) or, with fresh_stream, drawn
    afresh from [seed, 2]."""
    if not fresh_stream and plan.episodes(own, 1).redrawn:
        raise SystemExit(
            f"{source} draws phase 1's episodes anew each generation and evaluates its elites again:"
            " the replay cannot follow it; --from-checkpoint takes phase 1 from a checkpoint at its end"
        )
    con = sqlite3.connect(f"file:{(source / 'run.sqlite').resolve()}?mode=ro", uri=True)
    try:
        state = last_population(con, cfg, Blueprint(cfg).layout.total_bits)
        if fresh_stream:
            state.rng_state = fresh_phase2_stream(cfg.seed)
            return state
        rng = replay_phase1(con, own)
        check_phase2_start(con, own, rng, state)
    finally:
        con.close()
    state.rng_state = dict(rng.bit_generator.state)
    print("phase 1 replayed: every chromosome as stored; the source's phase 2 starts from it", flush=True)
    return state


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter, allow_abbrev=False
    )
    parser.add_argument("run_dir", type=Path, help="the source run: its phase 1 is kept")
    parser.add_argument("out_dir", type=Path, help="the new run directory, phase 2's rows")
    parser.add_argument(
        "keys", nargs="*", default=[], metavar="KEY=VALUE", help="config keys, as `bipedevo run --set`"
    )
    parser.add_argument(
        "--fresh-stream", action="store_true", help="phase 2's stream drawn afresh from [seed, 2]"
    )
    parser.add_argument(
        "--from-checkpoint", action="store_true", help="phase 1 from RUN_DIR's checkpoint at its end"
    )
    return parser.parse_args(argv)


def main() -> None:
    args = parse_args()
    source, out = args.run_dir, args.out_dir
    overrides: dict[str, object] = {}
    try:
        for item in args.keys:
            overrides = config_mod.merge(overrides, config_mod.parse_override(item))  # two keys of one table
        own = config_mod.load(source / "config.toml")
        cfg = config_mod.load(source / "config.toml", overrides=overrides)
    except config_mod.ConfigError as err:  # a key that does not exist, a value out of range
        raise SystemExit(f"{source}: {err}") from None
    if args.from_checkpoint:
        state = checkpoint_at_phase1_end(source, own)
        if args.fresh_stream:
            state.rng_state = fresh_phase2_stream(cfg.seed)
            print("phase 1 from the checkpoint: its last population; phase 2's stream afresh", flush=True)
        else:
            print("phase 1 from the checkpoint: its last population and generator", flush=True)
    else:
        state = phase1_from_rows(source, own, cfg, args.fresh_stream)
    store = RunStore(out)
    parent = RunStore(source, readonly=True)
    try:
        parent_id = parent.stored_run_id()
    finally:
        parent.close()
    lineage = {
        "parent": parent_id,
        "parent_dir": str(source),
        "phase1_from": "checkpoint" if args.from_checkpoint else "rows",
        "phase2_stream": "fresh" if args.fresh_stream else "own",
        "keys": list(args.keys),
    }
    store.create(cfg, lineage=lineage)
    evo = Evolution(cfg, LocalEvaluator(cfg), store, Progress("quiet"))
    while not state.done:
        state = evo.step(state)
        if state.phase == 2 and state.generation % 10 == 0 and not state.done:
            o = state.objectives
            print(
                f"phase 2 gen {state.generation}: distance best {o[:, 0].max():.3f} mean {o[:, 0].mean():.3f}"
                f", movability best {o[:, 2].max():.3f}",
                flush=True,
            )
    summary = store.read_summary() or {}
    print(json.dumps({"preferred": summary.get("preferred"), "front_size": len(summary.get("front", []))}))


if __name__ == "__main__":
    main()
