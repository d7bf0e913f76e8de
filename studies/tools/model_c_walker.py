"""Find the reference walker of model C: CMA-ES over the pattern generator's constants.

Run: python studies/tools/model_c_walker.py [generations] [seed] [walk] (the reference walker:
80 0 1). Prints the best constants found (examples/feedback_walker_c.py holds the ones it found,
fixed) and each generation's best.
"""

from __future__ import annotations

import dataclasses
import sys

import cma
import numpy as np

from bipedevo.config import io
from bipedevo.controllers.base import stance_balance
from bipedevo.controllers.pattern import CONSTANTS, NAMES, PatternParams, PhasePattern
from bipedevo.simulation.morphology import Morphology, compile_model
from bipedevo.simulation.numpy_loop import rollout_models
from bipedevo.simulation.results import InitialState

CONFIG = io.load(overrides={"body": {"model": "C", "actuator": "servo"}, "sim": {"episode_seconds": 10.0}})
LOW = np.array([CONSTANTS[n][0] for n in NAMES])
HIGH = np.array([CONSTANTS[n][1] for n in NAMES])


def episodes(values: np.ndarray, timestep_divisor: int = 1):
    sim = CONFIG.sim
    sim = dataclasses.replace(sim, timestep=sim.timestep / timestep_divisor)
    morph = Morphology.from_config(CONFIG.body, CONFIG.body.dimensions.leg_length * 0.5)
    controller = PhasePattern(morph)
    n = values.shape[0]
    models = [compile_model(morph, sim)] * n
    params = PatternParams(np.hstack([values, np.tile(stance_balance(morph), (n, 1))]))
    init = InitialState.standing(n, len(morph.actuated_joints))
    result = rollout_models(
        models,
        init,
        lambda o, s: controller.act(params, o, s, sim.control_dt),
        controller.init_state(params),
        sim,
        threads=2,
    )
    return result


def fitness(result, walk: float) -> np.ndarray:
    """Staying up the whole episode first, stepping (alternating steps) next, then, weighted by
    walk, going forward without drifting: a fall forward earns little."""
    steps = np.array([len(s) for s in result.step_lengths])
    forward = result.com_end - result.com_start
    drift = np.abs(result.lateral)
    up = result.end_time / CONFIG.sim.episode_seconds
    return up * (1.0 + 0.05 * np.minimum(steps, 20) + walk * forward - drift)


def main() -> None:
    generations = int(sys.argv[1]) if len(sys.argv) > 1 else 60
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    walk = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0  # 0: step in place first
    # rocking in place: at 1.75 Hz a 0.05 rad sway alone lifts each foot in turn; the reset at
    # landing, no feedback yet
    start = {
        "frequency": 1.75,
        "roll_amplitude": 0.05,
        "hip_amplitude": 0.0,
        "hip_offset": 0.0,
        "knee_offset": 0.0,
        "knee_amplitude": 0.0,
        "ankle_offset": 0.0,
        "roll_gain": 0.0,
        "roll_rate_gain": 0.0,
        "pitch_gain": 0.0,
        "pitch_rate_gain": 0.0,
        "ankle_roll_gain": 0.0,
        "reset_phase": np.pi,
        "hip_phase": 0.0,
        "knee_phase": 0.0,
    }
    x0 = np.array([(start[n] - LOW[k]) / (HIGH[k] - LOW[k]) for k, n in enumerate(NAMES)])
    x0 = np.clip(x0, 0.02, 0.98)
    es = cma.CMAEvolutionStrategy(
        x0, 0.08, {"bounds": [0, 1], "popsize": 32, "seed": seed + 1, "verbose": -9}
    )
    best = (-np.inf, None)
    for g in range(generations):
        xs = np.array(es.ask())
        values = LOW + xs * (HIGH - LOW)
        result = episodes(values)
        f = fitness(result, walk)
        es.tell(list(xs), list(-f))
        i = int(np.argmax(f))
        steps = len(result.step_lengths[i])
        if f[i] > best[0]:
            best = (float(f[i]), values[i])
        print(
            f"gen {g:3d} best {f[i]:.3f} forward {result.com_end[i] - result.com_start[i]:+.3f} "
            f"drift {result.lateral[i]:+.3f} steps {steps} t {result.end_time[i]:.2f} {result.reason[i]}",
            flush=True,
        )
    print("best", best[0])
    print({n: round(float(v), 6) for n, v in zip(NAMES, best[1], strict=True)})


if __name__ == "__main__":
    main()
