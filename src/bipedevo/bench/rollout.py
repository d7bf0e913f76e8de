"""Throughput of the batched rollout against the engine alone, measured in the same run.

The machines we run on are shared and noisy, so a figure is only a ratio
against a baseline taken right beside it: the Python loop (controller called
every control step, read-outs, bookkeeping) against the very same models
stepped through the very same controls by Batch.rollout with no Python in the
loop. The controls are recorded from the Python run, so both do identical
physics (checked: the final states must be bit-identical).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any, Literal

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from bipedevo.config import BodyConfig, Config, ControllerConfig, SimConfig
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.simulation.morphology import Morphology, compile_model
from bipedevo.simulation.numpy_loop import Act, rollout
from bipedevo.simulation.readout import Readout
from bipedevo.simulation.results import InitialState

BenchController = Literal["sinusoid", "network", "oscillator"]


def _workload(
    controller: BenchController, nsim: int, seed: int, sim: SimConfig, body: str = "A"
) -> tuple[list[Morphology], InitialState, Callable[[], tuple[Act, np.ndarray]]]:
    """nsim robots of varied morphology and a fresh-controller factory for each run (the
    sinusoid drives any body's torque joints, the others their own body)."""
    rng = np.random.default_rng(seed)
    if controller == "sinusoid":
        torque = 1.0 if body == "A" else 2.0
        shanks = np.linspace(0.05, 0.23, nsim)
        morphs = [Morphology(body, float(s), torque_limit=torque) for s in shanks]  # type: ignore[arg-type]
        joints = len(morphs[0].actuated_joints)
        phase = rng.uniform(0, 2 * np.pi, (nsim, joints))
        omega = 2 * np.pi * rng.uniform(0.5, 2.0, (nsim, 1))
        dt = sim.control_dt

        def sinusoid() -> tuple[Act, np.ndarray]:
            def act(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
                return 0.3 * np.sin(omega * state + phase), state + dt

            return act, np.zeros((nsim, 1))

        return morphs, InitialState.standing(nsim, joints), sinusoid
    own = BodyConfig(model="A" if controller == "network" else "B")
    cfg = Config(body=own, controller=ControllerConfig(kind=controller), sim=sim)
    bp = Blueprint(cfg)
    ph = bp.decode(bp.layout.random(nsim, rng))

    def real() -> tuple[Act, np.ndarray]:
        def act(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return bp.controller.act(ph.params, obs, state, sim.control_dt)

        return act, ph.controller_state.copy()

    return ph.morphologies, ph.initial, real


def engine_floor(
    models: list[mujoco.MjModel],
    initial: InitialState,
    sim: SimConfig,
    controls: np.ndarray,
    threads: int,
) -> tuple[float, np.ndarray]:
    """Seconds for Batch.rollout to step the placed models through recorded controls (n, steps,
    joints), nothing else in the loop; and the final qpos, to check it stepped the same physics."""
    b = mjbatch.Batch(models[0], len(models), threads)
    b.set_models(list(models))
    Readout(b, models, sim).place(initial)
    per_substep = np.repeat(controls, sim.substeps, axis=1)
    start = time.perf_counter()
    b.rollout(per_substep.shape[1], control=per_substep, record=())
    return time.perf_counter() - start, b.bind("qpos").copy()


def bench(
    controller: BenchController = "sinusoid",
    nsim: int = 200,
    sim_seconds: float = 2.0,
    threads: int = 0,
    repeats: int = 3,
    seed: int = 0,
    sim: SimConfig | None = None,
    body: str = "A",
) -> dict[str, Any]:
    """robot-steps per second with Python in the loop, without, and their ratio (body: the
    sinusoid's model, A, B or C)."""
    sim = replace(sim or SimConfig(), episode_seconds=sim_seconds)
    morphs, initial, make = _workload(controller, nsim, seed, sim, body)
    models = [compile_model(m, sim) for m in morphs]  # compiling is set-up, not stepping
    physics_steps = nsim * sim.control_steps * sim.substeps
    limit = np.array([m.torque_limit for m in morphs])[:, None]
    py_times, raw_times, identical = [], [], True
    for _ in range(repeats):  # interleaved, so that both see the same machine load
        inner, state = make()
        controls: list[np.ndarray] = []

        def act(
            obs: np.ndarray,
            st: np.ndarray,
            inner: Act = inner,
            controls: list[np.ndarray] = controls,
        ) -> tuple[np.ndarray, np.ndarray]:
            torque, st = inner(obs, st)
            controls.append(np.clip(torque, -limit, limit))  # what the rollout applies
            return torque, st

        start = time.perf_counter()
        result = rollout(morphs, initial, act, state, sim, threads=threads, terminate=False)
        py_times.append(time.perf_counter() - start)
        raw_seconds, raw_qpos = engine_floor(models, initial, sim, np.stack(controls, axis=1), threads)
        raw_times.append(raw_seconds)
        assert result.final_qpos is not None
        identical &= bool(np.array_equal(raw_qpos, result.final_qpos, equal_nan=True))
    ratios = [r / p for r, p in zip(raw_times, py_times, strict=True)]
    py, raw = statistics.median(py_times), statistics.median(raw_times)
    return {
        "controller": controller,
        "body": morphs[0].model,
        "nsim": nsim,
        "threads": threads or os.cpu_count(),
        "sim_seconds": sim_seconds,
        "timestep": sim.timestep,
        "control_dt": sim.control_dt,
        "repeats": repeats,
        "robot_steps_per_s": physics_steps / py,
        "raw_robot_steps_per_s": physics_steps / raw,
        "ratio": statistics.median(ratios),
        "ratios": ratios,
        "identical_physics": identical,
        "mujoco": mujoco.__version__,
    }
