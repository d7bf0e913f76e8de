"""The bodies as MuJoCo models: the morphology (body.py) built by its model's builder.

Models A and B are the paper's planar bipeds (planar.py), model C the 3-D biped (spatial.py).
Every model is compiled from its MJCF text, so that an exported robot.xml is the very robot
that was simulated.
"""

from __future__ import annotations

import functools

import mujoco

from bipedevo.config import SimConfig
from bipedevo.simulation import planar, spatial
from bipedevo.simulation.body import Morphology, MorphologyError, Servo
from bipedevo.simulation.parts import FOOT_GEOMS, PLAY, SENSOR_LAYOUT, add_link

__all__ = [
    "FOOT_GEOMS",
    "PLAY",
    "SENSOR_LAYOUT",
    "Morphology",
    "MorphologyError",
    "Servo",
    "add_link",
    "build_spec",
    "compile_model",
    "joint_ranges",
    "to_mjcf",
]


def build_spec(morph: Morphology, sim: SimConfig) -> mujoco.MjSpec:
    """The MjSpec of one robot on a flat floor; validates the morphology first."""
    morph.validate()
    return spatial.build_spec(morph, sim) if morph.spatial else planar.build_spec(morph, sim)


def joint_ranges(morph: Morphology) -> dict[str, tuple[float, float]]:
    """Each actuated joint's range, rad: a servo's targets lie in it."""
    return spatial.joint_ranges(morph) if morph.spatial else planar.joint_ranges(morph)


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
