"""The paper's two controllers, and model C's pattern generator, behind one small interface."""

from __future__ import annotations

from typing import Any

from bipedevo.config import ControllerConfig
from bipedevo.controllers.base import Controller, mirror_maps
from bipedevo.controllers.network import MirroredNetwork, NetworkParams
from bipedevo.controllers.oscillator import MatsuokaOscillator, OscillatorParams
from bipedevo.controllers.oscillator3d import Oscillator3d, Oscillator3dParams
from bipedevo.controllers.pattern import PatternParams, PhasePattern
from bipedevo.simulation.morphology import Morphology

__all__ = [
    "Controller",
    "MatsuokaOscillator",
    "MirroredNetwork",
    "NetworkParams",
    "Oscillator3d",
    "Oscillator3dParams",
    "OscillatorParams",
    "PatternParams",
    "PhasePattern",
    "make_controller",
    "mirror_maps",
]


def make_controller(cfg: ControllerConfig, morph: Morphology) -> Controller[Any]:
    if cfg.kind == "network":
        return MirroredNetwork(cfg.network, morph)
    if cfg.kind == "pattern":
        return PhasePattern(morph)
    if cfg.kind == "oscillator-3d":
        return Oscillator3d(morph)
    return MatsuokaOscillator(cfg.oscillator, morph)
