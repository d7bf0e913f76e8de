"""bipedevo: co-evolve the morphology and the walking controller of a planar biped.

An implementation of Endo, Yamasaki, Maeno and Kitano, "A Method for
Co-Evolving Morphology and Walking Pattern of Biped Humanoid Robot".
"""

import os as _os

# MuJoCo picks its GL backend once, when it is first imported. Where there is no display and
# the user chose none, only EGL can render (GLFW needs a display): choose it before anything of
# bipedevo imports mujoco, so that `bipedevo render` and rgb_array rendering work headless.
if not _os.environ.get("DISPLAY") and not _os.environ.get("WAYLAND_DISPLAY"):
    _os.environ.setdefault("MUJOCO_GL", "egl")

from bipedevo.api import (
    Evaluation,
    Replay,
    Robot,
    Run,
    evaluate,
    gene_count,
    genome_length,
    load_config,
    open_run,
    resume,
    run,
)
from bipedevo.config import Config, ConfigError, load
from bipedevo.provenance import version as _version
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.numpy_loop import InitialState, RolloutResult, rollout
from bipedevo.simulation.status import Status

__version__ = _version()
__all__ = [
    "Config",
    "ConfigError",
    "Evaluation",
    "InitialState",
    "Morphology",
    "Replay",
    "Robot",
    "RolloutResult",
    "Run",
    "Status",
    "evaluate",
    "gene_count",
    "genome_length",
    "load",
    "load_config",
    "open_run",
    "resume",
    "rollout",
    "run",
]
