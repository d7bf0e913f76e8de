"""The check of a controller.json before replay: every key, shape and number (docs/export.md).

The expected structure is not written out by hand: it is what export writes for
the document's own config (a robot decoded from an all-zero chromosome), so the
check can never drift from the exporter. A missing key, an array of the wrong
shape, a value that is not a finite number, or an unknown controller kind is
an ExportError that names the key.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, get_args, get_type_hints

import numpy as np

from bipedevo import config as config_mod
from bipedevo.config import Config, ConfigError, ControllerConfig, Detection, Physics, SimConfig
from bipedevo.simulation import body
from bipedevo.simulation.readout import MAX_SPEED

SCHEMA = "bipedevo.controller/1"
REQUIRED = ("schema", "controller", "initial_state", "controller_state", "body", "simulation", "config")
KINDS: tuple[str, ...] = get_args(get_type_hints(ControllerConfig)["kind"])  # the config's own list
# the oscillator's mechanism switches and touchdown constants, recorded since issue 60
LATER_CONTROLLER_KEYS = ("mechanisms", "phase_reset_swing", "touch_threshold")


class ExportError(ValueError):
    """An exported robot that cannot be replayed as it stands."""


# no setting, gene or state of a robot comes near this in magnitude: beyond it a number is
# corrupt, and the episode would be no robot's (a 1e300 m/s start gives an empty trace)
SANE = 1e6


def _compare(path: str, expected: Any, actual: Any, bound: float = SANE) -> None:
    if isinstance(expected, dict):
        if not isinstance(actual, dict):
            raise ExportError(f"{path} must be an object")
        for key, value in expected.items():
            if key not in actual:
                raise ExportError(f"{path}.{key} is missing")
            _compare(f"{path}.{key}", value, actual[key], bound)
    elif isinstance(expected, list):
        if not isinstance(actual, list) or len(actual) != len(expected):
            shape = np.shape(expected) if expected and not isinstance(expected[0], str) else (len(expected),)
            raise ExportError(f"{path} must be a list of shape {list(shape)}")
        for i, (e, a) in enumerate(zip(expected, actual, strict=True)):
            _compare(f"{path}[{i}]", e, a, bound)
    elif isinstance(expected, bool):
        if not isinstance(actual, bool):
            raise ExportError(f"{path} must be true or false, got {actual!r}")
    elif isinstance(expected, int | float):
        ok = isinstance(actual, int | float) and not isinstance(actual, bool) and math.isfinite(actual)
        if not ok:
            raise ExportError(f"{path} must be a finite number, got {actual!r}")
        if abs(actual) > bound:
            raise ExportError(f"{path} = {actual!r} is beyond any robot's: at most {bound:g} in magnitude")
    elif isinstance(expected, str) and not isinstance(actual, str):
        raise ExportError(f"{path} must be a string, got {actual!r}")


def flat_simulation(sim: SimConfig) -> dict[str, Any]:
    """The export's `simulation` table: every setting of the episode in one flat table, as a
    re-implementation reads it (docs/export.md), its constants (`physics`, `detection`) and the
    divergence guard among them."""
    nested = ("physics", "detection")
    table = {k: v for k, v in dataclasses.asdict(sim).items() if k not in nested}
    return {
        **table,
        **dataclasses.asdict(sim.physics),
        **dataclasses.asdict(sim.detection),
        "max_speed": MAX_SPEED,
    }


def read_simulation(base: SimConfig, table: Any) -> SimConfig:
    """A `simulation` table (flat_simulation's) over base: what an export says it ran."""
    if not isinstance(table, dict):
        raise ExportError("controller.json: simulation must be a table")
    sections = {
        name: {f.name for f in dataclasses.fields(kind)}
        for name, kind in (("physics", Physics), ("detection", Detection))
    }
    nested: dict[str, Any] = {}
    for key, value in table.items():
        if key == "max_speed":
            if value != MAX_SPEED:
                raise ExportError(
                    f"controller.json: simulation.max_speed = {value!r}: this bipedevo's is {MAX_SPEED:g}"
                )
            continue
        section = next((name for name, keys in sections.items() if key in keys), None)
        (nested.setdefault(section, {}) if section else nested)[key] = value
    merged = config_mod.merge(config_mod.to_dict(base), nested)
    try:
        return config_mod.from_dict(SimConfig, merged, "simulation")
    except ConfigError as exc:
        raise ExportError(f"controller.json: {exc}") from exc


def check_document(doc: Any) -> tuple[Config, SimConfig]:
    """The document's config and the simulation it states, once the whole document has been
    checked against the config. The simulation table lies over the config's sim section: a key
    it lacks (one that came after the export was written) takes the config's version's value."""
    from bipedevo.evaluation.phenotype import Blueprint  # the exporter's own decoder gives the reference

    if not isinstance(doc, dict):
        raise ExportError("controller.json must hold a JSON object")
    for key in REQUIRED:
        if key not in doc:
            raise ExportError(f"controller.json lacks '{key}'")
    if doc["schema"] != SCHEMA:
        raise ExportError(f"controller.json has schema {doc['schema']!r}, expected {SCHEMA!r}")
    controller = doc["controller"]
    kind = controller.get("kind") if isinstance(controller, dict) else None
    if kind not in KINDS:
        raise ExportError(
            f"controller.kind = {kind!r} is not a bipedevo controller; known: {', '.join(KINDS)}"
        )
    try:
        cfg = config_mod.from_dict(Config, doc["config"], "config")
    except ConfigError as exc:
        raise ExportError(f"controller.json: {exc}") from exc
    sim = read_simulation(cfg.sim, doc["simulation"])
    if cfg.controller.kind != kind:
        raise ExportError(f"controller.kind = {kind!r} but config.controller.kind = {cfg.controller.kind!r}")
    bp = Blueprint(cfg)
    ph = bp.decode(np.zeros((1, bp.layout.total_bits), np.uint8))
    reference = bp.controller.to_json(ph.params, 0)
    for key in LATER_CONTROLLER_KEYS:  # an export written before they were recorded lacks them
        if key not in controller:
            reference.pop(key, None)
    _compare("controller", reference, controller)
    # a start above the divergence guard's speed is diverged before its first step
    _compare("initial_state", ph.initial.to_dict(0), doc["initial_state"], MAX_SPEED)
    _compare("controller_state", ph.controller_state[0].tolist(), doc["controller_state"])
    expected = body.body_table(ph.morphologies[0])
    _compare("body", expected, doc["body"])
    extra = sorted(set(doc["body"]) - set(expected))
    if extra:
        raise ExportError(f"body.{extra[0]} is not a body setting")
    return cfg, sim
