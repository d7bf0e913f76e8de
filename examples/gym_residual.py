"""Take an evolved robot further with Gymnasium: a residual policy on top of its evolved controller.

The environment is the evolved robot's body and start under the paper's episode
rules (bipedevo.gym). The evolved controller alone is the baseline; a residual
policy adds a small linear correction a = evolved(obs) + W obs, and plain random
search (no RL package) looks for a W that earns a higher return.

Run it on an export folder:  python examples/gym_residual.py robot/ [iterations]
"""

from __future__ import annotations

import sys
from typing import Any

import gymnasium
import numpy as np

import bipedevo.gym  # noqa: F401  (registers bipedevo/Biped-v0)


def episode(env: Any, residual: np.ndarray | None) -> dict[str, float]:
    """One episode under the evolved controller (+ the residual W obs when given)."""
    robot, limit = env.unwrapped.robot, env.unwrapped.torque_limit
    state = robot.controller_state
    obs, info = env.reset(seed=0)
    total = 0.0
    while True:
        torque, state = robot.act(info["controller_observation"][None, :], state)
        action = torque[0] / limit
        if residual is not None:
            action = np.clip(action + residual @ obs, -1.0, 1.0)
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        if terminated or truncated:
            return {"return": total, **info["episode_result"]}


def main(folder: str, iterations: int = 10, seed: int = 0) -> dict[str, dict[str, float]]:
    env = gymnasium.make("bipedevo/Biped-v0", robot=folder)
    rng = np.random.default_rng(seed)
    shape = (env.action_space.shape[0], env.observation_space.shape[0])
    baseline = episode(env, None)
    best_w, best = np.zeros(shape), baseline
    for _ in range(iterations):
        candidate = best_w + rng.normal(0.0, 0.01, shape)
        result = episode(env, candidate)
        if result["return"] > best["return"]:
            best_w, best = candidate, result
    for name, r in (("evolved controller", baseline), ("with the residual", best)):
        walked = f"{r['distance']:.3f} m, {r['n_steps']} steps, {r['status']}"
        print(f"{name:>20}: return {r['return']:9.2f}, {walked}")
    return {"evolved": baseline, "residual": best}


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 10)
