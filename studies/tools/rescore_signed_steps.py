"""A run's final front re-scored with signed step lengths: what eq. 6 rewards.

    python studies/tools/rescore_signed_steps.py RUN_DIR

bipedevo measures a step's length as the distance between the feet at touchdown,
|x_landing - x_other| (simulation/steps.py). A robot that stays in a split stance,
one foot always ahead, and lifts each foot in turn then takes "regular steps" of
its stance width without moving. This re-simulates the final front (the NumPy
loop, which gives the recorded distances) and scores eq. 6 again with signed
lengths (`sim.step_length = "signed"`) (a foot landing behind the other is a negative step): which robot would
be preferred, and how many of the preferred robot's steps land ahead. Indicative
only: it re-ranks the front this run evolved, it does not evolve another.
studies/LOG.md, "The oscillator at the paper's budget on the hard floor".
"""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

from bipedevo import config as config_mod
from bipedevo.evaluation.evaluators import simulate
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.simulation import objectives


def main() -> None:
    run_dir = Path(sys.argv[1])
    cfg = config_mod.loads((run_dir / "config.toml").read_text())
    cfg = dataclasses.replace(cfg, sim=dataclasses.replace(cfg.sim, loop="python"))
    signed_cfg = dataclasses.replace(cfg, sim=dataclasses.replace(cfg.sim, step_length="signed"))
    front = json.loads((run_dir / "summary.json").read_text())["front"]
    bits = Blueprint(cfg).chromosomes(front)
    base = simulate(cfg, bits, threads=0)
    off = max(abs(float(base.distance[i]) - row["distance"]) for i, row in enumerate(front))
    res = simulate(signed_cfg, bits, threads=0)
    print(f"final front: {len(front)} robots (re-simulated distances within {off:.1e} m of the records)")
    for name, lengths in (("absolute", base.step_lengths), ("signed", res.step_lengths)):
        i = int(np.argmax(objectives.f_movability(lengths)))
        ahead = int((res.step_lengths[i] > 0).sum())
        print(
            f"  eq. 6 with {name} steps prefers robot {i}: f_movability "
            f"{objectives.f_movability(lengths)[i]:.3f}, {base.distance[i]:.3f} m, "
            f"{len(base.step_lengths[i])} steps, {ahead} of them landing ahead of the other foot"
        )
    walking = sum(len(s) >= 4 and d >= 1.0 for s, d in zip(base.step_lengths, base.distance, strict=True))
    print(f"  front robots that step and go >= 1 m: {walking}; farthest {float(base.distance.max()):.3f} m")


if __name__ == "__main__":
    main()
