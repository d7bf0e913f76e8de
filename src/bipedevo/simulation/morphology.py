"""The paper's planar bipeds (Sec. II-A model A, Sec. IV model B) as MuJoCo models.

The model is generated in memory with MjSpec from a Morphology; one leg builder
serves both legs. Conventions (see docs/bodies.md):

- x is forward, z is up, every hinge turns about the y axis;
- a knee angle is positive when the shank folds backward, range [0, pi/2];
- a hip angle is positive when the thigh swings forward; model A's single hip
  (joint 2) is the right thigh relative to the left one, model B's hips are
  each thigh relative to the upper body; range [-pi/2, pi/2];
- the root frame sits at the hip; its pitch is positive when the root link
  turns from +z toward +x.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

from bipedevo.config import BodyConfig, SimConfig

_J = mujoco.mjtJoint
_G = mujoco.mjtGeom
_Y_AXIS = (0.0, 1.0, 0.0)
_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}
ROOT_JOINTS = ("root_x", "root_z", "root_pitch")
FOOT_GEOMS = ("left_foot", "right_foot")
# contact sensors: per foot (found, force xyz), then every contact of the robot with the floor
SENSOR_LAYOUT = {"left_foot": slice(0, 4), "right_foot": slice(4, 8), "any_contact": slice(8, 9)}


class MorphologyError(ValueError):
    """A body that cannot be built: a link of zero length, a shank longer than the leg."""


@dataclass(frozen=True)
class Morphology:
    """One robot's body. Lengths in metres, masses in kilograms, torque in N·m."""

    model: Literal["A", "B"]
    shank_length: float
    leg_length: float = 0.28
    link_density: float = 0.314
    upper_body_length: float = 0.3
    upper_body_mass: float = 1.0
    torque_limit: float = 1.0

    @property
    def thigh_length(self) -> float:
        return self.leg_length - self.shank_length

    @property
    def actuated_joints(self) -> tuple[str, ...]:
        """Joint order of observations and torques: along the chain, left foot to right foot."""
        if self.model == "A":
            return ("left_knee", "hip", "right_knee")
        return ("left_knee", "left_hip", "right_hip", "right_knee")

    @property
    def joint_mirror_sign(self) -> np.ndarray:
        """Sign of each joint angle when the legs are exchanged (the order reverses)."""
        if self.model == "A":  # model A's hip is relative: exchanging the legs negates it
            return np.array([1.0, -1.0, 1.0])
        return np.ones(4)

    @property
    def total_mass(self) -> float:
        legs = 2 * self.leg_length * self.link_density
        return legs + (self.upper_body_mass if self.model == "B" else 0.0)

    def validate(self) -> None:
        if self.model not in ("A", "B"):
            raise MorphologyError(f"model must be 'A' or 'B', got {self.model!r}")
        for name in ("leg_length", "link_density", "torque_limit"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise MorphologyError(f"{name} must be positive and finite, got {value!r}")
        if not (0.0 < self.shank_length < self.leg_length):
            raise MorphologyError(
                f"shank_length {self.shank_length!r} m must lie strictly between 0 and the leg "
                f"length {self.leg_length} m (the thigh is the rest of the leg)"
            )
        if self.model == "B" and not (self.upper_body_length > 0 and self.upper_body_mass > 0):
            raise MorphologyError("model B needs a positive upper_body_length and upper_body_mass")

    @classmethod
    def from_config(cls, body: BodyConfig, shank_length: float) -> Morphology:
        return cls(
            model=body.model,
            shank_length=float(shank_length),
            leg_length=body.dimensions.leg_length,
            link_density=body.dimensions.link_density,
            upper_body_length=body.dimensions.upper_body_length,
            upper_body_mass=body.dimensions.upper_body_mass,
            torque_limit=body.max_torque,
        )


def add_link(
    body: mujoco.MjsBody, name: str, length: float, mass: float, sim: SimConfig, up: bool = False
) -> None:
    end = length if up else -length
    body.add_geom(
        name=name,
        type=_G.mjGEOM_CAPSULE,
        fromto=[0, 0, 0, 0, 0, end],
        size=[sim.physics.link_radius, 0, 0],
        mass=mass,
        contype=1,
        conaffinity=0,
        friction=[sim.physics.friction, 0.005, 0.0001],
        rgba=[0.3, 0.5, 0.8, 1] if name.startswith("left") else [0.8, 0.45, 0.3, 1],
    )


def _hinge(body: mujoco.MjsBody, name: str, lo: float, hi: float, sim: SimConfig, sign: float) -> None:
    body.add_joint(
        name=name,
        type=_J.mjJNT_HINGE,
        axis=[0.0, sign, 0.0],
        range=[lo, hi],
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        damping=sim.physics.joint_damping,
        armature=sim.physics.armature,
        solref_limit=[sim.physics.joint_limit_timeconst, 1.0],
        solimp_limit=[0.95, 0.99, 0.001, 0.5, 2.0],
    )


def _add_leg(
    parent: mujoco.MjsBody,
    side: str,
    morph: Morphology,
    sim: SimConfig,
    hip: bool,
) -> None:
    """Thigh and shank of one leg, hanging from the parent's hip point.

    With hip=False the thigh is the parent itself (model A's left thigh is the root).
    """
    mass_per_m = morph.link_density
    if hip:
        thigh = parent.add_body(name=f"{side}_thigh")
        # axis -y: positive angle swings the thigh forward (flexion)
        joint = "hip" if morph.model == "A" else f"{side}_hip"
        _hinge(thigh, joint, -math.pi / 2, math.pi / 2, sim, sign=-1.0)
    else:
        thigh = parent
    add_link(thigh, f"{side}_thigh", morph.thigh_length, mass_per_m * morph.thigh_length, sim)
    shank = thigh.add_body(name=f"{side}_shank", pos=[0, 0, -morph.thigh_length])
    # axis +y: positive angle folds the shank backward, as a knee does
    _hinge(shank, f"{side}_knee", 0.0, math.pi / 2, sim, sign=1.0)
    add_link(shank, f"{side}_shank", morph.shank_length, mass_per_m * morph.shank_length, sim)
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


def build_spec(morph: Morphology, sim: SimConfig) -> mujoco.MjSpec:
    """The MjSpec of one robot on a flat floor; validates the morphology first."""
    morph.validate()
    spec = mujoco.MjSpec()
    spec.modelname = f"bipedevo_model_{morph.model}"
    spec.compiler.degree = False  # every angle here is in radians
    spec.option.timestep = sim.timestep
    spec.option.integrator = _INTEGRATORS[sim.physics.integrator]
    spec.option.gravity = [0.0, 0.0, -sim.physics.gravity]
    # a diverging robot must be reported, never silently reset
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    if sim.physics.contact_timeconst != mujoco.MjSpec().default.geom.solref[0]:
        # on every geom: MuJoCo mixes the solref of a contact's two geoms, so the floor's alone
        # would be averaged with the robot's; the first behaviour writes nothing (same MJCF)
        spec.default.geom.solref = [sim.physics.contact_timeconst, 1.0]
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
    world = spec.worldbody
    world.add_geom(
        name="floor",
        type=_G.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        contype=0,
        conaffinity=1,
        friction=[sim.physics.friction, 0.005, 0.0001],
        rgba=[0.85, 0.85, 0.8, 1],
    )
    world.add_light(pos=[0, -1, 2], dir=[0, 1, -2])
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
        add_link(root, "upper_body", morph.upper_body_length, morph.upper_body_mass, sim, up=True)
        root.add_site(name="head", pos=[0, 0, morph.upper_body_length], size=[sim.physics.link_radius, 0, 0])
        _add_leg(root, "left", morph, sim, hip=True)
        _add_leg(root, "right", morph, sim, hip=True)
    for joint in morph.actuated_joints:
        spec.add_actuator(
            name=joint,
            target=joint,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            ctrlrange=[-morph.torque_limit, morph.torque_limit],
            ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
        )
    contact = mujoco.mjtSensor.mjSENS_CONTACT
    geom, subtree = mujoco.mjtObj.mjOBJ_GEOM, mujoco.mjtObj.mjOBJ_XBODY
    found, force = (
        int(mujoco.mjtConDataField.mjCONDATA_FOUND),
        int(mujoco.mjtConDataField.mjCONDATA_FORCE),
    )
    netforce = 3  # reduce: the net force of all matching contacts
    for foot in FOOT_GEOMS:
        spec.add_sensor(
            name=foot,
            type=contact,
            objtype=geom,
            objname=foot,
            reftype=geom,
            refname="floor",
            intprm=[(1 << found) | (1 << force), netforce, 1],
        )
    spec.add_sensor(
        name="any_contact",
        type=contact,
        objtype=subtree,
        objname=root_name,
        reftype=geom,
        refname="floor",
        intprm=[1 << found, 0, 1],
    )
    return spec


def to_mjcf(morph: Morphology, sim: SimConfig) -> str:
    """The robot as MJCF text: exactly what is simulated (see compile_model)."""
    return str(build_spec(morph, sim).to_xml())


@functools.lru_cache(maxsize=2048)
def compile_model(morph: Morphology, sim: SimConfig) -> mujoco.MjModel:
    """The simulated model, compiled from its MJCF text and cached.

    MJCF keeps 6 significant digits (lengths to about a micrometre). Compiling
    every model from that text, rather than from the spec directly, makes an
    exported robot.xml the very robot that was simulated, bit for bit.
    """
    return mujoco.MjModel.from_xml_string(to_mjcf(morph, sim))
