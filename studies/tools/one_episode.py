"""One robot, one episode: how many of a run's individuals each consumer gives another ending.

Run: python studies/tools/one_episode.py RUN_DIR [N] [GYM_N]. Draws N individuals rows of the
run (a fixed seed), re-simulates their nominal episodes on the compiled loop (what `bipedevo
replay` and the robustness suite run), on the NumPy loop (`sim.loop = "python"`, what the
EpisodeStepper steps), and GYM_N of them through the Gymnasium environment driven by the evolved
policy, and counts the rows whose status, step count or episode time differs from what the run
stored.
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np

from bipedevo import engine
from bipedevo.evaluation.evaluators import simulate
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.interop.robot import load_robot
from bipedevo.simulation import numpy_loop
from bipedevo.simulation.morphology import compile_model
from bipedevo.simulation.status import Status
from bipedevo.store import RunStore


def main() -> None:
    run_dir = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 400
    gym_n = int(sys.argv[3]) if len(sys.argv) > 3 else 40
    store = RunStore(run_dir, readonly=True)
    config = store.load_config()
    rows = store.query("SELECT * FROM individuals ORDER BY phase, generation, idx")
    store.close()
    pick = np.random.default_rng(0).choice(len(rows), size=min(n, len(rows)), replace=False)
    chosen = [rows[int(i)] for i in sorted(pick)]
    bits = Blueprint(config).chromosomes(chosen)
    stored = [(r["status"], r["n_steps"], round(float(r["sim_time"]), 9)) for r in chosen]

    def differ(result) -> int:
        got = [
            (
                Status(int(result.status[i])).label,
                len(result.step_lengths[i]),
                round(float(result.end_time[i]), 9),
            )
            for i in range(len(chosen))
        ]
        return sum(a != b for a, b in zip(stored, got, strict=True))

    replayed = simulate(config, bits, threads=2)
    print(f"compiled loop (replay, robustness): {differ(replayed)} of {len(chosen)} differ")
    bp = Blueprint(config)
    ph = bp.decode(bits)
    models = [compile_model(m, config.sim) for m in ph.morphologies]
    act = engine.python_act(bp.controller, ph.params, config.sim)
    stepped = numpy_loop.rollout_models(models, ph.initial, act, ph.controller_state, config.sim, 2)
    print(f"NumPy loop, the run's arithmetic (EpisodeStepper): {differ(stepped)} of {len(chosen)} differ")
    numpy_cfg = dataclasses.replace(config, sim=dataclasses.replace(config.sim, loop="python"))
    print(
        f"NumPy loop, NumPy's arithmetic (sim.loop = python): {differ(simulate(numpy_cfg, bits, 2))} differ"
    )
    from bipedevo.interop.gym_env import BipedEnv

    mismatched = 0
    for r in chosen[:gym_n]:
        robot = load_robot(run_dir, f"{r['phase']}:{r['generation']}:{r['idx']}")
        env = BipedEnv(robot=robot)
        policy = env.evolved_policy()
        obs, info = env.reset(seed=0)
        while True:
            obs, _, terminated, truncated, info = env.step(policy(obs, info))
            if terminated or truncated:
                break
        end = info["episode_result"]
        ending = end["status"], end["n_steps"], round(end["sim_time"], 9)
        mismatched += ending != (r["status"], r["n_steps"], round(float(r["sim_time"]), 9))
    print(f"Gymnasium env, the evolved policy: {mismatched} of {min(gym_n, len(chosen))} differ")


if __name__ == "__main__":
    main()
