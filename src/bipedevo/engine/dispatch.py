"""Which loop runs an episode: the compiled one where it can, the NumPy one otherwise.

The NumPy loop (simulation/numpy_loop.py) is the reference and always available. The compiled
loop runs when the config asks for it (`sim.loop = "compiled"`), the
controller has a kernel, and the loop passed its self-check in this process
(verify.py); otherwise a one-line warning says why and the NumPy loop runs,
with the same results to the kernels' rounding (docs/engine.md).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from bipedevo.config import SimConfig
from bipedevo.simulation import numpy_loop
from bipedevo.simulation.disturbance import NO_DISTURBANCE, Disturbance
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.results import InitialState, RolloutResult

_warned: set[str] = set()


def compiled_loop_problem(controller: Any) -> str | None:
    """Why the compiled loop cannot run this controller here, or None when it can."""
    try:
        from bipedevo.engine import kernels, verify
    except Exception as exc:  # numba missing or broken: the NumPy loop still works
        return f"the compiled loop could not be loaded ({type(exc).__name__}: {exc})"
    return verify.problem() or kernels.unsupported_reason(controller)


def rollout(
    morphologies: Sequence[Morphology],
    initial: InitialState,
    controller: Any,
    params: Any,
    controller_state: np.ndarray,
    sim: SimConfig,
    threads: int = 0,
    trace: bool = False,
    terminate: bool = True,
    disturbance: Disturbance = NO_DISTURBANCE,
) -> RolloutResult:
    """Simulate every robot under its controller parameters, on the loop sim.loop asks for."""
    models = numpy_loop.compile_batch(morphologies, sim)
    return rollout_models(
        models, initial, controller, params, controller_state, sim, threads, trace, terminate, disturbance
    )


def rollout_models(
    models: Sequence[mujoco.MjModel],
    initial: InitialState,
    controller: Any,
    params: Any,
    controller_state: np.ndarray,
    sim: SimConfig,
    threads: int = 0,
    trace: bool = False,
    terminate: bool = True,
    disturbance: Disturbance = NO_DISTURBANCE,
) -> RolloutResult:
    """rollout() on compiled models (one per robot, all of one layout); disturbance: sensor
    noise, a delay or a push, the same for every robot."""
    if sim.loop == "compiled":
        problem = compiled_loop_problem(controller)
        if problem is None:
            from bipedevo.engine import kernels, loop

            kernel = kernels.pack(controller, params)
            return loop.rollout_models(
                models, initial, kernel, controller_state, sim, threads, trace, terminate, disturbance
            )
        if problem not in _warned:
            _warned.add(problem)
            warnings.warn(f"sim.loop = 'compiled': {problem}; the NumPy loop runs instead", stacklevel=2)
    return numpy_loop.rollout_models(
        models, initial, python_act(controller, params, sim), controller_state, sim, threads, trace,
        terminate, disturbance,
    )  # fmt: skip


def python_act(controller: Any, params: Any, sim: SimConfig) -> numpy_loop.Act:
    """The controller as a step of the NumPy loop, with the arithmetic of the loop sim names:
    for `sim.loop = "compiled"` its kernel's (kernels.batch_act), so that a robot stepped in
    Python (the Gymnasium environment, the viewer, a compiled run's robot on a machine without
    the compiled loop) lives the episode its run gave it, bit for bit; for "python" (the loop
    of the runs made before the compiled one) NumPy's, as those runs computed it."""
    kernels: Any = None
    if sim.loop == "compiled":
        try:
            from bipedevo.engine import kernels
        except Exception:  # numba missing or broken: the NumPy controller still works
            kernels = None
    if kernels is not None and kernels.unsupported_reason(controller) is None:
        act: numpy_loop.Act = kernels.batch_act(controller, params, sim.control_dt)
        return act
    dt = sim.control_dt

    def numpy_act(obs: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return controller.act(params, obs, state, dt)

    return numpy_act
