"""The compiled loop's self-check: once per process, before its first use.

It simulates a probe (two model-A robots whose network outputs exactly zero
torque, from a moving start) with both loops and requires every read-out to be
bit-identical: zero torque takes the kernels' rounding out of the comparison,
so what is checked is the native layer (mj_step by address, the views of
MjData's memory, the sensors, the warning counters) and the loop's bookkeeping.
"""

from __future__ import annotations

import functools

import numpy as np

from bipedevo.config import Config, ControllerConfig, SimConfig
from bipedevo.controllers.network import MirroredNetwork
from bipedevo.simulation.morphology import Morphology, compile_model
from bipedevo.simulation.results import InitialState


@functools.cache
def problem() -> str | None:
    """None when the compiled loop reproduces the NumPy loop on the probe; else what differed."""
    try:
        return _compare()
    except Exception as exc:  # any failure to build or run the loop makes it unavailable
        return f"its self-check failed ({type(exc).__name__}: {exc})"


def _compare() -> str | None:
    from bipedevo.engine import kernels, loop
    from bipedevo.simulation import numpy_loop

    sim = SimConfig(episode_seconds=0.3)
    morph = Morphology.from_config(Config().body, 0.14)
    controller = MirroredNetwork(ControllerConfig().network, morph)
    n = 2
    genes = {f.name: np.zeros((n, *f.shape)) for f in controller.genome_fields()}
    params = controller.params(genes, np.full(n, morph.torque_limit))
    initial = InitialState(
        np.array([0.1, -0.05]),
        np.array([[0.3, 0.2, 0.1], [0.1, -0.3, 0.4]]),
        np.array([0.3, -0.2]),
        np.array([1.0, -0.5]),
        np.array([[1.0, -1.0, 0.5], [0.0, 2.0, -1.0]]),
    )
    state = controller.init_state(params)
    models = [compile_model(morph, sim) for _ in range(n)]
    dt = sim.control_dt
    reference = numpy_loop.rollout_models(
        models, initial, lambda o, s: controller.act(params, o, s, dt), state, sim, 1, True
    )
    compiled = loop.rollout_models(models, initial, kernels.pack(controller, params), state, sim, 2, True)
    for name in ("status", "end_time", "com_end", "abs_work", "joint_torque_integral", "final_qpos"):
        if not np.array_equal(getattr(reference, name), getattr(compiled, name)):
            return f"its self-check found {name} differing from the NumPy loop's"
    assert reference.trace is not None and compiled.trace is not None
    if not np.array_equal(reference.trace.qpos, compiled.trace.qpos):
        return "its self-check found the trajectory differing from the NumPy loop's"
    return None
