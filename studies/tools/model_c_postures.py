"""How many random postures of model C stand still for 5 s, under each ankle rule: the pattern
generator with every rhythm amplitude and feedback gain at 0, its offsets and the body genes
drawn in their ranges (studies/LOG.md, "Model C: the stance balance").

  the stance balance: ankle = b_knee knee - b_hip hip + a0, a0 within +-0.1 rad (today's rule)
  level plates:       ankle = knee - hip + a0, a0 within +-0.3 rad (the first rule)

Run: python studies/tools/model_c_postures.py [robots]
"""

from __future__ import annotations

import sys

import numpy as np

from bipedevo.config import io
from bipedevo.controllers.pattern import CONSTANTS, PhasePattern
from bipedevo.simulation.morphology import Morphology, compile_model
from bipedevo.simulation.numpy_loop import rollout_models
from bipedevo.simulation.results import InitialState
from bipedevo.simulation.status import Status

CONFIG = io.load(preset="quick-3d")
STILL = ("roll_amplitude", "hip_amplitude", "knee_amplitude", "roll_gain", "pitch_gain", "ankle_roll_gain")


def standing(n: int, level: bool, rng: np.random.Generator) -> float:
    body = CONFIG.body
    d = body.dimensions
    shank = d.leg_length * rng.uniform(*d.shank, n)
    hips = rng.uniform(*d.hip_width, n)
    feet = rng.uniform(*d.foot_length, n)
    morphs = [Morphology.from_config(body, s, w, f) for s, w, f in zip(shank, hips, feet, strict=True)]
    genes = {name: rng.uniform(lo, hi, n) for name, (lo, hi, _) in CONSTANTS.items()}
    genes |= {name: np.zeros(n) for name in STILL} | {"shank_length": shank, "hip_width": hips}
    if level:
        genes["ankle_offset"] = rng.uniform(-0.3, 0.3, n)
    controller = PhasePattern(morphs[0])
    params = controller.params(genes, np.full(n, body.torque_limit))
    if level:
        params.values[:, -2:] = 1.0
    sim = CONFIG.sim
    result = rollout_models(
        [compile_model(m, sim) for m in morphs],
        InitialState.standing(n, len(morphs[0].actuated_joints)),
        lambda obs, state: controller.act(params, obs, state, sim.control_dt),
        controller.init_state(params),
        sim,
        threads=2,
    )
    return float(np.mean(np.asarray(result.status) == int(Status.TIME_LIMIT)))


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    for label, level in (("the stance balance", False), ("level plates", True)):
        share = standing(n, level, np.random.default_rng(1))
        print(f"{label}: {share:.0%} of {n} random postures stand 5 s")


if __name__ == "__main__":
    main()
