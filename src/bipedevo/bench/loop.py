"""The compiled episode loop against the NumPy loop and against the engine alone, in one run.

Two workloads, each measured interleaved (the machines are shared and noisy:
compare ratios, not rates):

- **A whole-episode batch** (termination off, every robot runs every step): the
  compiled loop against Batch.rollout stepping the same models through the same
  controls with no controller at all (the engine floor; target >= 0.95), and the
  NumPy loop against the same floor.
- **A realistic generation** (termination on): random chromosomes, most of which
  fall within a second, with a few copies of the shipped walker, which run the
  whole episode, as in a phase-1 generation once a walker is found. The compiled
  loop against the NumPy loop (target >= 1.5x on 2 cores).
"""

from __future__ import annotations

import dataclasses
import os
import statistics
import time
from typing import Any

import mujoco
import numpy as np

from bipedevo import config as config_mod
from bipedevo import engine
from bipedevo.bench.rollout import engine_floor
from bipedevo.config import Config
from bipedevo.evaluation.phenotype import Blueprint, Phenotypes
from bipedevo.interop.robot import EXAMPLE_WALKER, load_robot
from bipedevo.simulation import numpy_loop
from bipedevo.simulation.morphology import compile_model
from bipedevo.simulation.results import InitialState


def walkers_fit(cfg: Config) -> bool:
    """Whether the shipped walker (the quick preset's network, model A) is a robot of cfg: the
    same body model, controller and network shape (another size is not)."""
    if cfg.body.model != "A" or cfg.controller.kind != "network":
        return False
    bp = Blueprint(cfg)
    ours = bp.decode(bp.layout.random(1, np.random.default_rng(0))).params
    walker = load_robot(EXAMPLE_WALKER).params
    return bool(
        walker.w_hidden.shape[1:] == ours.w_hidden.shape[1:]
        and walker.w_out.shape[1:] == ours.w_out.shape[1:]
    )


def _generation(cfg: Config, nsim: int, walkers: int, seed: int) -> tuple[Phenotypes, int]:
    """nsim random robots of cfg, with the shipped walker in `walkers` random rows where it fits;
    and how many rows hold it (0 where it does not fit)."""
    bp = Blueprint(cfg)
    ph = bp.decode(bp.layout.random(nsim, np.random.default_rng(seed)))
    if walkers <= 0 or not walkers_fit(cfg):
        return ph, 0
    walker = load_robot(EXAMPLE_WALKER)
    # at random places, as selection leaves them in a generation
    rows = np.sort(np.random.default_rng(seed + 1).choice(nsim, size=walkers, replace=False))
    params = ph.params
    w_hidden, w_out = params.w_hidden.copy(), params.w_out.copy()
    w_hidden[rows], w_out[rows] = walker.params.w_hidden[0], walker.params.w_out[0]
    init = ph.initial
    fields = {f.name: getattr(init, f.name).copy() for f in dataclasses.fields(InitialState)}
    for name, value in fields.items():
        value[rows] = getattr(walker.initial, name)[0]
    morphs = list(ph.morphologies)
    for r in rows:
        morphs[r] = walker.morph
    placed = dataclasses.replace(
        ph,
        morphologies=morphs,
        initial=InitialState(**fields),
        params=dataclasses.replace(params, w_hidden=w_hidden, w_out=w_out),
    )
    return placed, walkers


def _timed(fn: Any) -> tuple[float, Any]:
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def bench_loop(
    preset: str = "quick",
    nsim: int = 200,
    walkers: int = 8,
    seconds: float = 5.0,
    threads: int = 0,
    repeats: int = 3,
    seed: int = 0,
    overrides: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Ratios of the compiled loop against the NumPy loop and against Batch.rollout, for the
    preset with overrides (the CLI's --set keys) laid over it."""
    base = config_mod.load(
        preset=preset, overrides=config_mod.merge(overrides or {}, {"sim": {"episode_seconds": seconds}})
    )
    python = dataclasses.replace(base.sim, loop="python")
    compiled = dataclasses.replace(base.sim, loop="compiled")
    bp = Blueprint(base)
    gen, placed = _generation(base, nsim, walkers, seed)
    models = [compile_model(m, base.sim) for m in gen.morphologies]

    def run(sim: config_mod.SimConfig, terminate: bool, trace: bool = False) -> Any:
        return engine.rollout_models(
            models,
            gen.initial,
            bp.controller,
            gen.params,
            gen.controller_state,
            sim,
            threads,
            trace,
            terminate,
        )

    run(compiled, True)  # the first call loads (or compiles) the loop: set-up, not stepping
    # the engine floor steps the NumPy loop's own commands (a servo's targets, a torque source's
    # torques), recorded as the loop clips them into ctrl
    ranges = np.stack([m.actuator_ctrlrange for m in models])
    commands: list[np.ndarray] = []
    step = engine.python_act(bp.controller, gen.params, python)

    def recorded(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        command, state = step(obs, state)
        commands.append(np.clip(command, ranges[:, :, 0], ranges[:, :, 1]))
        return command, state

    numpy_loop.rollout_models(
        models, gen.initial, recorded, gen.controller_state, python, threads, False, False
    )
    controls = np.ascontiguousarray(np.stack(commands, axis=1))
    gen_python, gen_compiled, whole_python, whole_compiled, floor = [], [], [], [], []
    same_endings = True
    for _ in range(repeats):  # interleaved, so that all see the same machine load
        t, a = _timed(lambda: run(python, True))
        gen_python.append(t)
        t, b = _timed(lambda: run(compiled, True))
        gen_compiled.append(t)
        same_endings &= bool(np.array_equal(a.status, b.status) and np.array_equal(a.end_time, b.end_time))
        whole_python.append(_timed(lambda: run(python, False))[0])
        whole_compiled.append(_timed(lambda: run(compiled, False))[0])
        floor.append(engine_floor(models, gen.initial, base.sim, controls, threads)[0])
    steps = nsim * base.sim.control_steps * base.sim.substeps
    lived = float(b.end_time.sum() / base.sim.control_dt * base.sim.substeps)
    return {
        "preset": preset,
        "nsim": nsim,
        "overrides": overrides or {},
        "walkers": placed,
        "threads": threads or os.cpu_count(),
        "sim_seconds": seconds,
        "repeats": repeats,
        "generation_speedup": statistics.median(p / c for p, c in zip(gen_python, gen_compiled, strict=True)),
        "generation_python_s": statistics.median(gen_python),
        "generation_compiled_s": statistics.median(gen_compiled),
        "generation_robot_steps": lived,
        "generation_same_endings": same_endings,
        "compiled_vs_engine": statistics.median(f / c for f, c in zip(floor, whole_compiled, strict=True)),
        "python_vs_engine": statistics.median(f / p for f, p in zip(floor, whole_python, strict=True)),
        "engine_robot_steps_per_s": steps / statistics.median(floor),
        "compiled_robot_steps_per_s": steps / statistics.median(whole_compiled),
        "mujoco": mujoco.__version__,
    }
