"""Every study config loads, and each is the configuration its sweep in LOG.md ran: the flags of
studies/reproduce.sh, written as a file that extends another."""

from __future__ import annotations

import dataclasses
from functools import reduce
from pathlib import Path

import pytest

from bipedevo import config

CONFIGS = Path(__file__).resolve().parents[1] / "robustness" / "configs"
STAIRS = [
    "robustness.episodes=9",
    'robustness.factors="one"',
    'robustness.magnitudes="bounds"',
    "robustness.phase1=false",
    'robustness.combine="worst-in-phase-2"',
    "robustness.floor_step=0.005",
    'robustness.falls="scaled"',
    "robustness.push=0.07",
    "robustness.phase1_floor_steps=1",
    "robustness.floor_rises=2",
    'choice.rule="validated"',
    'choice.criterion="kept"',
    "choice.pushes=20",
    "choice.steps=8",
    "choice.push=0.05",
]
OSC_ROBUST = [
    *STAIRS,
    'robustness.redraw="phase1"',
    "phase2.min_distance=0.5",
    "robustness.phase1_push_episodes=2",
    "robustness.phase1_push_from=50",
    "robustness.phase1_pushed_floor_steps=3",
    "robustness.push_episodes=6",
    "phase2.seeds_from_phase1=100",
]
SWEEPS = {  # each file's sweep as reproduce.sh ran it: preset and --set flags
    "network-stairs.toml": ("quick", STAIRS),
    "oscillator-robust-nothreshold.toml": ("quick-oscillator", OSC_ROBUST),
    "oscillator-robust-front.toml": (
        "quick-oscillator",
        [*OSC_ROBUST, "controller.oscillator.touch_threshold=0.05"],
    ),
}


def _flags(preset: str, flags: list[str]) -> config.Config:
    """The preset with the sweep's flags, as the sweep ran them: in version 3's keys (the flags
    name [robustness]'s schedule keys, which version 4 made a plan), read as version 4 reads a
    version-3 config, then stated at version 4 to compare with the file's."""
    overrides = reduce(config.merge, map(config.parse_override, flags), {})
    table = config.merge({**config.preset_dict(preset), "version": 3}, overrides)
    return dataclasses.replace(config.from_dict(config.Config, table), version=config.VERSION)


@pytest.mark.parametrize("name", sorted(set(SWEEPS) - {"network-stairs.toml"}))
def test_a_study_config_is_its_sweeps_flags(name: str) -> None:
    assert config.load(CONFIGS / name) == _flags(*SWEEPS[name])


def test_the_staircase_study_is_a_schedule_of_its_commit() -> None:
    # no plan of version 4 is its schedule (phase 1's staircase fixed, no pushes): both the
    # file and its sweep's flags name the commit that runs them
    for load in (
        lambda: config.load(CONFIGS / "network-stairs.toml"),
        lambda: _flags(*SWEEPS["network-stairs.toml"]),
    ):
        with pytest.raises(config.ConfigError, match=r"no plan of version 4 runs .*git checkout 6ca9f8b"):
            load()


def test_the_robust_preset_is_the_fresh_seed_sweeps_flags() -> None:
    flags = [*SWEEPS["oscillator-robust-front.toml"][1], 'choice.pool="population"']
    assert config.load(preset="quick-oscillator-robust") == _flags("quick-oscillator", flags)
