"""What the hard floor costs: the same random robots on MuJoCo's soft floor and on the presets'
hard one, interleaved, as a ratio measured in one process.

    python benchmarks/floor_cost.py [--preset quick] [--nsim 200] [--seconds 5] [--repeats 3]

Termination is off, so every robot runs the whole episode on both floors and the two
measure the same number of physics steps; the ratio is hard / soft wall time (above 1:
the hard floor is slower). The compiled loop runs both, on every core.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time

import numpy as np

from bipedevo import config as config_mod
from bipedevo import engine
from bipedevo.evaluation.phenotype import Blueprint

FLOORS = {"soft": {"contact_timeconst": 0.02, "touch_margin": 0.0}, "hard": {}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--preset", default="quick")
    parser.add_argument("--nsim", type=int, default=200)
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    base = config_mod.load(preset=args.preset)
    sims = {
        name: dataclasses.replace(base.sim, episode_seconds=args.seconds, terminate=False, **keys)
        for name, keys in FLOORS.items()
    }
    bp = Blueprint(base)
    ph = bp.decode(bp.layout.random(args.nsim, np.random.default_rng(0)))
    times: dict[str, list[float]] = {name: [] for name in FLOORS}
    for _ in range(args.repeats + 1):  # the first round compiles and warms up, and is dropped
        for name, sim in sims.items():
            t0 = time.perf_counter()
            args_ = (ph.morphologies, ph.initial, bp.controller, ph.params, ph.controller_state, sim)
            engine.rollout(*args_, threads=0, trace=False, terminate=False)
            times[name].append(time.perf_counter() - t0)
    med = {name: statistics.median(t[1:]) for name, t in times.items()}
    steps = args.nsim * round(args.seconds / base.sim.timestep)
    print(
        json.dumps(
            {
                "preset": args.preset,
                "robots": args.nsim,
                "seconds": args.seconds,
                "soft_s": med["soft"],
                "hard_s": med["hard"],
                "hard_over_soft": med["hard"] / med["soft"],
                "physics_steps_per_s": {name: steps / t for name, t in med.items()},
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
