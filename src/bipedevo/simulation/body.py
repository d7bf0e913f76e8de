"""One robot's body as data: the morphology every builder (planar.py, spatial.py) turns into a model.

Conventions (docs/bodies.md): x is forward, y to the left, z up. A pitch angle is positive when a
link turns from +z toward +x (a thigh swings forward); a knee is positive when the shank folds
back, range [0, pi/2]. Model C's roll and yaw joints turn the same way on both sides when the
legs are exchanged (roll positive: the leg moves away from the body; yaw positive: the toes turn
out), so that exchanging the legs maps every joint angle onto the other leg's with a sign of +1.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from bipedevo.config import BodyConfig

# model C's constants the paper does not give (docs/paper.md, "Model C")
FOOT_WIDTH = 0.06  # m: a foot plate's width (OP3's sole is 0.078 m at a 0.22 m leg)
ANKLE_HEIGHT = 0.025  # m: the ankle's axes above the sole (OP3: 0.0265 m)
SOLE_THICKNESS = 0.008  # m: the plate's thickness
TILT_LIMIT = math.pi / 4  # rad: model C has fallen once its upper body leans further from upright
_C_LEG = ("ankle_roll", "ankle_pitch", "knee", "hip_pitch", "hip_roll", "hip_yaw")


class MorphologyError(ValueError):
    """A body that cannot be built: a link of zero length, a shank longer than the leg."""


@dataclass(frozen=True)
class Servo:
    """A position servo at every joint (docs/bodies.md, "Servo joints"): the torque it gives is
    kp (target - angle), clipped to the stall torque, less the back-EMF's stall / no-load-speed
    per rad/s, so that at full command its torque falls along the line to zero at the no-load
    speed."""

    stall_torque: float  # N·m
    no_load_speed: float  # rad/s
    kp: float  # N·m/rad
    armature: float  # kg·m²
    backlash: float = 0.0  # rad: the dead band of the gear train, centred on the servo's angle

    @property
    def back_emf(self) -> float:
        """The damping the motor's back-EMF puts on its joint, N·m·s/rad."""
        return self.stall_torque / self.no_load_speed


@dataclass(frozen=True)
class Morphology:
    """One robot's body. Lengths in metres, masses in kilograms, torque in N·m."""

    model: Literal["A", "B", "C"]
    shank_length: float
    leg_length: float = 0.28
    link_density: float = 0.314
    upper_body_length: float = 0.3
    upper_body_mass: float = 1.0
    torque_limit: float = 1.0
    servo: Servo | None = None  # None: a torque source at every joint (the paper's)
    # model C only
    hip_width: float = 0.08
    foot_length: float = 0.12
    servo_mass: float = 0.045
    lock_hip_yaw: bool = False

    @property
    def thigh_length(self) -> float:
        return self.leg_length - self.shank_length

    @property
    def spatial(self) -> bool:
        """A 3-D body on a free base (model C); the others move in the sagittal plane."""
        return self.model == "C"

    @property
    def actuated_joints(self) -> tuple[str, ...]:
        """Joint order of observations and torques: along the chain, left foot to right foot."""
        if self.model == "A":
            return ("left_knee", "hip", "right_knee")
        if self.model == "B":
            return ("left_knee", "left_hip", "right_hip", "right_knee")
        leg = _C_LEG[:-1] if self.lock_hip_yaw else _C_LEG
        return (*(f"left_{j}" for j in leg), *(f"right_{j}" for j in reversed(leg)))

    @property
    def joint_mirror_sign(self) -> np.ndarray:
        """Sign of each joint angle when the legs are exchanged (the order reverses)."""
        if self.model == "A":  # model A's hip is relative: exchanging the legs negates it
            return np.array([1.0, -1.0, 1.0])
        return np.ones(len(self.actuated_joints))

    @property
    def foot_mass(self) -> float:
        """Model C's foot plate, at the paper's link density along its length."""
        return self.link_density * self.foot_length

    @property
    def total_mass(self) -> float:
        legs = 2 * self.leg_length * self.link_density
        if self.model == "A":
            return legs
        if self.model == "B":
            return legs + self.upper_body_mass
        servos = len(self.actuated_joints) * self.servo_mass
        pelvis = self.link_density * self.hip_width
        return legs + self.upper_body_mass + servos + pelvis + 2 * self.foot_mass

    def validate(self) -> None:
        if self.model not in ("A", "B", "C"):
            raise MorphologyError(f"model must be 'A', 'B' or 'C', got {self.model!r}")
        for name in ("leg_length", "link_density", "torque_limit"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise MorphologyError(f"{name} must be positive and finite, got {value!r}")
        if not (0.0 < self.shank_length < self.leg_length):
            raise MorphologyError(
                f"shank_length {self.shank_length!r} m must lie strictly between 0 and the leg "
                f"length {self.leg_length} m (the thigh is the rest of the leg)"
            )
        if self.model != "A" and not (self.upper_body_length > 0 and self.upper_body_mass > 0):
            raise MorphologyError(
                f"model {self.model} needs a positive upper_body_length and upper_body_mass"
            )
        if self.model == "C":
            for name in ("hip_width", "foot_length", "servo_mass"):
                value = getattr(self, name)
                if not (math.isfinite(value) and value > 0):
                    raise MorphologyError(f"{name} must be positive and finite, got {value!r}")
        if self.servo is not None:
            s = self.servo
            if not (s.no_load_speed > 0 and s.kp > 0 and s.armature >= 0 and s.backlash >= 0):
                raise MorphologyError(f"servo {s!r}: speed and gain must be positive, the rest not negative")

    @classmethod
    def from_config(
        cls,
        body: BodyConfig,
        shank_length: float,
        hip_width: float | None = None,
        foot_length: float | None = None,
    ) -> Morphology:
        """The body of a config with its evolved genes (model C's lateral genes default to the
        middle of their ranges)."""
        d = body.dimensions
        servo = None
        if body.actuator == "servo":
            s = body.servo
            servo = Servo(body.max_torque, s.no_load_speed, s.kp, s.armature, s.backlash)
        return cls(
            model=body.model,
            shank_length=float(shank_length),
            leg_length=d.leg_length,
            link_density=d.link_density,
            upper_body_length=d.upper_body_length,
            upper_body_mass=d.upper_body_mass,
            torque_limit=body.max_torque,
            servo=servo,
            hip_width=float(sum(d.hip_width) / 2 if hip_width is None else hip_width),
            foot_length=float(sum(d.foot_length) / 2 if foot_length is None else foot_length),
            servo_mass=d.servo_mass,
            lock_hip_yaw=body.lock_hip_yaw,
        )


_SPATIAL_KEYS = ("hip_width", "foot_length", "servo_mass", "lock_hip_yaw")


def body_table(morph: Morphology) -> dict[str, Any]:
    """The body as a plain table (an export's "body"): the planar bodies' seven numbers, model
    C's lateral ones beside them, and the servo's where the joints are servos."""
    table = {f.name: getattr(morph, f.name) for f in dataclasses.fields(morph)}
    if not morph.spatial:
        for key in _SPATIAL_KEYS:
            table.pop(key)
    table.pop("servo")
    if morph.servo is not None:
        table["servo"] = dataclasses.asdict(morph.servo)
    return table


def from_table(table: dict[str, Any]) -> Morphology:
    """body_table()'s inverse."""
    values = dict(table)
    servo = values.pop("servo", None)
    return Morphology(**values, servo=None if servo is None else Servo(**servo))
