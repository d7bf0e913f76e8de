"""bipedevo: co-evolve the morphology and the walking controller of a planar biped.

An implementation of Endo, Yamasaki, Maeno and Kitano, "A Method for
Co-Evolving Morphology and Walking Pattern of Biped Humanoid Robot".
"""

from bipedevo.config import Config, ConfigError, load
from bipedevo.morphology import Morphology
from bipedevo.sim import InitialState, RolloutResult, rollout
from bipedevo.status import Status

__version__ = "0.1.0"
__all__ = [
    "Config",
    "ConfigError",
    "InitialState",
    "Morphology",
    "RolloutResult",
    "Status",
    "load",
    "rollout",
]
