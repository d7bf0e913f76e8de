from __future__ import annotations

from pathlib import Path
from typing import Any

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
        assert cfg.body.dimensions.leg_length == 0.28 and cfg.body.dimensions.link_density == 0.314
    assert (nn.body.model, nn.controller.kind, nn.body.max_torque) == ("A", "network", 1.0)
    assert (osc.body.model, osc.controller.kind, osc.body.max_torque) == ("B", "oscillator", 2.0)
    assert osc.body.dimensions.upper_body_length == 0.3 and osc.body.dimensions.upper_body_mass == 1.0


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
        ({"body": {"model": "D"}}, "choose one of 'A', 'B', 'C'"),
        ({"phase1": {"population": "many"}}, "must be an integer"),
        ({"phase1": {"elites": 300}}, "elites"),
        ({"body": {"dimensions": {"shank": [0.8, 0.2]}}}, "low < high"),
        (
            {"controller": {"oscillator": {"touch_threshold": 0.05}}},
            r"touch_threshold = 0.05 is the phase reset's touchdown test: it needs .*variant = \"servo-v1\"",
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
    assert config.parse_override("sim.physics.friction=0.8") == {"sim": {"physics": {"friction": 0.8}}}
    assert Config().sim.substeps == 5


def test_a_file_without_a_version_loads_as_version_1_with_its_defaults(tmp_path: Path) -> None:
    old = tmp_path / "old.toml"
    old.write_text("seed = 3\n")
    v1 = config.load(old)
    assert v1.version == 1 and v1.seed == 3
    assert (v1.sim.loop, v1.sim.physics.contact_timeconst, v1.sim.detection.touch_margin) == (
        "python",
        0.02,
        0.0,
    )
    new = tmp_path / "new.toml"
    new.write_text(f"version = {config.VERSION}\nseed = 3\n")
    now = config.load(new)
    assert (now.sim.loop, now.sim.physics.contact_timeconst, now.sim.detection.touch_margin) == (
        "compiled",
        0.002,
        0.0005,
    )
    assert config.load(overrides={"seed": 3}) == now  # no file, no preset: the current version
    assert config.loads(config.dumps(v1)) == v1 and config.loads(config.dumps(now)) == now


def test_every_version_1_default_is_a_current_key_or_retired() -> None:
    from bipedevo.config import versions

    def leaves(table: dict[str, Any], prefix: tuple[str, ...] = ()) -> set[tuple[str, ...]]:
        out: set[tuple[str, ...]] = set()
        for key, value in table.items():
            out |= leaves(value, (*prefix, key)) if isinstance(value, dict) else {(*prefix, key)}
        return out

    current = leaves(config.to_dict(config.Config()))
    old = leaves(versions.defaults(1))
    # version 4: the schedule keys became the plan, the ranges a sub-table
    schedule = {("robustness", k) for k in versions._schedule("nominal", 0, 0) if k != "episodes"}
    ranges = {("robustness", k) for k in versions.RANGE_KEYS}
    # the shank's two ends became a pair, the oscillator's mechanisms its variant
    osc = ("controller", "oscillator")
    pairs = {("body", "shank_min"), ("body", "shank_max")} | {(*osc, k) for k in versions.MECHANISMS["paper"]}
    moved = set(versions.MOVED) | set(versions.MOVED_4)
    assert old - current == set(versions.RETIRED) | moved | schedule | ranges | pairs
    planned = {("robustness", "plan")} | {("robustness", "ranges", k) for k in versions.RANGE_KEYS}
    servo = {("body", "servo", k) for k in versions.LATER_4[("body", "servo")]}
    made = (
        {("body", "dimensions", "shank"), (*osc, "variant")}
        | (set(versions.LATER_4) - {("body", "servo")})
        | servo
    )
    new = set(versions.MOVED.values()) | set(versions.MOVED_4.values())
    assert current - old == {("version",)} | new | planned | made


def test_a_version_this_bipedevo_does_not_know_is_refused(tmp_path: Path) -> None:
    future = tmp_path / "future.toml"
    future.write_text("version = 9\n")
    with pytest.raises(config.ConfigError, match=r"version = 9 .* reads 1 to 4 .*newer bipedevo"):
        config.load(future)


def test_a_retired_key_loads_at_its_neutral_value_and_names_its_commit_otherwise(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from bipedevo.config import versions

    monkeypatch.setitem(versions.RETIRED, ("sim", "wobble"), (0.0, "v0.1.0"))
    old = tmp_path / "old.toml"
    old.write_text("[sim]\nwobble = 0.0\n")
    assert config.load(old).version == 1
    old.write_text("[sim]\nwobble = 0.5\n")
    with pytest.raises(config.ConfigError, match=r"sim.wobble = 0.5 was retired after v0.1.0: `git checkout"):
        config.load(old)


def test_a_file_extends_a_preset_or_a_file_and_a_circle_is_refused(tmp_path: Path) -> None:
    (tmp_path / "base.toml").write_text('extends = "quick"\n[phase1]\ngenerations = 7\n')
    (tmp_path / "variant.toml").write_text('extends = "base.toml"\nseed = 4\n')
    cfg = config.load(tmp_path / "variant.toml")
    assert cfg == config.load(preset="quick", overrides={"seed": 4, "phase1": {"generations": 7}})


def test_a_circle_of_extends_is_refused(tmp_path: Path) -> None:
    (tmp_path / "a.toml").write_text('extends = "b.toml"\n')
    (tmp_path / "b.toml").write_text('extends = "a.toml"\n')
    with pytest.raises(config.ConfigError, match="goes round in a circle"):
        config.load(tmp_path / "a.toml")
    (tmp_path / "c.toml").write_text('extends = "nowhere"\n')
    with pytest.raises(config.ConfigError, match=r"neither a preset .* nor a file"):
        config.load(tmp_path / "c.toml")


def test_a_config_file_that_is_not_utf8_is_one_line_naming_it(tmp_path: Path) -> None:
    latin = tmp_path / "latin.toml"
    latin.write_bytes("# Matsuoka–Taga\nseed = 1\n".encode("cp1252", errors="replace") + b"\xe9\n")
    with pytest.raises(ConfigError, match=r"latin.toml is not a UTF-8 text file \(byte \d+\)"):
        config.load(latin)


def test_each_version_changes_exactly_the_defaults_its_ledger_names() -> None:
    from bipedevo.config import versions

    def flat(table: dict[str, Any], prefix: str = "") -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in table.items():
            out |= flat(value, f"{prefix}{key}.") if isinstance(value, dict) else {f"{prefix}{key}": value}
        return out

    def as_planned(table: dict[str, Any]) -> dict[str, Any]:
        """An older table's [robustness] in version 4's shape (its keys moved, not changed)."""
        return {**table, "robustness": versions.robustness_v4(table["robustness"], 0, 3)}

    tables = [flat(versions.defaults(v)) for v in range(1, config.VERSION)]
    tables.append(flat(config.to_dict(config.Config())))
    tables[versions.PLAN_IN - 2] = flat(as_planned(versions.defaults(versions.PLAN_IN - 1)))
    for version in range(2, config.VERSION + 1):
        old, new = tables[version - 2], tables[version - 1]
        changed = {k: (old[k], new[k]) for k in old.keys() & new.keys() if old[k] != new[k]}
        assert changed == versions.CHANGED_IN[version], version


def test_a_moved_key_loads_from_an_older_file_and_is_named_anew_in_a_current_one(tmp_path: Path) -> None:
    for version in ("", "version = 2\n"):
        old = tmp_path / "old.toml"
        old.write_text(version + '[robustness]\npreferred = "validated"\nvalidation_episodes = 5\n')
        loaded = config.load(old)
        assert (loaded.choice.rule, loaded.choice.episodes) == ("validated", 5)
    new = tmp_path / "new.toml"
    new.write_text('version = 3\n[robustness]\npreferred = "validated"\n')
    with pytest.raises(ConfigError, match=r"robustness\.preferred is choice\.rule since config version 3"):
        config.load(new)


def test_the_config_stays_lean() -> None:
    # issue 58's targets: at most 100 keys, at most 50 outside the expert sub-tables, at most 12
    # for robust evaluation; model C and its servo joints (issue 63) brought 9 more, 2 outside
    import dataclasses

    expert = {"dimensions", "physics", "detection", "ranges", "servo"}

    def keys(obj: Any, path: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
        out: list[tuple[str, ...]] = []
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            out += keys(value, (*path, f.name)) if dataclasses.is_dataclass(value) else [(*path, f.name)]
        return out

    every = keys(Config())
    met = [k for k in every if not expert & set(k[:-1])]
    assert len(every) <= 109 and len(met) <= 50
    assert len([k for k in every if k[0] == "robustness"]) <= 12


def test_every_plan_and_variant_a_config_can_name_has_its_code() -> None:
    from typing import get_args, get_type_hints

    from bipedevo.config import versions
    from bipedevo.evaluation import plan

    plans = get_args(get_type_hints(config.RobustnessConfig)["plan"])
    assert set(plans) == set(plan.PLANS) == set(versions.PLAN_NAMES)
    variants = get_args(get_type_hints(config.OscillatorConfig)["variant"])
    assert set(variants) == set(versions.MECHANISMS)


def test_the_keys_version_4_gained_are_left_out_of_run_ids_at_todays_defaults() -> None:
    # versions.LATER_4 writes their neutral values out (versions.py is below the sections): a
    # default that moved without it would change every version-4 run id
    from bipedevo.config import versions

    table = config.to_dict(config.Config())
    for path, neutral in versions.LATER_4.items():
        value: Any = table
        for name in path:
            value = value[name]
        assert value == neutral, path


def test_an_older_file_s_schedule_lies_over_a_preset_s_plan() -> None:
    # a version-3 file states [robustness]'s schedule key by key; laid over a preset that names a
    # plan (as the planar presets may), the file's keys are the schedule and the plan gives way
    older = {
        "version": 3,
        "seed": 2,
        "robustness": {"episodes": 2, "push": 0.2},  # version 3: drawn episodes, a range beside
    }
    alone = config.from_dict(Config, {**config.preset_dict("quick"), **older})
    with_plan = {**config.preset_dict("quick"), **older}
    with_plan["robustness"] = {**older["robustness"], "plan": "timestep-v1"}
    assert config.from_dict(Config, with_plan) == alone
    assert (alone.robustness.plan, alone.robustness.ranges.push) == ("drawn-v1", 0.2)
    # a table in version 4's shape keeps its plan, whatever version it states
    shaped = {
        **config.preset_dict("quick"),
        "version": 3,
        "robustness": {"plan": "timestep-v1", "episodes": 1},
    }
    assert config.from_dict(Config, shaped).robustness.plan == "timestep-v1"
