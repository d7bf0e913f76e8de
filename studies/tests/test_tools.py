"""The scripts: phase2_again.py (phase 2 again from a run's phase 1, replayed or from a checkpoint at
its end, is the phase 2 of the run with the other setting, bit for bit: studies/LOG.md, the
oscillator at the paper's budget),
touch_check.py (the episode with the touch rule at every physics step), validated_preferred.py
(a finished run's validated choice), walk_rates.py (episodes walked, evolved on and fresh),
perturbation_scan.py (the suite's push at every time of a grid or every phase of the robot's step, its
floor step at every place),
front_robustness.py (the suite over a run's final front) and front_push_grid.py (a front under the
full push at every time of a grid and the floor step at every place, in one batch),
foot_drag.py (a front's foot drag beside the floor step at every place) and choice_rules.py (four
validated choices from one validation of the final population), timestep_table.py (issue 59's
integrator table from a sweep's suites), headline_table.py (docs/results.md's headline table from
a sweep's summaries and suites) and shank_fronts.py (a front's shanks against f_movability and the
timestep)."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import sqlite3
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from bipedevo import config, genome
from bipedevo.evaluation import plan, scenarios
from bipedevo.evaluation.evaluators import LocalEvaluator
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import validation
from bipedevo.evolution.two_phase import Evolution
from bipedevo.interop.robot import EXAMPLE_WALKER, load_robot
from bipedevo.runner import run
from bipedevo.store import RunStore, StoreError

ROOT = Path(__file__).resolve().parents[2]
# the walker that shipped as `example` before the presets selected on two timesteps (tests/helpers.py)
SOFT_FLOOR_WALKER = ROOT / "tests" / "data" / "soft-floor-walker"
TOOLS = ROOT / "studies" / "tools"
SMALL = {
    "phase1": {"population": 12, "generations": 4, "elites": 2},
    "phase2": {"population": 12, "generations": 3, "seeds_from_phase1": 4},
    "evaluator": {"workers": 1},
}
PHASE2 = (
    "SELECT generation, idx, genome, distance, efficiency, movability, step_lengths FROM individuals"
    " WHERE phase = 2 ORDER BY generation, idx"
)


def _phase2_rows(run_dir: Path) -> list[tuple[object, ...]]:
    con = sqlite3.connect(run_dir / "run.sqlite")
    try:
        return con.execute(PHASE2).fetchall()
    finally:
        con.close()


def _again(source: Path, out: Path, *keys: str) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, str(TOOLS / "phase2_again.py"), str(source), str(out), *keys]
    return subprocess.run(command, capture_output=True, text=True, check=False)


@pytest.fixture(scope="module")
def absolute_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    cfg = config.load(preset="quick-oscillator", overrides={**SMALL, "sim": {"step_length": "absolute"}})
    out = tmp_path_factory.mktemp("runs") / "absolute"
    run(cfg, out)
    return out


def test_phase2_again_with_another_phase2_setting_is_the_run_made_with_it(
    absolute_run: Path, tmp_path: Path
) -> None:
    # phase2.mutation_rate changes phase 2 whatever the robots do (these small runs' robots take no
    # step, so signed and absolute lengths would score them alike)
    changed = {
        **SMALL,
        "sim": {"step_length": "absolute"},
        "phase2": {**SMALL["phase2"], "mutation_rate": 0.2},
    }
    run(config.load(preset="quick-oscillator", overrides=changed), tmp_path / "made")
    done = _again(absolute_run, tmp_path / "again", "phase2.mutation_rate=0.2")
    assert done.returncode == 0, done.stderr
    assert "phase 1 replayed" in done.stdout
    rows = _phase2_rows(tmp_path / "again")
    assert len(rows) == 12 * 3 and rows == _phase2_rows(tmp_path / "made")
    assert rows != _phase2_rows(absolute_run)  # the setting did change phase 2
    lineage = RunStore(tmp_path / "again", readonly=True).stored_lineage()  # read only, left to gc
    assert lineage is not None and lineage["parent_dir"] == str(absolute_run)
    assert (lineage["phase1_from"], lineage["phase2_stream"]) == ("rows", "own")
    assert lineage["keys"] == ["phase2.mutation_rate=0.2"]
    assert RunStore(tmp_path / "made", readonly=True).stored_lineage() is None  # made whole


def test_a_phase1_that_is_not_the_runs_own_is_refused(absolute_run: Path, tmp_path: Path) -> None:
    copy = tmp_path / "edited"
    copy.mkdir()
    for name in ("config.toml", "run.sqlite"):
        (copy / name).write_bytes((absolute_run / name).read_bytes())
    con = sqlite3.connect(copy / "run.sqlite")
    con.execute(
        "UPDATE individuals SET distance = distance + 1 WHERE phase = 1 AND generation = 1 AND idx = 5"
    )
    con.commit()
    con.close()
    done = _again(copy, tmp_path / "again", 'sim.step_length="signed"')
    assert done.returncode != 0 and "differs from the stored one" in done.stderr
    assert not (tmp_path / "again").exists()


def test_phase2_again_from_a_checkpoint_at_phase_1_s_end_is_the_whole_run_s_phase_2(tmp_path: Path) -> None:
    # the curriculum evaluates phase 1's elites again each generation, which the replay cannot
    # follow: a probe stopped after phase 1 gives phase 2 its checkpoint instead
    robust = {"plan": "curriculum-v1", "episodes": 2, "ranges": {"floor_step": 0.005, "push": 0.07}}
    short = {**SMALL, "sim": {"episode_seconds": 1.0}}
    whole = {**short, "robustness": robust}
    run(config.load(preset="quick", overrides=whole), tmp_path / "whole")
    probe_cfg = config.load(
        preset="quick", overrides={**whole, "phase2": {**SMALL["phase2"], "generations": 1}}
    )
    store = RunStore(tmp_path / "probe")
    store.create(probe_cfg)
    evolution = Evolution(probe_cfg, LocalEvaluator(probe_cfg), store)
    state = evolution.start()
    while state.generation + 1 < probe_cfg.phase1.generations:
        state = evolution.step(state)  # stopped, as a killed run, before phase 2's first generation
    store.close()
    # and a run of phase 1 only, which finishes there
    run(
        config.load(preset="quick", overrides={**whole, "phase2": {**SMALL["phase2"], "generations": 0}}),
        tmp_path / "phase1-only",
    )
    for probe in ("probe", "phase1-only"):
        done = _again(
            tmp_path / probe, tmp_path / f"again-{probe}", "phase2.generations=3", "--from-checkpoint"
        )
        assert done.returncode == 0, done.stderr
        assert "from the checkpoint" in done.stdout
        rows = _phase2_rows(tmp_path / f"again-{probe}")
        assert len(rows) == 12 * 3 and rows == _phase2_rows(tmp_path / "whole")
    # with a fresh stream besides: the same seeds from phase 1's last population, other random
    # chromosomes beside them and another phase 2
    fresh = _again(
        tmp_path / "phase1-only",
        tmp_path / "again-fresh",
        "phase2.generations=3",
        "--from-checkpoint",
        "--fresh-stream",
    )
    assert fresh.returncode == 0, fresh.stderr
    assert "phase 2's stream afresh" in fresh.stdout
    fresh_rows, whole_rows = _phase2_rows(tmp_path / "again-fresh"), _phase2_rows(tmp_path / "whole")
    seeded = SMALL["phase2"]["seeds_from_phase1"]
    genomes = [[r[2] for r in rows if r[0] == 0] for rows in (fresh_rows, whole_rows)]
    assert genomes[0][:seeded] == genomes[1][:seeded]
    assert not set(genomes[0][seeded:]) & set(genomes[1][seeded:])
    assert len(fresh_rows) == len(whole_rows) and fresh_rows != whole_rows
    # its phase 1 is the source's: foot_drag.py says so rather than count no walkers
    drag = _script("foot_drag").foot_drag_of_run(tmp_path / "again-probe", 1)
    assert drag["phase1_in_run"] is False and drag["phase1_walkers"] == 0
    # the replay refuses the redrawn run by name, and a checkpoint that is not at phase 1's end
    replayed = _again(tmp_path / "whole", tmp_path / "replayed", "phase2.generations=2")
    assert replayed.returncode != 0 and "cannot follow" in replayed.stderr
    late = _again(tmp_path / "whole", tmp_path / "late", "phase2.generations=2", "--from-checkpoint")
    assert late.returncode != 0 and "not at the end of phase 1" in late.stderr
    assert not (tmp_path / "replayed").exists() and not (tmp_path / "late").exists()


def test_phase2_again_says_what_is_missing_instead_of_a_traceback(tmp_path: Path) -> None:
    script = str(TOOLS / "phase2_again.py")
    helped = subprocess.run([sys.executable, script, "--help"], capture_output=True, text=True, check=False)
    assert helped.returncode == 0 and "--from-checkpoint takes phase 1's last population" in helped.stdout
    bare = subprocess.run([sys.executable, script], capture_output=True, text=True, check=False)
    assert bare.returncode == 2 and "the following arguments are required: run_dir, out_dir\n" in bare.stderr
    typo = _again(tmp_path / "a", tmp_path / "b", "--from-chekpoint")
    assert typo.returncode == 2 and "unrecognized arguments: --from-chekpoint" in typo.stderr
    both = _again(tmp_path / "a", tmp_path / "b", "--fresh-stream", "--from-checkpoint")
    assert both.returncode == 1 and "cannot read config file" in both.stderr  # the flags go together
    source = tmp_path / "a"
    source.mkdir()
    (source / "config.toml").write_text(config.dumps(config.load(preset="quick")))
    unknown = _again(source, tmp_path / "b", "phase2.mutation_rat=0.02")
    assert unknown.returncode == 1 and "unknown config key 'phase2.mutation_rat'" in unknown.stderr
    out_of_range = _again(source, tmp_path / "b", "phase2.mutation_rate=2")
    assert out_of_range.returncode == 1 and "phase2.mutation_rate" in out_of_range.stderr
    errors = bare.stderr + typo.stderr + both.stderr + unknown.stderr + out_of_range.stderr
    assert "Traceback" not in errors and not (tmp_path / "b").exists()


def test_touch_check_runs_the_episode_with_each_check_at_three_timesteps() -> None:
    command = [sys.executable, str(TOOLS / "touch_check.py"), str(SOFT_FLOOR_WALKER), "--json"]
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    (robot,) = json.loads(done.stdout)
    rows = {(r["touch_check"], r["timestep_divisor"]): r for r in robot["episodes"]}
    assert len(rows) == 6
    for check in ("control_step", "physics_step"):
        # the soft-floor walker that shipped before: its whole walk at 1 ms and 0.5 ms, and at 0.25 ms the
        # shank that touches at its first landing, whichever check sees it
        assert rows[check, 1]["steps"] == rows[check, 2]["steps"] == 23
        assert rows[check, 4]["status"] == "fell" and rows[check, 4]["end_time_s"] == pytest.approx(0.075)


def test_validated_preferred_chooses_as_a_validated_run_does(tmp_path: Path) -> None:
    short = {**SMALL, "sim": {"episode_seconds": 1.0}}
    plain = config.load(preset="quick", overrides={**short, "robustness": {"episodes": 1}})
    validated = config.load(
        preset="quick",
        overrides={
            **short,
            "robustness": {"episodes": 1},
            "choice": {"rule": "validated", "episodes": 3},
        },
    )
    run(plain, tmp_path / "plain")
    run(validated, tmp_path / "validated")
    command = [sys.executable, str(TOOLS / "validated_preferred.py"), str(tmp_path / "plain")]
    done = subprocess.run([*command, "--episodes", "3", "--json"], capture_output=True, text=True, check=True)
    (row,) = json.loads(done.stdout)
    summary = json.loads((tmp_path / "validated" / "summary.json").read_text())
    assert row["validation"] == summary["validation"]
    pref = summary["preferred"]
    assert row["validated_choice"]["robot"] == f"{pref['phase']}:{pref['generation']}:{pref['idx']}"
    assert row["movability_choice"]["robot"] == summary["validation"]["movability_choice"]
    for choice in ("validated_choice", "movability_choice"):
        assert 0.0 <= row[choice]["worst"] <= row[choice]["score"] <= 1.0
    # on a validated run, whose preferred robot need not head the front (here: made the last
    # member's), the paper's choice is still the front's first
    summary_file = tmp_path / "validated" / "summary.json"
    summary["preferred"] = summary["front"][-1]
    summary_file.write_text(json.dumps(summary))
    again = subprocess.run(
        [*command[:-1], str(tmp_path / "validated"), "--episodes", "3", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    (same,) = json.loads(again.stdout)
    assert same["movability_choice"]["robot"] == row["movability_choice"]["robot"]
    assert same["validated_choice"]["robot"] == row["validated_choice"]["robot"]
    # by the distance kept: the same episodes' counts, the choice the rule makes from them
    by_kept = subprocess.run(
        [*command, "--episodes", "3", "--criterion", "kept", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    (kept,) = json.loads(by_kept.stdout)
    members = kept["validation"]["members"]
    assert kept["validation"]["criterion"] == "kept"
    assert members == row["validation"]["members"]
    chosen = validation.choose(
        [m["walked"] for m in members], [m["mean_distance"] for m in members], [m["kept"] for m in members]
    )
    assert kept["validated_choice"]["robot"] == members[chosen]["robot"]
    # by the weakest share, over the final population: the front's counts first, the same
    # episodes, then the population's other members, each with its weakest perturbation
    widest = subprocess.run(
        [*command, "--episodes", "3", "--criterion", "weakest", "--pool", "population", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    (weakest,) = json.loads(widest.stdout)
    pooled = weakest["validation"]["members"]
    assert weakest["validation"]["pool"] == "population" and len(pooled) > len(members)
    assert [(m["walked"], m["kept"]) for m in pooled[: len(members)]] == [
        (m["walked"], m["kept"]) for m in members
    ]
    assert all(0.0 <= m["weakest"] <= 1.0 for m in pooled)
    chosen = validation.choose(
        [m["walked"] for m in pooled],
        [m["mean_distance"] for m in pooled],
        [m["kept"] for m in pooled],
        weakest=[m["weakest"] for m in pooled],
    )
    assert weakest["validated_choice"]["robot"] == pooled[chosen]["robot"]
    # a grid: the pushes count beside the drawn episodes; floor-step places on a run without a
    # floor step are refused by the config's own check, with its message
    gridded = subprocess.run(
        [*command, "--episodes", "3", "--pushes", "2", "--json"], capture_output=True, text=True, check=True
    )
    (grid,) = json.loads(gridded.stdout)
    assert grid["validation"]["episodes"] == {
        **row["validation"]["episodes"],
        "grid_pushes": 4,
        "grid_steps": 0,
    }
    assert all(
        g["walked"] >= m["walked"] for g, m in zip(grid["validation"]["members"], members, strict=True)
    )
    refused = subprocess.run([*command, "--steps", "2", "--json"], capture_output=True, text=True)
    assert refused.returncode != 0 and "choice.steps = 2 needs a floor step" in refused.stderr


def _script(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, TOOLS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_choice_rules_make_the_choices_a_run_and_validated_preferred_make(tmp_path: Path) -> None:
    script = _script("choice_rules")
    rules = {
        "robustness": {"plan": "drawn-v1", "episodes": 1, "ranges": {"floor_step": 0.005, "push": 0.04}},
        "choice": {
            "rule": "validated",
            "episodes": 2,
            "pushes": 2,
            "steps": 2,
            "push": 0.04,
            "criterion": "weakest",
            "pool": "population",
        },
    }
    cfg = config.load(preset="quick", overrides={**SMALL, "sim": {"episode_seconds": 1.0}, **rules})
    run(cfg, tmp_path / "r")
    row = script.choice_rules(tmp_path / "r", 2, 2, 2, 0.04, 1)
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    record = summary["validation"]
    assert row["pool"] == len(record["members"]) and row["front"] == len(summary["front"])
    # the run's own choice is the weakest share's over the population
    preferred = (
        f"{summary['preferred']['phase']}:{summary['preferred']['generation']}:{summary['preferred']['idx']}"
    )
    assert row["chosen"]["weakest/population"] == preferred
    # the other three from the run's recorded counts, by validation.choose
    members, n = record["members"], row["front"]
    for rule, (upto, weakest) in {
        "kept/front": (n, False),
        "weakest/front": (n, True),
        "kept/population": (len(members), False),
    }.items():
        ms = members[:upto]
        j = validation.choose(
            [m["walked"] for m in ms],
            [m["mean_distance"] for m in ms],
            [m["kept"] for m in ms],
            weakest=[m["weakest"] for m in ms] if weakest else None,
        )
        assert row["chosen"][rule] == ms[j]["robot"], rule
    by_robot = {m["robot"]: m for m in members}
    for robot, r in row["robots"].items():
        assert r["kept"] == by_robot[robot]["kept"] and r["weakest"] == by_robot[robot]["weakest"]
        assert min(r["shares"].values()) >= r["weakest"]  # the weakest is the least of every kind
        assert 0.0 <= r["worst"] <= r["score"] <= 1.0
    assert 0 <= row["pool_walkers"] <= row["pool"]


def test_walk_rates_split_the_validation_count_into_evolved_on_and_fresh() -> None:
    # the soft-floor walker (23 steps, 2.04 m) under the curriculum's phase 2: two one-factor
    # episodes and six pushes it "evolved on", six fresh one-factor episodes
    robot = load_robot(SOFT_FLOOR_WALKER)
    rb = config.RobustnessConfig(
        plan="curriculum-v1", episodes=2, ranges=config.PerturbationRanges(floor_step=0.005, push=0.07)
    )
    choice = dataclasses.replace(robot.config.choice, episodes=6)
    cfg = dataclasses.replace(robot.config, robustness=rb, choice=choice)
    bits = genome.from_hex(robot.doc["genome"], Blueprint(cfg).layout.total_bits)[None, :]
    (row,) = _script("walk_rates").rates(cfg, bits, 6, 1)
    expected = validation.validate(cfg, bits, 1)["walked"][0]
    assert row["evolved_on"]["episodes"] == 9 and row["fresh"]["episodes"] == 6
    assert row["evolved_on"]["walked"] + row["fresh"]["walked"] == expected
    assert row["evolved_on"]["walked"] >= 1  # its nominal episode at least
    # the fresh episodes are the cycle's 2..7 (push backward, link masses, ..., delay); a delay
    # ends the walker's gait at once (docs/robustness.md)
    split = row["by_perturbation"]
    assert list(split) == scenarios.factors(cfg, plan.final(cfg))[2:8]
    assert all(v["episodes"] == 1 for v in split.values())
    assert split["delay"]["walked"] == 0


def test_walk_rates_count_a_drawn_run_s_episodes_as_evolved_on() -> None:
    robot = load_robot(EXAMPLE_WALKER)
    rb = config.RobustnessConfig(plan="drawn-v1", episodes=2)
    choice = dataclasses.replace(robot.config.choice, episodes=3)
    cfg = dataclasses.replace(robot.config, robustness=rb, choice=choice)
    bits = genome.from_hex(robot.doc["genome"], Blueprint(cfg).layout.total_bits)[None, :]
    (row,) = _script("walk_rates").rates(cfg, bits, 3, 1)
    assert row["evolved_on"]["episodes"] == 3 and row["fresh"]["episodes"] == 3
    assert (
        row["evolved_on"]["walked"] + row["fresh"]["walked"] == validation.validate(cfg, bits, 1)["walked"][0]
    )
    # drawn episodes: each drawn quantity's walk rate in the lower and the upper half of its values
    split = row["by_perturbation"]
    assert split and all(0.0 <= v["lower_half"] <= 1.0 for v in split.values())


def test_a_push_scan_at_the_suites_times_is_the_suites_push_rows() -> None:
    from bipedevo.assess.robustness import assess

    robot = load_robot(EXAMPLE_WALKER)
    found = _script("perturbation_scan").scan(robot, [0.05, -0.05], np.array([1.0, 2.0]))
    suite = {p["name"]: p["distance_kept"] for p in assess(robot)["perturbations"]}
    for impulse, direction in (("+0.05", "forward"), ("-0.05", "backward")):
        assert found["kept"][impulse] == [suite[f"push {direction} 0.05 N·s at {t} s"] for t in (1, 2)]
    assert found["times"] == [1.0, 2.0] and found["nominal_distance"] > 1.5  # the 2.04 m walker


def test_the_shifted_share_counts_the_shifts_at_which_every_push_is_kept() -> None:
    share = _script("perturbation_scan").shifted_share
    times = [0.5, 1.0, 1.5, 2.0, 2.5]  # d = -0.5, 0, 0.5 put both 1 s and 2 s on the grid
    # forward fails only at 2.5 s (d = 0.5); backward fails only at 1.0 s (d = 0)
    kept = {"+0.05": [1.0, 1.0, 1.0, 1.0, 0.2], "-0.05": [1.0, 0.4, 1.0, 1.0, 1.0]}
    assert share(times, kept) == pytest.approx(1 / 3)
    assert share(times, {"+0.05": [1.0] * 5}) == 1.0
    assert share([0.0, 0.1], {"+0.05": [1.0, 1.0]}) is None  # no shift puts 1 s and 2 s on it


def test_a_phase_scan_pushes_after_a_touchdown_and_moves_with_the_phase() -> None:
    from bipedevo.assess.robustness import Perturbation, run_perturbed

    robot = load_robot(EXAMPLE_WALKER)
    phases = np.array([0.0, 0.5])
    found = _script("perturbation_scan").phase_scan(robot, [0.05], np.array([1.0]), phases)
    assert found["phases"] == [0.0, 0.5] and found["times"] == [1.0]
    by_hand = [
        run_perturbed(robot, Perturbation("p", push=(1.0, 0.05), push_phase=float(f))).distance[0]
        for f in phases
    ]
    nominal = found["nominal_distance"]
    assert found["kept"]["+0.05"] == [[min(1.0, float(d) / nominal)] for d in by_hand]
    # by the step, not the clock: the push at phase 0 is not the suite's push at 1 s
    clock = run_perturbed(robot, Perturbation("p", push=(1.0, 0.05))).distance[0]
    assert by_hand[0] != clock and by_hand[0] != by_hand[1]


def test_a_step_scan_at_the_suites_place_is_the_suites_floor_step_row() -> None:
    from bipedevo.assess.robustness import STEP_AHEAD, assess

    robot = load_robot(EXAMPLE_WALKER)
    found = _script("perturbation_scan").step_scan(robot, np.array([0.1, STEP_AHEAD]))
    suite = {p["name"]: p["distance_kept"] for p in assess(robot)["perturbations"]}
    assert found["kept"]["floor step"][1] == suite["a 5 mm step in the floor"]
    assert found["aheads"] == [0.1, STEP_AHEAD] and found["nominal_distance"] > 1.5
    assert all(0.0 <= k <= 1.0 for k in found["kept"]["floor step"])


def test_front_robustness_is_the_suite_of_each_front_member(tmp_path: Path) -> None:
    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import from_run

    cfg = config.load(preset="quick", overrides={**SMALL, "sim": {"episode_seconds": 1.0}})
    run(cfg, tmp_path / "r")
    script = _script("front_robustness")
    every = script.front_robustness(tmp_path / "r", every_member=True)
    front = json.loads((tmp_path / "r" / "summary.json").read_text())["front"]
    assert every["front"] == every["assessed"] == len(front) >= 1
    first = every["members"][0]
    suite = assess(from_run(tmp_path / "r", first["robot"]))
    assert first["below_half"] == [p["name"] for p in suite["perturbations"] if p["distance_kept"] < 0.5]
    assert every["fewest_below_half"] == min(len(m["below_half"]) for m in every["members"])
    assert every["none_below_half"] == [m["robot"] for m in every["members"] if not m["below_half"]]
    walkers = script.front_robustness(tmp_path / "r", every_member=False)
    # the whole nominal episode with at least 4 steps, counted here by hand
    assert walkers["assessed"] == sum(m["status"] == "time_limit" and m["n_steps"] >= 4 for m in front)


def test_a_front_grid_at_the_suites_times_and_place_is_the_suites_rows() -> None:
    from bipedevo.assess.robustness import STEP_AHEAD, assess

    script = _script("front_push_grid")
    robot = load_robot(EXAMPLE_WALKER)
    bits = genome.from_hex(robot.doc["genome"], Blueprint(robot.config).layout.total_bits)[None, :]
    these = scenarios.grid_scenarios(0.05, np.array([1.0, 2.0]), 0.005, np.array([STEP_AHEAD]))
    assert [s.kind for s in these] == ["push forward", "push backward"] * 2 + ["floor step"]
    base, whole, kept = script.kept_on_grid(robot.config, bits, these, 1)
    suite = {p["name"]: p["distance_kept"] for p in assess(robot)["perturbations"]}
    names = [f"push {d} 0.05 N·s at {t} s" for t in (1, 2) for d in ("forward", "backward")]
    assert kept[:, 0].tolist() == [suite[n] for n in [*names, "a 5 mm step in the floor"]]
    assert bool(whole[0]) and base[0] > 1.5  # the 2.04 m walker, 23 steps


def test_the_front_grid_is_offset_from_the_suites_times() -> None:
    grid = scenarios.offset_grid(0.5, 3.0, 20)
    assert grid[0] == pytest.approx(0.5625) and grid[-1] == pytest.approx(2.9375)
    assert np.min(np.abs(grid[:, None] - np.array([1.0, 2.0]))) == pytest.approx(0.0625)


def test_foot_drag_at_the_suites_place_is_the_suites_floor_step_row(tmp_path: Path) -> None:
    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import from_run

    script = _script("foot_drag")
    robot = load_robot(SOFT_FLOOR_WALKER)  # the walker of studies/LOG.md's "Feet that drag"
    drag, nominal = script.drag_of(robot)
    assert drag == pytest.approx(0.447, abs=0.005)
    # one place of the offset grid is the middle of 0.1-0.5 m: the suite's own 0.3 m
    suite = {p["name"]: p["distance_kept"] for p in assess(robot)["perturbations"]}
    assert script.places_kept(robot, nominal, 1) == int(suite["a 5 mm step in the floor"] >= 0.5)
    assert 0 <= script.places_kept(robot, nominal, 4) <= 4
    # its swings: 22 of at least 100 ms (a step's), each 17-19 cm forward, its foot 6-10 mm up at
    # most: one or two millimetres above the suite's step (which it passes at 94 % of its places,
    # studies/LOG.md, "Feet that drag")
    found = script.flights(robot)
    assert [f["time"] for f in found] == sorted(f["time"] for f in found)
    swings = [f for f in found if f["duration"] >= robot.sim.detection.min_swing_time - 1e-9]
    assert len(swings) == 22
    assert all(0.17 < f["forward"] < 0.19 and 0.006 < f["peak"] < 0.010 for f in swings)
    cfg = config.load(preset="quick", overrides={**SMALL, "sim": {"episode_seconds": 1.0}})
    run(cfg, tmp_path / "r")
    result = script.foot_drag_of_run(tmp_path / "r", 2)
    front = json.loads((tmp_path / "r" / "summary.json").read_text())["front"]
    assert len(result["front_walkers"]) == sum(
        m["status"] == "time_limit" and m["n_steps"] >= 4 for m in front
    )
    rows = sqlite3.connect(tmp_path / "r" / "run.sqlite").execute(
        "SELECT DISTINCT genome FROM individuals WHERE phase = 1 AND generation = 3 "
        "AND status = 'time_limit' AND n_steps >= 4"
    )
    distinct = len(rows.fetchall())
    assert result["phase1_walkers"] == distinct
    assert result["phase1_in_run"]
    of_phase1 = script.phase1_of_run(tmp_path / "r", 2, 2)
    assert of_phase1["walkers_in_all"] == distinct
    farthest = of_phase1["phase1_walkers"]
    assert len(farthest) == min(2, distinct) and all(m["robot"].startswith("1:3:") for m in farthest)
    assert [m["foot_drag"] for m in farthest] == [
        script.drag_of(from_run(tmp_path / "r", m["robot"]))[0] for m in farthest
    ]
    with pytest.raises(StoreError, match="holds no run history"):  # a run not there: named, not sqlite's
        script.phase1_of_run(tmp_path / "not-a-run", 2, 2)


def test_the_touch_threshold_at_zero_is_the_robot_s_own_suite_and_a_network_is_refused(
    absolute_run: Path,
) -> None:
    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import from_run

    script = _script("touch_threshold")
    robot = from_run(absolute_run)
    assert robot.config.controller.oscillator.phase_reset  # the quick-oscillator preset's
    own = assess(robot)
    assert assess(script.with_threshold(robot, 0.0)) == own  # 0 is every run's: the same episodes
    raised = script.with_threshold(robot, 0.05)
    assert raised.controller.cfg.touch_threshold == 0.05 and robot.controller.cfg.touch_threshold == 0.0
    row = script.compare(robot, 0.05, 2)
    assert row["evolved"]["score"] == own["score"] and len(row["threshold 0.05"]["noise_kept"]) == 2
    with pytest.raises(SystemExit, match="touch threshold belongs to the oscillator"):
        script.with_threshold(load_robot(EXAMPLE_WALKER), 0.05)


def test_the_timestep_table_reads_a_suite_s_halves_under_its_three_rules(
    absolute_run: Path, tmp_path: Path
) -> None:
    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import from_run

    script = _script("timestep_table")
    result = assess(from_run(absolute_run))
    (tmp_path / "robustness-0.json").write_text(json.dumps(result), "utf-8")
    halves = {p["name"]: p for p in result["perturbations"]}
    fell = json.loads(json.dumps(result))
    for p in fell["perturbations"]:  # seed 10 keeps its distance and loses one step in ten at 1/4
        p.update(distance_kept=0.95, steps_kept=0.9 if p["name"] == "timestep 1/4" else 1.0)
    (tmp_path / "robustness-10.json").write_text(json.dumps(fell), "utf-8")
    rows = script.rows(tmp_path)
    assert [r[0] for r in rows] == ["0", "10"]  # seeds in number order, not text order
    own = [halves["timestep 1/2"], halves["timestep 1/4"]]
    assert rows[0][1].startswith(f"{result['nominal']['steps']}, {result['nominal']['distance']:.2f} m")
    assert rows[0][2].startswith(f"{own[0]['distance_kept']:.2f}, {own[0]['steps_kept']:.2f}")
    assert rows[0][4] == ("yes" if min(p["distance_kept"] for p in own) >= 0.9 else "no")
    assert rows[1][4:] == ["yes", "yes", "no"]


def test_the_headline_table_reads_a_sweep_s_summaries_and_suites(absolute_run: Path, tmp_path: Path) -> None:
    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import from_run

    script = _script("headline_table")
    suite = assess(from_run(absolute_run))
    summary = json.loads((absolute_run / "summary.json").read_text("utf-8"))
    for seed, steps_kept in ((0, None), (3, 0.95), (12, 0.85)):
        (tmp_path / f"seed-{seed}").mkdir()
        s, r = json.loads(json.dumps(summary)), json.loads(json.dumps(suite))
        if steps_kept is not None:  # a walker of 20 steps and 2.4 m over the whole 4 s, made up
            s["robustness"]["nominal_distance"] = 2.4
            r["nominal"].update(steps=20, distance=2.4, status="time_limit")
            for p in r["perturbations"]:
                p.update(distance_kept=0.97, steps_kept=steps_kept)
        (tmp_path / f"seed-{seed}" / "summary.json").write_text(json.dumps(s), "utf-8")
        (tmp_path / f"robustness-{seed}.json").write_text(json.dumps(r), "utf-8")
    rows = [script.row(tmp_path, seed) for seed in script._seeds(tmp_path)]
    assert [r["seed"] for r in rows] == [0, 3, 12]  # in number order
    pref = summary["preferred"]
    assert rows[0]["efficiency"] == pref["efficiency"] and rows[0]["shank"] == pref["shank_length"]
    assert rows[0]["distance"] == summary["robustness"]["nominal_distance"]  # its own episode's
    assert rows[0]["robustness"] == suite["score"]
    assert rows[0]["walks"] is (suite["nominal"]["steps"] >= 8 and suite["nominal"]["distance"] >= 1)
    assert rows[1]["speed"] == pytest.approx(2.4 / pref["sim_time"])
    assert [(r["walks"], r["keeps"]) for r in rows[1:]] == [(True, True), (True, False)]
    (tmp_path / "robustness-12.json").write_text("{", "utf-8")
    with pytest.raises(SystemExit, match=r"robustness-12\.json: not JSON"):
        script.row(tmp_path, 12)


def test_shank_fronts_read_a_front_s_walkers_and_rerun_them_at_the_halves(
    absolute_run: Path, tmp_path: Path
) -> None:
    import shutil

    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import from_run
    from bipedevo.store import individual_id

    script = _script("shank_fronts")
    copy = tmp_path / "run"
    shutil.copytree(absolute_run, copy)
    summary = json.loads((copy / "summary.json").read_text("utf-8"))
    walker = {"status": "time_limit", "n_steps": 20, "distance": 2.0}
    summary["front"] = [  # three walkers, the shorter the more regular, and one that falls
        {**walker, "shank_length": 0.05, "movability": 3.0},
        {**walker, "shank_length": 0.10, "movability": 2.5, "n_steps": 18},
        {**walker, "shank_length": 0.20, "movability": 1.0, "n_steps": 12},
        {**walker, "shank_length": 0.30, "movability": 9.0, "status": "fell"},
    ]
    (copy / "summary.json").write_text(json.dumps(summary), "utf-8")
    row = script.front_row(copy)
    assert (row["front"], row["walkers"]) == (4, 3)
    assert row["quartiles"][0] == 0.05 and row["quartiles"][2] == 0.10 and row["quartiles"][4] == 0.20
    assert row["preferred"] == summary["preferred"]["shank_length"]
    assert row["rho_movability"] == pytest.approx(np.corrcoef([0.05, 0.1, 0.2], [3.0, 2.5, 1.0])[0, 1])
    assert row["rho_movability"] < -0.9 and row["rho_steps"] < -0.9

    nominal = {"status": "time_limit", "n_steps": 20, "distance": 2.0}
    assert script.kept(nominal, {**nominal, "n_steps": 18, "distance": 1.8}) == {
        "distance_kept": pytest.approx(0.9),
        "steps_kept": pytest.approx(0.9),
    }
    assert script.kept(nominal, {**nominal, "distance": 2.5})["distance_kept"] == 1.0  # capped
    assert script.keeps_walk(nominal, [{**nominal, "n_steps": 18, "distance": 1.8}])
    assert not script.keeps_walk(nominal, [{**nominal, "n_steps": 17}])  # a step too few
    assert not script.keeps_walk(nominal, [{**nominal, "status": "airborne"}])
    bands = script.band_rows(
        [
            {"shank": 0.05, "walks": True, "keeps": True},
            {"shank": 0.059, "walks": True, "keeps": False},
            {"shank": 0.06, "walks": False, "keeps": False},  # not a walker: in no band
            {"shank": 0.30, "walks": True, "keeps": True},
        ]
    )
    assert [(b["walkers"], b["keep"]) for b in bands] == [(2, 1), (0, 0), (0, 0), (1, 1)]

    members = script.timestep_members(absolute_run)  # the run's own front, rerun
    front = json.loads((absolute_run / "summary.json").read_text("utf-8"))["front"]
    assert [m["shank"] for m in members] == [f["shank_length"] for f in front]
    robot = from_run(absolute_run, individual_id(front[0]))
    suite = assess(robot)
    quarter = next(p for p in suite["perturbations"] if p["name"] == "timestep 1/4")
    first = script._episode(robot, 4)  # the suite's own episode at a quarter of the step
    assert first["status"] == quarter["status"]
    own = script._episode(robot, 1)
    assert own["distance"] == suite["nominal"]["distance"] and own["n_steps"] == suite["nominal"]["steps"]
    assert script.kept(own, first) == {k: quarter[k] for k in ("distance_kept", "steps_kept")}
    assert members[0]["walks"] is script.walks(own)
