"""A reference walker for model C: the 3-D body is walkable, whatever the GA does with it.

Not a preset: the phase pattern generator (bipedevo.controllers.pattern, the structure of
Endo et al.'s later pattern generators and Aoi & Tsuchiya's phase oscillators) with constants
found once by CMA-ES (studies/tools/model_c_walker.py, seed 0, 80 generations of 32) on the
default model C with servo joints, then fixed. The tests use it to prove that the default model
C can walk, so that a change that makes the body unwalkable fails CI (issue 63). When the ankle
rule became the stance balance (docs/controllers.md) its one changed constant, the ankle lean,
was refitted by a scan: 0.01-0.04 rad walk, every copy with its constants perturbed by 0.002
walking too; 0.03 is the middle. (CMA-ES run anew under the stance balance finds a faster 2.3 Hz
gait, 3.1 m in 10 s, that half of such perturbed copies do not keep: not a reference.)

The gait rocks the body from side to side at 2 Hz (a 0.10 rad hip roll), folds the swing knee by
0.2 rad and leans the body 0.03 rad forward of its balanced stance: short shuffling steps of
about 4 cm, two a period, 0.14 m/s, the upper body held by roll feedback on the hips and ankles.

Run it: python examples/feedback_walker_c.py
"""

from __future__ import annotations

import dataclasses

from bipedevo.config import SimConfig, io
from bipedevo.controllers.pattern import PhasePattern
from bipedevo.simulation.morphology import Morphology, compile_model
from bipedevo.simulation.numpy_loop import rollout_models
from bipedevo.simulation.results import InitialState, RolloutResult

CONSTANTS = {
    "frequency": 1.9991,
    "roll_amplitude": 0.1034,
    "hip_offset": -0.1123,
    "hip_amplitude": 0.0002,
    "hip_phase": -1.1131,
    "knee_offset": 0.0007,
    "knee_amplitude": 0.2004,
    "knee_phase": -0.3773,
    "ankle_offset": 0.03,
    "roll_gain": -0.5418,
    "roll_rate_gain": 0.0085,
    "pitch_gain": -0.0096,
    "pitch_rate_gain": 0.1178,
    "ankle_roll_gain": -0.8016,
    "reset_phase": 5.7569,
}
# the default model C with servo joints, walked for 10 s
CONFIG = io.load(overrides={"body": {"model": "C", "actuator": "servo"}, "sim": {"episode_seconds": 10.0}})


def walk(timestep_divisor: int = 1, trace: bool = False) -> RolloutResult:
    """One 10 s episode of the reference walker on the default model C (the middle of every
    body gene's range), at the config's timestep divided by timestep_divisor."""
    sim = dataclasses.replace(CONFIG.sim, timestep=CONFIG.sim.timestep / timestep_divisor)
    morph = Morphology.from_config(CONFIG.body, CONFIG.body.dimensions.leg_length * 0.5)
    return episode(morph, CONSTANTS, sim, trace)


def episode(
    morph: Morphology, constants: dict[str, float], sim: SimConfig, trace: bool = False
) -> RolloutResult:
    """One episode of the pattern generator with these constants on this body, from standing."""
    controller = PhasePattern(morph)
    params = controller.from_json(constants)  # the constants and this body's stance balance
    return rollout_models(
        [compile_model(morph, sim)],
        InitialState.standing(1, len(morph.actuated_joints)),
        lambda obs, state: controller.act(params, obs, state, sim.control_dt),
        controller.init_state(params),
        sim,
        threads=1,
        trace=trace,
    )


def main() -> None:
    for divisor in (1, 2):
        r = walk(divisor)
        steps = r.step_lengths[0]
        print(
            f"timestep / {divisor}: {r.reason[0]} after {r.end_time[0]:.2f} s, {len(steps)} steps, "
            f"{r.com_end[0] - r.com_start[0]:+.3f} m forward, {r.lateral[0]:+.3f} m sideways"
        )


if __name__ == "__main__":
    main()
