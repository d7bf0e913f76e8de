"""Model C, the 3-D biped toward PINO (docs/bodies.md), as an MjSpec model.

A free-floating upper body (model B's 0.3 m, 1 kg) with a pelvis of the evolved hip width, and
two legs of six hinges each, chained hip yaw -> hip roll -> hip pitch -> knee -> ankle pitch ->
ankle roll, the three hip axes meeting at the hip and the two ankle axes at the ankle; the leg
from hip pitch to ankle pitch is the paper's 0.28 m. Below each ankle a box foot plate of the
evolved length. A servo's mass sits at every joint. One leg builder serves both legs: the left
leg lies at +y, and its roll and yaw axes are the right leg's mirrored, so that the same angle
on either leg is the mirror image of the other (body.py).
"""

from __future__ import annotations

import math

import mujoco

from bipedevo.config import SimConfig
from bipedevo.simulation import parts
from bipedevo.simulation.body import ANKLE_HEIGHT, FOOT_WIDTH, SOLE_THICKNESS, Morphology

_J = mujoco.mjtJoint
_G = mujoco.mjtGeom
RANGES = {
    "hip_yaw": (-math.pi / 4, math.pi / 4),
    "hip_roll": (-math.pi / 6, math.pi / 3),
    "hip_pitch": (-math.pi / 2, math.pi / 2),
    "knee": (0.0, math.pi / 2),
    "ankle_pitch": (-math.pi / 3, math.pi / 3),
    "ankle_roll": (-math.pi / 4, math.pi / 4),
}
SERVO_RADIUS = 0.012  # m: the drawn size of a servo's mass (it touches nothing)


def joint_ranges(morph: Morphology) -> dict[str, tuple[float, float]]:
    return {j: RANGES[j.split("_", 1)[1]] for j in morph.actuated_joints}


def stand_height(morph: Morphology) -> float:
    """The hip's height with straight legs and both plates flat on the floor."""
    return morph.leg_length + ANKLE_HEIGHT


def _leg(root: mujoco.MjsBody, side: str, morph: Morphology, sim: SimConfig) -> None:
    s = 1.0 if side == "left" else -1.0  # the left leg at +y
    ranges = RANGES

    def servo_body(
        parent: mujoco.MjsBody, joint: str, axis: tuple[float, float, float], pos: list[float]
    ) -> mujoco.MjsBody:
        body = parent.add_body(name=f"{side}_{joint}", pos=pos)
        if not (joint == "hip_yaw" and morph.lock_hip_yaw):
            parts.hinge(body, f"{side}_{joint}", *ranges[joint], sim, axis, morph)
        parts.add_mass(body, f"{side}_{joint}_servo", morph.servo_mass, SERVO_RADIUS)
        return body

    yaw = servo_body(root, "hip_yaw", (0.0, 0.0, s), [0.0, s * morph.hip_width / 2, 0.0])
    roll = servo_body(yaw, "hip_roll", (s, 0.0, 0.0), [0.0, 0.0, 0.0])
    # pitch axes as model B's: -y for the hip (positive swings the thigh forward), +y for the
    # knee (positive folds the shank back), -y for the ankle (positive lifts the toes)
    thigh = servo_body(roll, "hip_pitch", (0.0, -1.0, 0.0), [0.0, 0.0, 0.0])
    density = morph.link_density
    parts.add_link(thigh, f"{side}_thigh", morph.thigh_length, density * morph.thigh_length, sim)
    shank = servo_body(thigh, "knee", (0.0, 1.0, 0.0), [0.0, 0.0, -morph.thigh_length])
    parts.add_link(shank, f"{side}_shank", morph.shank_length, density * morph.shank_length, sim)
    ankle = servo_body(shank, "ankle_pitch", (0.0, -1.0, 0.0), [0.0, 0.0, -morph.shank_length])
    foot = servo_body(ankle, "ankle_roll", (s, 0.0, 0.0), [0.0, 0.0, 0.0])
    centre = [0.0, 0.0, -ANKLE_HEIGHT + SOLE_THICKNESS / 2]
    foot.add_geom(
        name=f"{side}_foot",
        type=_G.mjGEOM_BOX,
        pos=centre,
        size=[morph.foot_length / 2, FOOT_WIDTH / 2, SOLE_THICKNESS / 2],
        mass=morph.foot_mass,
        contype=1,
        conaffinity=0,
        friction=[sim.physics.friction, 0.005, 0.0001],
        rgba=[0.2, 0.2, 0.2, 1],
    )
    foot.add_site(name=f"{side}_foot", pos=[0.0, 0.0, -ANKLE_HEIGHT], size=[0.005, 0, 0])


def build_spec(morph: Morphology, sim: SimConfig) -> mujoco.MjSpec:
    """The MjSpec of model C standing on a flat floor."""
    spec = parts.world(morph, sim)
    root = spec.worldbody.add_body(name="upper_body", pos=[0.0, 0.0, stand_height(morph)])
    root.add_freejoint(name="root")
    parts.add_link(
        root,
        "upper_body",
        morph.upper_body_length,
        morph.upper_body_mass,
        sim,
        up=True,
        colour=parts.BODY_RGBA,
    )
    half = morph.hip_width / 2
    root.add_geom(
        name="pelvis",
        type=_G.mjGEOM_CAPSULE,
        fromto=[0.0, -half, 0.0, 0.0, half, 0.0],
        size=[sim.physics.link_radius, 0, 0],
        mass=morph.link_density * morph.hip_width,
        contype=1,
        conaffinity=0,
        friction=[sim.physics.friction, 0.005, 0.0001],
        rgba=parts.BODY_RGBA,
    )
    root.add_site(name="head", pos=[0, 0, morph.upper_body_length], size=[sim.physics.link_radius, 0, 0])
    root.add_site(name="imu", pos=[0, 0, 0], size=[0.005, 0, 0])
    _leg(root, "left", morph, sim)
    _leg(root, "right", morph, sim)
    parts.add_actuators(spec, morph, joint_ranges(morph))
    parts.add_sensors(spec, "upper_body")
    return spec
