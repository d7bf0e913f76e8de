from __future__ import annotations

from pathlib import Path

import pytest

from bipedevo import config
from bipedevo.config import PRESETS, Config, ConfigError


@pytest.mark.parametrize("name", PRESETS)
def test_presets_load_and_round_trip(name: str) -> None:
    cfg = config.load(preset=name)
    assert config.loads(config.dumps(cfg)) == cfg


def test_paper_presets_carry_the_papers_numbers() -> None:
    nn, osc = config.load(preset="paper-nn"), config.load(preset="paper-oscillator")
    for cfg in (nn, osc):
        assert (cfg.phase1.population, cfg.phase1.generations) == (200, 600)
        assert (cfg.phase2.population, cfg.phase2.generations) == (200, 300)
        assert cfg.phase1.crossover_rate == 0.6 and cfg.phase1.mutation_rate == 0.01
        assert cfg.phase2.mutation_rate == 0.01 and cfg.phase2.seeds_from_phase1 == 20
        assert cfg.body.leg_length == 0.28 and cfg.body.link_density == 0.314
    assert (nn.body.model, nn.controller.kind, nn.body.max_torque) == ("A", "network", 1.0)
    assert (osc.body.model, osc.controller.kind, osc.body.max_torque) == ("B", "oscillator", 2.0)
    assert osc.body.upper_body_length == 0.3 and osc.body.upper_body_mass == 1.0


def test_unknown_keys_are_rejected_with_a_suggestion(tmp_path: Path) -> None:
    path = tmp_path / "my.toml"
    path.write_text("[phase1]\npopulaton = 10\n")
    with pytest.raises(
        ConfigError, match=r"unknown config key 'phase1.populaton' \(did you mean 'population'\?\)"
    ):
        config.load(path)
    path.write_text("[phase3]\n")
    with pytest.raises(ConfigError, match="phase3"):
        config.load(path)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        (
            {"phase1": {"mutation_rate": -0.1}},
            r"phase1.mutation_rate = -0.1 is out of range; allowed: \[0.0, 1.0\]",
        ),
        ({"sim": {"timestep": 0.0}}, "sim.timestep"),
        ({"sim": {"control_dt": 0.0015}}, "whole multiple"),
        ({"body": {"model": "C"}}, "choose one of 'A', 'B'"),
        ({"phase1": {"population": "many"}}, "must be an integer"),
        ({"phase1": {"elites": 300}}, "elites"),
        ({"body": {"shank_min": 0.8, "shank_max": 0.2}}, "shank_min"),
        (
            {"controller": {"oscillator": {"touch_threshold": 0.05}}},
            r"touch_threshold = 0.05 is the phase reset's touchdown test: it needs .*phase_reset = true",
        ),
        ({"controller": {"oscillator": {"touch_threshold": 2.0}}}, r"touch_threshold = 2.0 is out of range"),
    ],
)
def test_out_of_range_values_name_key_value_and_range(override: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        config.load(preset="quick", overrides=override)


def test_overrides_parse_toml_values() -> None:
    assert config.parse_override("phase1.generations=12") == {"phase1": {"generations": 12}}
    assert config.parse_override("body.model=B") == {"body": {"model": "B"}}
    assert config.parse_override("sim.friction=0.8") == {"sim": {"friction": 0.8}}
    assert Config().sim.substeps == 5
