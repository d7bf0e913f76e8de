"""What every body's MjSpec is made of: the world, links, joints, actuators and contact sensors.

The builders (planar.py, spatial.py) call these, so that the planar and the 3-D bodies share one
floor, one joint model, one actuator model and one sensor layout.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco

from bipedevo.config import SimConfig
from bipedevo.simulation.body import Morphology

_J = mujoco.mjtJoint
_G = mujoco.mjtGeom
INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}
FOOT_GEOMS = ("left_foot", "right_foot")
# contact sensors: per foot (found, force xyz), then every contact of the robot with the floor
SENSOR_LAYOUT = {"left_foot": slice(0, 4), "right_foot": slice(4, 8), "any_contact": slice(8, 9)}
PLAY = "_play"  # the suffix of a servo's backlash joint, after the joint it serves
LEFT_RGBA, RIGHT_RGBA, BODY_RGBA = [0.3, 0.5, 0.8, 1], [0.8, 0.45, 0.3, 1], [0.55, 0.55, 0.6, 1]


def world(morph: Morphology, sim: SimConfig) -> mujoco.MjSpec:
    """An empty spec with the simulation's options, a floor and a light."""
    spec = mujoco.MjSpec()
    spec.modelname = f"bipedevo_model_{morph.model}"
    spec.compiler.degree = False  # every angle here is in radians
    spec.option.timestep = sim.timestep
    spec.option.integrator = INTEGRATORS[sim.physics.integrator]
    spec.option.gravity = [0.0, 0.0, -sim.physics.gravity]
    # a diverging robot must be reported, never silently reset
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    if sim.physics.contact_timeconst != mujoco.MjSpec().default.geom.solref[0]:
        # on every geom: MuJoCo mixes the solref of a contact's two geoms, so the floor's alone
        # would be averaged with the robot's; the first behaviour writes nothing (same MJCF)
        spec.default.geom.solref = [sim.physics.contact_timeconst, 1.0]
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
    spec.worldbody.add_geom(
        name="floor",
        type=_G.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        contype=0,
        conaffinity=1,
        friction=[sim.physics.friction, 0.005, 0.0001],
        rgba=[0.85, 0.85, 0.8, 1],
    )
    spec.worldbody.add_light(pos=[0, -1, 2], dir=[0, 1, -2])
    return spec


def add_link(
    body: mujoco.MjsBody,
    name: str,
    length: float,
    mass: float,
    sim: SimConfig,
    up: bool = False,
    colour: Sequence[float] | None = None,
) -> None:
    """A capsule link along the body's z axis, down from its origin (up: upward); the left leg's
    links blue, the others orange unless a colour is given."""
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
        rgba=list(colour) if colour is not None else LEFT_RGBA if name.startswith("left") else RIGHT_RGBA,
    )


def add_mass(body: mujoco.MjsBody, name: str, mass: float, radius: float) -> None:
    """A point-like mass that touches nothing (a servo's case): it weighs, it does not collide."""
    body.add_geom(
        name=name,
        type=_G.mjGEOM_SPHERE,
        size=[radius, 0, 0],
        mass=mass,
        contype=0,
        conaffinity=0,
        group=1,
        rgba=[0.15, 0.15, 0.15, 1],
    )


def hinge(
    body: mujoco.MjsBody,
    name: str,
    lo: float,
    hi: float,
    sim: SimConfig,
    axis: Sequence[float],
    morph: Morphology,
) -> None:
    """An actuated hinge with its range and stiff stops; under a servo its rotor's armature and
    back-EMF, and a play joint after it when the gear train has backlash."""
    servo = morph.servo
    damping = sim.physics.joint_damping + (servo.back_emf if servo else 0.0)
    body.add_joint(
        name=name,
        type=_J.mjJNT_HINGE,
        axis=list(axis),
        range=[lo, hi],
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        damping=damping,
        armature=servo.armature if servo else sim.physics.armature,
        solref_limit=[sim.physics.joint_limit_timeconst, 1.0],
        solimp_limit=[0.95, 0.99, 0.001, 0.5, 2.0],
    )
    if servo is not None and servo.backlash > 0:
        # the link turns freely within the dead band around the servo's own angle
        half = servo.backlash / 2
        body.add_joint(
            name=name + PLAY,
            type=_J.mjJNT_HINGE,
            axis=list(axis),
            range=[-half, half],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            damping=sim.physics.joint_damping,
            armature=sim.physics.armature,
            solref_limit=[sim.physics.joint_limit_timeconst, 1.0],
            solimp_limit=[0.95, 0.99, 0.001, 0.5, 2.0],
        )


def add_actuators(spec: mujoco.MjSpec, morph: Morphology, ranges: dict[str, tuple[float, float]]) -> None:
    """One actuator per joint, in the joints' order: a torque source within +-torque_limit, or
    a position servo whose command is its target angle, within the joint's range."""
    servo = morph.servo
    for joint in morph.actuated_joints:
        if servo is None:
            spec.add_actuator(
                name=joint,
                target=joint,
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                ctrlrange=[-morph.torque_limit, morph.torque_limit],
                ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
            )
            continue
        spec.nuser_actuator = 1  # the back-EMF, so that a loaded robot.xml knows its servo's torque
        gain = [0.0] * 10
        bias = [0.0] * 10
        gain[0], bias[1] = servo.kp, -servo.kp
        spec.add_actuator(
            name=joint,
            target=joint,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gaintype=mujoco.mjtGain.mjGAIN_FIXED,
            biastype=mujoco.mjtBias.mjBIAS_AFFINE,
            gainprm=gain,
            biasprm=bias,
            ctrlrange=list(ranges[joint]),
            ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
            forcerange=[-servo.stall_torque, servo.stall_torque],
            forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE,
            userdata=[servo.back_emf],
        )


def add_sensors(spec: mujoco.MjSpec, root_name: str) -> None:
    """SENSOR_LAYOUT: each foot's contacts with the floor (found, net force), then the robot's."""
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
