"""Use the library directly: simulate a few bodies of your own with a controller of your own.

    python examples/custom_body.py

A controller is any function act(observation, state) -> (torque, state) over a
batch; here a sinusoidal hip swing with stiff knees, on three link splits.
"""

from __future__ import annotations

import numpy as np

from bipedevo import InitialState, Morphology, rollout
from bipedevo.config import SimConfig
from bipedevo.simulation.objectives import evaluate


def main() -> dict[str, list[float]]:
    sim = SimConfig(episode_seconds=2.0)
    bodies = [Morphology("A", shank) for shank in (0.10, 0.14, 0.18)]
    n = len(bodies)

    def act(obs: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        hip = 0.08 * np.sin(2 * np.pi * 1.5 * t[:, 0])
        knees = -0.05 * np.ones(n)  # press the knees against their straight stop
        return np.stack([knees, hip, knees], axis=1), t + sim.control_dt

    result = rollout(bodies, InitialState.standing(n, 3), act, np.zeros((n, 1)), sim)
    values = evaluate(result)
    for i, body in enumerate(bodies):
        print(
            f"shank {body.shank_length:.2f} m: {result.row(i)['status']:<10} "
            f"after {result.end_time[i]:.2f} s, "
            f"distance {values['distance'][i]:.3f} m, f_efficiency {values['efficiency'][i]:.2f}"
        )
    return {k: v.tolist() for k, v in values.items()}


if __name__ == "__main__":
    main()
