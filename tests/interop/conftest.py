"""Finished tiny runs and their exports, one per controller (the servo oscillator included)."""

from __future__ import annotations

from pathlib import Path

import pytest

from bipedevo.interop.export import export
from bipedevo.runner import run
from tests.helpers import tiny

SERVO = {"variant": "servo-v1"}


def tiny_config(kind: str):
    if kind == "network":
        return tiny(sim={"episode_seconds": 2.0})
    oscillator = SERVO if kind == "servo-oscillator" else {}
    return tiny(
        body={"model": "B", "torque_limit": 2.0},
        controller={"kind": "oscillator", "oscillator": oscillator},
        sim={"episode_seconds": 2.0},
    )


@pytest.fixture(
    scope="package",
    params=["network", "oscillator", "servo-oscillator"],
)
def exported(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    base = tmp_path_factory.mktemp(request.param)
    run(tiny_config(request.param), base / "run")
    return export(base / "run", base / "robot")
