"""A phase pattern generator for model C: one phase, a lateral sway and stepping locked to it.

The structure of the authors' later pattern generators (Endo et al. 2003) and of the phase
oscillators of Aoi & Tsuchiya: one phase phi per robot advances at the frequency f; each leg
reads it shifted by its own offset (the right leg phi, the left phi + pi), phi_leg. Every joint
target is a servo's (body.actuator = "servo"), in the leg's own angle convention (body.py), so
that one rule serves both legs and the controller is mirror-symmetric:

    hip roll   = A_roll sin(phi_leg) + g_roll (s roll + c roll_rate)       weight shift
    hip pitch  = h0 + A_hip sin(phi_leg + psi_hip) - g_pitch (pitch + c pitch_rate)
    knee       = k0 + A_knee max(0, sin(phi_leg + psi_knee))               the swing leg folds
    ankle pitch= b_knee knee - b_hip hip pitch + a0                        the body over the plate
    ankle roll = -hip roll + g_ankle (s roll)                              ...and flat sideways
    hip yaw    = 0

where b_knee and b_hip make the ankle the one that holds the body's centre of mass over the
ankle when both legs take that hip pitch and knee (stance_balance: the standing robot's statics,
linearised, from its own link lengths and masses), so that every posture the genes can name
stands, and a0 leans the body from there. s = +1 for the left leg and -1 for the right (a roll
to the right is one away from the left leg), roll, pitch and their rates are the upper body's.
A leg swings while sin(phi_leg) > 0: the sway has by then carried the weight onto the other
leg. At a touchdown of a foot after a swing, the phase is reset to that foot's landing phase
(phase resetting, Aoi & Tsuchiya), so that the rhythm follows the body rather than the clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bipedevo.controllers.base import (
    balanced_from_json,
    balanced_values,
    constant_fields,
    constants_to_json,
    require_servo_model_c,
)
from bipedevo.genome import GenomeField
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_names

# the constants, each a gene (low, high, what it is)
CONSTANTS: dict[str, tuple[float, float, str]] = {
    "frequency": (0.5, 2.5, "the gait's frequency, Hz"),
    "roll_amplitude": (0.0, 0.3, "hip roll of the weight shift, rad"),
    "hip_offset": (-0.3, 0.5, "hip pitch's centre, rad (forward positive)"),
    "hip_amplitude": (0.0, 0.6, "hip pitch's swing, rad"),
    "hip_phase": (-math.pi, math.pi, "hip pitch's phase after the sway, rad"),
    "knee_offset": (0.0, 0.8, "the knees' bend, rad"),
    "knee_amplitude": (0.0, 1.0, "the swing knee's fold, rad"),
    "knee_phase": (-math.pi, math.pi, "the fold's phase after the sway, rad"),
    "ankle_offset": (-0.1, 0.1, "ankle pitch beyond the balanced stance, rad (toes up positive)"),
    "roll_gain": (-2.0, 2.0, "hip roll per rad of the upper body's roll"),
    "roll_rate_gain": (0.0, 0.5, "s of roll rate per rad of roll feedback"),
    "pitch_gain": (-2.0, 2.0, "hip pitch per rad of the upper body's pitch"),
    "pitch_rate_gain": (0.0, 0.5, "s of pitch rate per rad of pitch feedback"),
    "ankle_roll_gain": (-2.0, 2.0, "ankle roll per rad of the upper body's roll"),
    "reset_phase": (0.0, 2 * math.pi, "a landing foot's phase after a reset, rad"),
}
NAMES = tuple(CONSTANTS)
# after the constants, each robot's stance balance (stance_balance): b_knee, b_hip
COLUMNS = (*NAMES, "balance_knee", "balance_hip")
_COLUMN = {name: k for k, name in enumerate(COLUMNS)}
MIN_SWING = 0.1  # s: a foot must be off this long for its landing to reset the phase


@dataclass(frozen=True)
class PatternParams:
    values: np.ndarray  # (n, COLUMNS): the constants in NAMES order, then the stance balance

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[:, _COLUMN[name]]

    def take(self, rows: np.ndarray) -> PatternParams:
        return PatternParams(self.values[rows])


class PhasePattern:
    """The pattern generator for a batch of model-C robots (state: phase, each foot's air time)."""

    kind = "pattern"

    def __init__(self, morph: Morphology):
        require_servo_model_c(morph, "the pattern generator")
        self.morph = morph
        self.joints = morph.actuated_joints
        names = observation_names(self.joints, spatial=True)
        self.roll, self.roll_rate = names.index("root_roll"), names.index("root_roll_rate")
        self.pitch, self.pitch_rate = names.index("root_pitch"), names.index("root_pitch_rate")
        self.feet = names.index("ext1_left_foot"), names.index("ext2_right_foot")
        self.column = {j: k for k, j in enumerate(self.joints)}

    def genome_fields(self) -> list[GenomeField]:
        return constant_fields(CONSTANTS)

    def params(self, genes: dict[str, np.ndarray], torque_limit: np.ndarray) -> PatternParams:
        return PatternParams(balanced_values(CONSTANTS, self.morph, genes))

    def init_state(self, params: PatternParams, genes: dict[str, np.ndarray] | None = None) -> np.ndarray:
        """(n, 3): the phase (0: the sway begins toward the left leg), each foot's time in the air."""
        return np.zeros((params.values.shape[0], 3))

    def act(
        self, params: PatternParams, obs: np.ndarray, state: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        p = params
        phase, air = state[:, 0], state[:, 1:3]
        loaded = obs[:, list(self.feet)] > 0.0
        # a foot landing after a swing resets the phase to its landing phase (right foot: the
        # reset phase, left: half a period later)
        landed = loaded & (air >= MIN_SWING)
        reset = np.where(
            landed[:, 1], p["reset_phase"], np.where(landed[:, 0], p["reset_phase"] + math.pi, phase)
        )
        air = np.where(loaded, 0.0, air + dt)
        phase = np.mod(reset + 2 * math.pi * p["frequency"] * dt, 2 * math.pi)
        roll = obs[:, self.roll] + p["roll_rate_gain"] * obs[:, self.roll_rate]
        pitch = obs[:, self.pitch] + p["pitch_rate_gain"] * obs[:, self.pitch_rate]
        targets = np.zeros((obs.shape[0], len(self.joints)))
        for side, offset, s in (("left", math.pi, 1.0), ("right", 0.0, -1.0)):
            leg = phase + offset
            hip_roll = p["roll_amplitude"] * np.sin(leg) + p["roll_gain"] * s * roll
            hip = (
                p["hip_offset"] + p["hip_amplitude"] * np.sin(leg + p["hip_phase"]) - p["pitch_gain"] * pitch
            )
            knee = p["knee_offset"] + p["knee_amplitude"] * np.maximum(0.0, np.sin(leg + p["knee_phase"]))
            values = {
                "hip_roll": hip_roll,
                "hip_pitch": hip,
                "knee": knee,
                "ankle_pitch": p["balance_knee"] * knee - p["balance_hip"] * hip + p["ankle_offset"],
                "ankle_roll": -hip_roll + p["ankle_roll_gain"] * s * obs[:, self.roll],
                "hip_yaw": np.zeros(obs.shape[0]),
            }
            for joint, value in values.items():
                column = self.column.get(f"{side}_{joint}")
                if column is not None:
                    targets[:, column] = value
        return targets, np.stack([phase, air[:, 0], air[:, 1]], axis=1)

    def to_json(self, params: PatternParams, i: int) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "outputs": list(self.joints),
            **constants_to_json(CONSTANTS, params.values[i]),
        }

    def from_json(self, data: dict[str, Any]) -> PatternParams:
        return PatternParams(balanced_from_json(CONSTANTS, self.morph, data))
