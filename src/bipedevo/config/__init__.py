"""Every setting of a run: versioned frozen dataclasses (data only), with TOML load and dump.

- sections.py: the settings, section by section, with the current version's defaults;
- versions.py: each version's defaults, retired keys, the run-id rule of each version;
- io.py: TOML files, presets, --set overrides and the check of every value;
- fields.py: the error type and range metadata.
"""

from bipedevo.config.fields import ConfigError, merge
from bipedevo.config.io import dumps, from_dict, load, loads, parse_override, preset_dict, to_dict
from bipedevo.config.sections import (
    PRESETS,
    BodyConfig,
    BodyDimensions,
    ChoiceConfig,
    Config,
    ControllerConfig,
    Detection,
    EvaluatorConfig,
    GenomeConfig,
    NetworkConfig,
    NetworkRanges,
    OscillatorConfig,
    OscillatorRanges,
    PerturbationRanges,
    Phase1Config,
    Phase2Config,
    Physics,
    RobustnessConfig,
    ServoConfig,
    SimConfig,
    StateRanges,
)
from bipedevo.config.versions import VERSION

__all__ = [
    "PRESETS",
    "VERSION",
    "BodyConfig",
    "BodyDimensions",
    "ChoiceConfig",
    "Config",
    "ConfigError",
    "ControllerConfig",
    "Detection",
    "EvaluatorConfig",
    "GenomeConfig",
    "NetworkConfig",
    "NetworkRanges",
    "OscillatorConfig",
    "OscillatorRanges",
    "PerturbationRanges",
    "Phase1Config",
    "Phase2Config",
    "Physics",
    "RobustnessConfig",
    "ServoConfig",
    "SimConfig",
    "StateRanges",
    "dumps",
    "from_dict",
    "load",
    "loads",
    "merge",
    "parse_override",
    "preset_dict",
    "to_dict",
]
