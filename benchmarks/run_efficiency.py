"""A run's efficiency against the engine floor, generation by generation.

    python benchmarks/run_efficiency.py RUN_DIR [--generations 1:0 1:300 2:299] [--repeats 3]

For each named generation (phase:generation) it re-simulates that generation's
population from the run's database three ways, interleaved: the NumPy loop, the
compiled loop, and Batch.rollout stepping the same models through the NumPy
loop's recorded controls with nothing else (the engine floor). It prints each
against the floor, and the generation's own wall time in the run (evaluation,
selection, records and checkpoint) against the floor: the run-level efficiency.
The floor steps each robot for exactly the control steps it lived (one
Batch.rollout call per distinct episode length), so it is the physics a
generation cannot avoid.
Run it on a quiet machine; the run's wall times are those of the run's machine.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time
from pathlib import Path

import numpy as np
from mujoco import batch as mjbatch

from bipedevo import config as config_mod
from bipedevo import engine
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.simulation.morphology import compile_model
from bipedevo.simulation.readout import Readout
from bipedevo.store import RunStore


def _floor(
    models: list, initial: object, sim: object, controls: np.ndarray, steps: np.ndarray, threads: int
) -> float:
    """Seconds for Batch.rollout to step each robot through its recorded controls for exactly the
    control steps it lived, nothing else: one call per distinct episode length."""
    b = mjbatch.Batch(models[0], len(models), threads)
    b.set_models(list(models))
    Readout(b, models, sim).place(initial)  # type: ignore[arg-type]
    substeps = sim.substeps  # type: ignore[attr-defined]
    seconds = 0.0
    for k in np.unique(steps[steps > 0]):
        ids = np.flatnonzero(steps == k).astype(np.int32)
        per_substep = np.ascontiguousarray(np.repeat(controls[ids, :k], substeps, axis=1))
        start = time.perf_counter()
        b.rollout(int(k) * substeps, control=per_substep, ids=ids, record=())
        seconds += time.perf_counter() - start
    return seconds


def measure(run_dir: Path, phase: int, generation: int, repeats: int, threads: int) -> dict[str, object]:
    cfg = config_mod.loads((run_dir / "config.toml").read_text())
    store = RunStore(run_dir, readonly=True)
    rows = store.query(
        "SELECT genome FROM individuals WHERE phase = ? AND generation = ? ORDER BY idx", (phase, generation)
    )
    (wall,) = [
        float(r["wall_seconds"])
        for r in store.query(
            "SELECT wall_seconds FROM generations WHERE phase = ? AND generation = ?", (phase, generation)
        )
    ]
    bp = Blueprint(cfg)
    bits = bp.chromosomes(rows)
    ph = bp.decode(bits)
    models = [compile_model(m, cfg.sim) for m in ph.morphologies]

    def run(loop: str, trace: bool = False, terminate: bool = True):  # type: ignore[no-untyped-def]
        sim = dataclasses.replace(cfg.sim, loop=loop)
        return engine.rollout_models(
            models, ph.initial, bp.controller, ph.params, ph.controller_state, sim, threads, trace, terminate
        )

    run("compiled")  # load the compiled loop
    python_t, compiled_t, floor_t = [], [], []
    for _ in range(repeats):
        start = time.perf_counter()
        traced = run("python", trace=True)
        python_t.append(time.perf_counter() - start)
        start = time.perf_counter()
        run("compiled")
        compiled_t.append(time.perf_counter() - start)
        assert traced.trace is not None
        steps = np.round(traced.end_time / cfg.sim.control_dt).astype(int)
        floor_t.append(_floor(models, ph.initial, cfg.sim, traced.trace.torque, steps, threads))
    physics_steps = float(traced.end_time.sum() / cfg.sim.timestep)
    floor = statistics.median(floor_t)
    return {
        "generation": f"{phase}:{generation}",
        "robots": len(rows),
        "physics_steps_lived": physics_steps,
        "engine_floor_s": floor,
        "python_loop_s": statistics.median(python_t),
        "compiled_loop_s": statistics.median(compiled_t),
        "run_wall_s": wall,
    }


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("run_dir", type=Path)
    p.add_argument("--generations", nargs="*", default=["1:100", "1:599", "2:299"])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--threads", type=int, default=0)
    args = p.parse_args()
    for item in args.generations:
        phase, generation = (int(x) for x in item.split(":"))
        print(json.dumps(measure(args.run_dir, phase, generation, args.repeats, args.threads)))


if __name__ == "__main__":
    main()
