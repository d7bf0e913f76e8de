"""Choosing the preferred solution by validation (`robustness.preferred = "validated"`): fresh
episodes after the run's own, the max-min choice, the same wherever it is computed."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from bipedevo import config as config_mod
from bipedevo import genome
from bipedevo.config import ConfigError
from bipedevo.evaluation import plan, scenarios
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import two_phase, validation
from bipedevo.interop.robot import EXAMPLE_WALKER
from bipedevo.report import html
from bipedevo.report.data import load
from bipedevo.runner import run
from bipedevo.simulation.numpy_loop import compile_batch
from bipedevo.simulation.status import Status
from bipedevo.store import RunStore, deterministic_dump, individual_id
from bipedevo.store.directory import run_id
from bipedevo.sweep import seed_dir, sweep
from tests.helpers import robust, tiny

VALIDATED = {"episodes": 1, "preferred": "validated", "validation_episodes": 3}


def test_the_validation_episodes_continue_the_run_s_own_stream() -> None:
    cfg = tiny(**robust({"episodes": 2, "validation_episodes": 5, "floor_step": 0.005}))
    own = scenarios.scenarios(cfg, plan.final(cfg))
    checked = scenarios.scenarios(cfg, validation.validation_episodes(cfg))
    assert len(own) == 2 and len(checked) == 7
    assert checked[:2] == own  # the episodes evolution saw, bit for bit
    assert all(s not in own for s in checked[2:])  # and five it did not


def test_the_validation_holds_the_run_s_push_episodes_as_evolution_saw_them() -> None:
    curriculum = {"episodes": 2, "factors": "one", "floor_step": 0.005, "push": 0.07}
    cfg = tiny(**robust({**curriculum, "validation_episodes": 5}))
    own = scenarios.scenarios(cfg, plan.final(cfg))  # the curriculum's phase 2: two and six pushes
    checked = scenarios.scenarios(cfg, validation.validation_episodes(cfg))
    assert len(own) == 8 and len(checked) == 13
    assert checked[:2] == own[:2] and checked[-6:] == own[-6:]  # the episodes evolution saw
    assert all(s not in own for s in checked[2:7])  # and five it did not
    assert [s.kind for s in own[2:]] == ["push forward", "push backward"] * 3


def test_the_choice_is_the_most_episodes_walked_then_the_mean_distance_then_the_paper_s_order() -> None:
    assert validation.choose([0, 5, 2], [0.9, 0.4, 2.0]) == 1
    assert validation.choose([3, 1, 3], [0.5, 2.0, 0.7]) == 2
    assert validation.choose([3, 3], [0.5, 0.5]) == 0
    assert validation.choose([0, 0, 0], [0.1, 0.9, 0.4]) == 0  # nobody walks: the paper's choice
    with pytest.raises(ValueError, match="empty front"):
        validation.choose([], [])


def test_by_the_episodes_kept_the_choice_is_the_most_kept_then_walked_then_the_mean_distance() -> None:
    walked, distance = [5, 5, 4, 6], [1.0, 2.0, 3.0, 0.5]
    assert validation.choose(walked, distance) == 3  # by walked alone: the one that walked 6
    assert validation.choose(walked, distance, [2, 3, 3, 1]) == 1  # kept 3 and walked 5
    assert validation.choose(walked, distance, [3, 3, 1, 1]) == 1  # kept 3, walked 5: the longer
    assert validation.choose([0, 0], [0.3, 0.9], [0, 0]) == 0  # nobody walks: the paper's choice


def test_the_weakest_share_is_each_robot_s_smallest_share_kept_over_what_the_episodes_perturb() -> None:
    groups = ["nominal", "push forward", "push backward", "push forward", "floor step", "floor step"]
    kept_each = np.array(
        [
            [1, 1, 1, 0],  # nominal
            [1, 1, 0, 0],  # push forward
            [1, 1, 1, 0],  # push backward
            [1, 0, 1, 0],  # push forward
            [0, 1, 1, 0],  # floor step
            [0, 1, 1, 0],  # floor step
        ],
        dtype=bool,
    )
    share, of = validation.weakest_shares(kept_each, groups)
    assert share.tolist() == [0.0, 0.5, 0.5, 0.0]
    # the floor step stops robot 0; robot 1 keeps half its forward pushes; robot 2's smallest,
    # half its forward pushes too, and robot 3 keeps nothing: ties go to the first group
    assert of == ["floor step", "push forward", "push forward", "nominal"]
    by_group = validation.group_shares(kept_each, groups)
    assert list(by_group) == ["nominal", "push forward", "push backward", "floor step"]
    assert by_group["push forward"].tolist() == [1.0, 0.5, 0.5, 0.0]
    assert by_group["floor step"].tolist() == [0.0, 1.0, 1.0, 0.0]
    with pytest.raises(ValueError, match="6 episodes and 5 group labels"):
        validation.weakest_shares(kept_each, groups[:5])


def test_by_the_weakest_share_a_member_that_keeps_fewer_episodes_but_every_kind_is_chosen() -> None:
    walked, distance, kept = [9, 7, 7], [2.0, 1.5, 1.6], [8, 6, 6]
    assert validation.choose(walked, distance, kept) == 0  # the most kept
    assert validation.choose(walked, distance, kept, weakest=[0.0, 0.5, 0.5]) == 2  # tie: the longer
    assert validation.choose(walked, distance, kept, weakest=[0.0, 0.75, 0.5]) == 1
    assert validation.choose([0, 0], [0.3, 0.9], [0, 0], weakest=[0.0, 0.0]) == 0  # nobody walks


def test_the_validation_episodes_are_grouped_by_what_they_perturb() -> None:
    cfg = tiny(**robust({**GRID, "factors": "one", "episodes": 3}))
    checked = validation.validation_scenarios(cfg)
    groups = validation.perturbation_groups(checked)
    assert groups[0] == "nominal" and len(groups) == len(checked) + 1
    assert groups[1:] == [s.kind for s in checked]
    # the grid's kinds are the one-factor episodes' own: a push forward is one group wherever drawn
    assert groups[-8:] == ["push forward", "push backward"] * 3 + ["floor step"] * 2
    assert set(groups[1:-8]) <= set(scenarios.factors(cfg, plan.final(cfg)))


def _walker_and_others(n: int, sim: dict[str, float] | None = None) -> tuple[config_mod.Config, np.ndarray]:
    """The shipped walker's chromosome (the quick preset's seed 0, 5 s episodes) among n random ones."""
    doc = json.loads((EXAMPLE_WALKER / "controller.json").read_text())
    overrides = {
        "sim": sim or {},
        "robustness": {"plan": "drawn-v1", "episodes": 1},
        "choice": {"episodes": 3},
    }
    cfg = config_mod.load(preset="quick", overrides=overrides)
    layout = Blueprint(cfg).layout
    bits = layout.random(n, np.random.default_rng(4))
    return cfg, np.concatenate([bits[:2], genome.from_hex(doc["genome"], layout.total_bits)[None], bits[2:]])


def test_the_episodes_walked_are_counted_episode_by_episode_and_the_walker_is_chosen() -> None:
    cfg, bits = _walker_and_others(5)
    found = validation.validate(cfg, bits, 2)
    # each episode on its own, from the scenarios' own episode function
    vcfg = validation.validation_episodes(cfg)
    bp = Blueprint(cfg)
    ph = bp.decode(bits)
    models = compile_batch(ph.morphologies, cfg.sim)
    results = [
        scenarios._episode(bp, ph, models, cfg.sim, 1, s) for s in (None, *scenarios.scenarios(cfg, vcfg))
    ]
    steps = np.array([[len(x) for x in r.step_lengths] for r in results])
    status = np.array([[Status(int(x)) for x in r.status] for r in results])
    distance = np.array([r.distance for r in results])
    walked = ((status == Status.TIME_LIMIT) & (steps >= 4) & (distance >= 0.1)).sum(axis=0)
    assert found["walked"].tolist() == walked.tolist()
    # walked_whole is the same test without the distance: every robot that stepped through each
    whole = (status == Status.TIME_LIMIT) & (steps >= 4)
    assert [validation.walked_whole(r).tolist() for r in results] == whole.tolist()
    assert np.allclose(found["mean_distance"], np.mean([r.distance for r in results], axis=0))
    # kept: walked and at least half the nominal distance; the nominal episode keeps itself
    kept = (walked_each := (status == Status.TIME_LIMIT) & (steps >= 4) & (distance >= 0.1)) & (
        distance >= 0.5 * distance[0]
    )
    assert found["kept"].tolist() == kept.sum(axis=0).tolist()
    assert np.all(found["kept"] <= found["walked"]) and found["kept"][2] >= 1
    assert [validation.kept(r, results[0]).tolist() for r in results] == kept.tolist()
    assert validation.kept(results[0], results[0]).tolist() == walked_each[0].tolist()
    assert found["walked"][2] >= 1 and found["walked"].max() == found["walked"][2]  # the walker
    assert validation.choose(found["walked"].tolist(), found["mean_distance"].tolist()) == 2
    # the same at one thread and for the walker alone
    alone = validation.validate(cfg, bits[2:3], 1)
    assert alone["walked"][0] == found["walked"][2] and alone["mean_distance"][0] == found["mean_distance"][2]


@pytest.fixture(scope="module")
def validated_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("validated") / "r"
    run(tiny(**robust(VALIDATED)), out, workers=1)
    return out


def test_a_validated_run_records_its_choice_by_the_rule(validated_run: Path) -> None:
    summary = json.loads((validated_run / "summary.json").read_text())
    record = summary["validation"]
    members = record["members"]
    assert [m["robot"] for m in members] == [individual_id(m) for m in summary["front"]]
    assert record["episodes"] == {"nominal": 1, "evolved_on": 1, "fresh": 3}
    assert all(0 <= m["walked"] <= 5 for m in members)
    chosen = validation.choose([m["walked"] for m in members], [m["mean_distance"] for m in members])
    assert individual_id(summary["preferred"]) == members[chosen]["robot"]
    assert record["movability_choice"] == members[0]["robot"]
    # recomputed from the store's chromosomes, on another number of threads
    cfg = RunStore(validated_run, readonly=True).load_config()
    total = Blueprint(cfg).layout.total_bits
    bits = np.stack([genome.from_hex(row["genome"], total) for row in summary["front"]])
    again = validation.validate(cfg, bits, 2)
    assert again["walked"].tolist() == [m["walked"] for m in members]
    assert again["mean_distance"].tolist() == [m["mean_distance"] for m in members]


def test_the_same_run_with_the_paper_s_rule_has_the_same_front(validated_run: Path, tmp_path: Path) -> None:
    paper = tiny(**robust({**VALIDATED, "preferred": "movability"}))
    run(paper, tmp_path / "p", workers=2)
    validated = json.loads((validated_run / "summary.json").read_text())
    plain = json.loads((tmp_path / "p" / "summary.json").read_text())
    assert plain["front"] == validated["front"] and "validation" not in plain
    assert individual_id(plain["preferred"]) == validated["validation"]["movability_choice"]


def test_the_report_shows_each_member_s_worst_distance_and_the_rule(validated_run: Path) -> None:
    table = html._front_table(load(validated_run))
    assert "validation episodes walked" in table and "would have chosen" in table
    assert "keeping" not in table  # the kept count is shown where the choice counted it


def test_a_run_validated_by_the_distance_kept_chooses_by_it_from_the_same_front(
    validated_run: Path, tmp_path: Path
) -> None:
    run(tiny(**robust({**VALIDATED, "validation_criterion": "kept"})), tmp_path / "k", workers=2)
    by_walked = json.loads((validated_run / "summary.json").read_text())
    by_kept = json.loads((tmp_path / "k" / "summary.json").read_text())
    assert by_kept["front"] == by_walked["front"]
    record = by_kept["validation"]
    assert record["criterion"] == "kept" and by_walked["validation"]["criterion"] == "walked"
    members = record["members"]
    # the same episodes: the same counts, whichever of them the choice goes by
    assert [(m["walked"], m["kept"]) for m in members] == [
        (m["walked"], m["kept"]) for m in by_walked["validation"]["members"]
    ]
    assert all(0 <= m["kept"] <= m["walked"] for m in members)
    chosen = validation.choose(
        [m["walked"] for m in members], [m["mean_distance"] for m in members], [m["kept"] for m in members]
    )
    assert individual_id(by_kept["preferred"]) == members[chosen]["robot"]
    table = html._front_table(load(tmp_path / "k"))
    assert "of them keeping ≥ half the distance" in table and "keeps its walk" in table


def test_a_run_validated_by_the_weakest_share_records_it_and_chooses_by_it_from_the_same_front(
    validated_run: Path, tmp_path: Path
) -> None:
    robustness = {**GRID, "factors": "one", "episodes": 2, "validation_criterion": "weakest"}
    run(tiny(**robust(robustness)), tmp_path / "w", workers=2)
    summary = json.loads((tmp_path / "w" / "summary.json").read_text())
    record = summary["validation"]
    assert record["criterion"] == "weakest" and "smallest share" in record["rule"]
    members = record["members"]
    kinds = {
        "nominal",
        *validation.perturbation_groups(validation.validation_scenarios(load(tmp_path / "w").config)),
    }
    assert all(0.0 <= m["weakest"] <= 1.0 and m["weakest_of"] in kinds for m in members)
    # recomputed from the store's chromosomes, and the choice by it
    cfg = RunStore(tmp_path / "w", readonly=True).load_config()
    total = Blueprint(cfg).layout.total_bits
    bits = np.stack([genome.from_hex(row["genome"], total) for row in summary["front"]])
    again = validation.validate(cfg, bits, 1)
    assert again["weakest"].tolist() == [m["weakest"] for m in members]
    assert again["weakest_of"] == [m["weakest_of"] for m in members]
    assert np.array_equal(np.min(list(again["shares"].values()), axis=0), again["weakest"])
    chosen = validation.choose(
        [m["walked"] for m in members],
        [m["mean_distance"] for m in members],
        [m["kept"] for m in members],
        weakest=[m["weakest"] for m in members],
    )
    assert individual_id(summary["preferred"]) == members[chosen]["robot"]
    table = html._front_table(load(tmp_path / "w"))
    assert "smallest share kept, of" in table and "greatest smallest share" in table


def test_a_run_validated_over_its_final_population_takes_the_front_then_the_other_members(
    validated_run: Path, tmp_path: Path
) -> None:
    run(tiny(**robust({**VALIDATED, "validation_pool": "population"})), tmp_path / "p", workers=2)
    summary = json.loads((tmp_path / "p" / "summary.json").read_text())
    front_only = json.loads((validated_run / "summary.json").read_text())
    assert summary["front"] == front_only["front"]  # the pool moves nothing but the choice
    record = summary["validation"]
    assert record["pool"] == "population" and "pool" not in front_only["validation"]
    assert record["rule"].startswith("the member of the front or the final population that walks")
    members = record["members"]
    front = [individual_id(m) for m in summary["front"]]
    assert [m["robot"] for m in members[: len(front)]] == front
    # the front's own counts are the front-only choice's: the same episodes
    assert members[: len(front)] == front_only["validation"]["members"]
    # then every other distinct chromosome of the stored final population, by the paper's order
    store = RunStore(tmp_path / "p", readonly=True)
    final = two_phase.final_population(store)
    pool = two_phase.pool_members(store, summary["front"], final)
    store.close()
    assert [individual_id(m) for m in pool] == [m["robot"] for m in members]
    genomes = [m["genome"] for m in pool]
    assert len(set(genomes)) == len(genomes) and len(final) == cfg_population(tmp_path / "p")
    rest = pool[len(front) :]
    assert [(-m["movability"], -m["efficiency"], m["slot"]) for m in rest] == sorted(
        (-m["movability"], -m["efficiency"], m["slot"]) for m in rest
    )
    assert len(members) > len(front)  # a tiny run's population holds more than its front
    chosen = validation.choose([m["walked"] for m in members], [m["mean_distance"] for m in members])
    assert individual_id(summary["preferred"]) == members[chosen]["robot"]
    table = html._front_table(load(tmp_path / "p"))
    assert f"the final population's other {len(members) - len(front)} distinct members" in table


def cfg_population(run_dir: Path) -> int:
    return RunStore(run_dir, readonly=True).load_config().phase2.population


def test_a_sweep_validates_each_seed_as_its_own_run_does(tmp_path: Path) -> None:
    cfg = tiny(**robust(VALIDATED))
    sweep(cfg, [7, 8], tmp_path / "s")
    run(dataclasses.replace(cfg, seed=8), tmp_path / "alone")
    assert deterministic_dump(seed_dir(tmp_path / "s", 8)) == deterministic_dump(tmp_path / "alone")
    swept = json.loads((seed_dir(tmp_path / "s", 8) / "summary.json").read_text())
    alone = json.loads((tmp_path / "alone" / "summary.json").read_text())
    assert swept["validation"] == alone["validation"] and swept["preferred"] == alone["preferred"]


def test_the_rule_s_keys_at_their_defaults_keep_the_run_id() -> None:
    plain = config_mod.load(preset="quick")
    same = config_mod.load(
        preset="quick", overrides=robust({"preferred": "movability", "validation_episodes": 24})
    )
    other = config_mod.load(preset="quick", overrides=robust({"preferred": "validated"}))
    assert run_id(plain) == run_id(same) != run_id(other)
    with pytest.raises(ConfigError, match=r"choice\.rule"):
        config_mod.load(preset="quick", overrides=robust({"preferred": "best"}))
    with pytest.raises(ConfigError, match=r"choice\.episodes"):
        config_mod.load(preset="quick", overrides=robust({"validation_episodes": 0}))
    walked = config_mod.load(
        preset="quick", overrides=robust({"preferred": "validated", "validation_criterion": "walked"})
    )
    by_kept = config_mod.load(
        preset="quick", overrides=robust({"preferred": "validated", "validation_criterion": "kept"})
    )
    by_weakest = config_mod.load(
        preset="quick",
        overrides=robust({"preferred": "validated", "validation_criterion": "weakest"}),
    )
    assert run_id(walked) == run_id(other) != run_id(by_kept) != run_id(by_weakest)
    with pytest.raises(ConfigError, match=r"choice\.criterion"):
        config_mod.load(preset="quick", overrides=robust({"validation_criterion": "distance"}))


GRID = {**VALIDATED, "validation_pushes": 3, "validation_steps": 2, "floor_step": 0.005, "push": 0.04}


def test_the_grid_is_the_full_push_both_ways_at_even_times_then_the_full_step_at_even_places() -> None:
    cfg = tiny(**robust(GRID))
    grid = scenarios.validation_grid(cfg)
    assert [s.kind for s in grid] == ["push forward", "push backward"] * 3 + ["floor step"] * 2
    times = [0.5 + 2.5 / 6, 0.5 + 2.5 / 2, 0.5 + 2.5 * 5 / 6]  # the middles of the window's thirds
    assert [s.push_time for s in grid[:6]] == pytest.approx([t for t in times for _ in (0, 1)])
    assert [s.push_impulse for s in grid[:6]] == [0.04, -0.04] * 3
    assert [s.floor_step_ahead for s in grid[6:]] == pytest.approx([0.2, 0.4])  # between the suite's 0.3
    assert all(s.floor_step == 0.005 and s.push_impulse == 0.0 for s in grid[6:])
    # nothing else perturbed: every other quantity at scenarios.NOMINAL's value
    for s in grid:
        rest = {k: v for k, v in scenarios.NOMINAL.items() if k not in ("push_impulse", "floor_step")}
        assert {k: getattr(s, k) for k in rest} == rest
    # the validation's episodes: the run's own and the fresh ones, then the grid
    drawn = scenarios.scenarios(cfg, validation.validation_episodes(cfg))
    assert validation.validation_scenarios(cfg) == drawn + grid and len(drawn) == 4
    assert scenarios.validation_grid(tiny(**robust(VALIDATED))) == []


def test_over_the_default_window_no_grid_push_is_at_the_suite_s_times() -> None:
    for n in range(1, 65):
        times = scenarios.offset_grid(0.5, 3.0, n)
        assert np.min(np.abs(times[:, None] - np.array([1.0, 2.0]))) > 1e-3
    for n in range(2, 65, 2):
        assert np.min(np.abs(scenarios.offset_grid(*scenarios.FLOOR_STEP_AHEAD, n) - 0.3)) > 1e-3


def test_a_run_validated_over_a_grid_counts_it_and_keeps_the_front(
    validated_run: Path, tmp_path: Path
) -> None:
    cfg = tiny(**robust(GRID))
    run(cfg, tmp_path / "g", workers=2)
    summary = json.loads((tmp_path / "g" / "summary.json").read_text())
    record = summary["validation"]
    assert record["episodes"] == {
        "nominal": 1,
        "evolved_on": 1,
        "fresh": 3,
        "grid_pushes": 6,
        "grid_steps": 2,
    }
    members = record["members"]
    assert all(0 <= m["kept"] <= m["walked"] <= 13 for m in members)
    chosen = validation.choose([m["walked"] for m in members], [m["mean_distance"] for m in members])
    assert individual_id(summary["preferred"]) == members[chosen]["robot"]
    # the grid's counts, episode by episode: those of the validation without it, plus the grid's
    bits = Blueprint(cfg).chromosomes(summary["front"])
    _, on_grid = scenarios.episodes(cfg, plan.NOMINAL, bits, 1, scenarios.validation_grid(cfg))
    plain = validation.validate(
        tiny(**robust({**GRID, "validation_pushes": 0, "validation_steps": 0})), bits, 1
    )
    walked_on_grid = np.sum([validation.walked(r) for r in on_grid], axis=0)
    assert [m["walked"] for m in members] == (plain["walked"] + walked_on_grid).tolist()
    # the grid acts on the choice alone: the same front as without it
    without = tiny(**robust({**GRID, "validation_pushes": 0, "validation_steps": 0}))
    run(without, tmp_path / "w", workers=1)
    assert json.loads((tmp_path / "w" / "summary.json").read_text())["front"] == summary["front"]
    assert (
        "grid_pushes"
        not in json.loads((tmp_path / "w" / "summary.json").read_text())["validation"]["episodes"]
    )
    assert record["grid_push"] == 0.04
    table = html._front_table(load(tmp_path / "g"))
    assert "6 pushes of 0.04 N·s over the push window and 2 floor-step places" in table
    pushes_only = load(tmp_path / "g")
    assert pushes_only.summary is not None
    pushes_only.summary["validation"]["episodes"]["grid_steps"] = 0  # the text names what the grid holds
    table = html._front_table(pushes_only)
    assert "6 pushes of 0.04 N·s over the push window (choice.rule" in table and "floor-step" not in table
    # the grid's own push: the same draws, its pushes of validation_push
    harder = tiny(**robust({**GRID, "validation_push": 0.06}))
    drawn = scenarios.scenarios(cfg, validation.validation_episodes(cfg))
    assert scenarios.scenarios(harder, validation.validation_episodes(harder)) == drawn
    assert [s.push_impulse for s in scenarios.validation_grid(harder)[:6]] == [
        0.06,
        -0.06,
    ] * 3


def test_the_grid_s_keys_are_refused_where_they_cannot_act() -> None:
    quick = {"episodes": 1, "floor_step": 0.005}
    with pytest.raises(ConfigError, match=r"choice\.pushes = 4 acts on the validated choice only"):
        config_mod.load(preset="quick", overrides=robust({**quick, "validation_pushes": 4}))
    with pytest.raises(ConfigError, match=r"choice\.pushes = 4 needs a push.*robustness\.ranges\.push"):
        config_mod.load(preset="quick", overrides=robust({**GRID, "validation_pushes": 4, "push": 0.0}))
    lone = {**GRID, "validation_pushes": 0, "validation_push": 0.05}
    with pytest.raises(ConfigError, match=r"choice\.push = 0\.05 is the grid's push"):
        config_mod.load(preset="quick", overrides=robust(lone))
    only_grid = {**GRID, "validation_pushes": 4, "push": 0.0, "validation_push": 0.05}
    assert config_mod.load(preset="quick", overrides=robust(only_grid)).grid_push == 0.05
    with pytest.raises(ConfigError, match=r"choice\.steps = 2 needs a floor step"):
        config_mod.load(preset="quick", overrides=robust({**GRID, "floor_step": 0.0}))
    with pytest.raises(ConfigError, match=r"choice\.steps = 3 must be even.*0\.3 m ahead"):
        config_mod.load(preset="quick", overrides=robust({**GRID, "validation_steps": 3}))
    with pytest.raises(ConfigError, match=r"choice\.pushes = 65 is out of range"):
        config_mod.load(preset="quick", overrides=robust({**GRID, "validation_pushes": 65}))
    validated = config_mod.load(preset="quick", overrides=robust(VALIDATED))
    zero = config_mod.load(
        preset="quick", overrides=robust({**VALIDATED, "validation_pushes": 0, "validation_steps": 0})
    )
    gridded = config_mod.load(preset="quick", overrides=robust(GRID))
    assert run_id(validated) == run_id(zero)
    assert run_id(gridded) != run_id(
        config_mod.load(preset="quick", overrides=robust({**GRID, "validation_steps": 4}))
    )
