"""The paper's planar bipeds (Sec. II-A model A, Sec. IV model B) as MjSpec models.

One leg builder serves both legs. Every hinge turns about the y axis; the root is a planar
floating base (forward, up, pitch) at the hip. Model A's single hip (joint 2) is the right
thigh relative to the left one, model B's hips are each thigh relative to the upper body;
hips range over [-pi/2, pi/2], knees [0, pi/2] (docs/bodies.md).
"""

from __future__ import annotations

import math

import mujoco

from bipedevo.config import SimConfig
from bipedevo.simulation import parts
from bipedevo.simulation.body import Morphology

_J = mujoco.mjtJoint
_G = mujoco.mjtGeom
_Y_AXIS = (0.0, 1.0, 0.0)
ROOT_JOINTS = ("root_x", "root_z", "root_pitch")
HIP_RANGE = (-math.pi / 2, math.pi / 2)
KNEE_RANGE = (0.0, math.pi / 2)


def _add_leg(parent: mujoco.MjsBody, side: str, morph: Morphology, sim: SimConfig, hip: bool) -> None:
    """Thigh and shank of one leg, hanging from the parent's hip point.

    With hip=False the thigh is the parent itself (model A's left thigh is the root).
    """
    mass_per_m = morph.link_density
    if hip:
        thigh = parent.add_body(name=f"{side}_thigh")
        # axis -y: positive angle swings the thigh forward (flexion)
        joint = "hip" if morph.model == "A" else f"{side}_hip"
        parts.hinge(thigh, joint, *HIP_RANGE, sim, (0.0, -1.0, 0.0), morph)
    else:
        thigh = parent
    parts.add_link(thigh, f"{side}_thigh", morph.thigh_length, mass_per_m * morph.thigh_length, sim)
    shank = thigh.add_body(name=f"{side}_shank", pos=[0, 0, -morph.thigh_length])
    # axis +y: positive angle folds the shank backward, as a knee does
    parts.hinge(shank, f"{side}_knee", *KNEE_RANGE, sim, (0.0, 1.0, 0.0), morph)
    parts.add_link(shank, f"{side}_shank", morph.shank_length, mass_per_m * morph.shank_length, sim)
    # the foot: a massless sphere a little wider than the shank, so that a leg
    # standing on it touches the floor with the foot alone
    shank.add_geom(
        name=f"{side}_foot",
        type=_G.mjGEOM_SPHERE,
        pos=[0, 0, -morph.shank_length],
        size=[sim.physics.foot_radius, 0, 0],
        mass=0.0,
        contype=1,
        conaffinity=0,
        friction=[sim.physics.friction, 0.005, 0.0001],
        rgba=[0.2, 0.2, 0.2, 1],
    )
    shank.add_site(name=f"{side}_foot", pos=[0, 0, -morph.shank_length], size=[sim.physics.foot_radius, 0, 0])


def joint_ranges(morph: Morphology) -> dict[str, tuple[float, float]]:
    return {j: KNEE_RANGE if "knee" in j else HIP_RANGE for j in morph.actuated_joints}


def build_spec(morph: Morphology, sim: SimConfig) -> mujoco.MjSpec:
    """The MjSpec of model A or B on a flat floor."""
    spec = parts.world(morph, sim)
    world = spec.worldbody
    stand_height = morph.leg_length + sim.physics.foot_radius
    root_name = "left_thigh" if morph.model == "A" else "upper_body"
    root = world.add_body(name=root_name, pos=[0, 0, stand_height])
    # the planar floating base: forward, up, pitch
    root.add_joint(name="root_x", type=_J.mjJNT_SLIDE, axis=[1, 0, 0])
    root.add_joint(name="root_z", type=_J.mjJNT_SLIDE, axis=[0, 0, 1])
    root.add_joint(name="root_pitch", type=_J.mjJNT_HINGE, axis=list(_Y_AXIS))
    if morph.model == "A":
        _add_leg(root, "left", morph, sim, hip=False)
        _add_leg(root, "right", morph, sim, hip=True)
    else:
        parts.add_link(root, "upper_body", morph.upper_body_length, morph.upper_body_mass, sim, up=True)
        root.add_site(name="head", pos=[0, 0, morph.upper_body_length], size=[sim.physics.link_radius, 0, 0])
        _add_leg(root, "left", morph, sim, hip=True)
        _add_leg(root, "right", morph, sim, hip=True)
    parts.add_actuators(spec, morph, joint_ranges(morph))
    parts.add_sensors(spec, root_name)
    return spec
