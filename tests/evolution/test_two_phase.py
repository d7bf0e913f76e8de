from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from bipedevo import genome
from bipedevo.evaluation import plan, scenarios
from bipedevo.evaluation.evaluators import LocalEvaluator
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution import operators
from bipedevo.evolution.two_phase import Evolution, phase2_seeds
from bipedevo.runner import run
from bipedevo.store import RunStore, deterministic_dump
from tests.helpers import tiny


@pytest.fixture(scope="module")
def plain(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    """tiny()'s run and its directory, made once for the tests that only read it."""
    path = tmp_path_factory.mktemp("plain") / "r"
    return run(tiny(), path), path


def _individuals(path: Path, phase: int) -> list[tuple]:
    """A run's individuals rows of one phase: generation, idx, genome and the three objectives."""
    query = (
        "SELECT generation, idx, genome, distance, efficiency, movability FROM individuals "
        "WHERE phase = ? ORDER BY generation, idx"
    )
    return [tuple(r) for r in RunStore(path).query(query, (phase,))]


def test_same_seed_same_run_with_one_or_two_workers(tmp_path: Path) -> None:
    cfg = tiny()
    a = run(cfg, tmp_path / "a", workers=1)
    b = run(cfg, tmp_path / "b", workers=2)
    assert a == b
    assert deterministic_dump(tmp_path / "a") == deterministic_dump(tmp_path / "b")
    assert (tmp_path / "a" / "summary.json").read_text() == (tmp_path / "b" / "summary.json").read_text()
    other = run(tiny(seed=8), tmp_path / "c", workers=2)
    assert other != a  # the seed matters


def test_the_reported_front_is_the_non_dominated_set_of_the_stored_population(
    plain: tuple[dict, Path],
) -> None:
    summary, path = plain
    store = RunStore(path)
    last = store.query("SELECT MAX(generation) AS g FROM generations WHERE phase = 2")[0]["g"]
    rows = store.query(
        "SELECT d.genome, d.efficiency, d.movability FROM population p JOIN individuals d ON d.phase = 2 "
        "AND d.generation = p.src_generation AND d.idx = p.src_idx WHERE p.phase = 2 AND p.generation = ?",
        (last,),
    )
    objs = np.array([[r["efficiency"], r["movability"]] for r in rows])
    brute = {
        rows[i]["genome"]
        for i in range(len(rows))
        if not any((objs[j] >= objs[i]).all() and (objs[j] > objs[i]).any() for j in range(len(rows)))
    }
    assert {m["genome"] for m in summary["front"]} == brute
    pref = summary["preferred"]
    assert pref["movability"] == max(m["movability"] for m in summary["front"])
    assert json.loads((path / "summary.json").read_text())["preferred"] == pref


def test_phase2_starts_from_the_best_of_phase1(tmp_path: Path) -> None:
    cfg = tiny()
    run(cfg, tmp_path / "r")
    store = RunStore(tmp_path / "r")
    last1 = cfg.phase1.generations - 1
    p1 = store.query(
        "SELECT d.genome, d.distance FROM population p JOIN individuals d ON d.phase = 1 "
        "AND d.generation = p.src_generation AND d.idx = p.src_idx WHERE p.phase = 1 AND p.generation = ? "
        "ORDER BY d.distance DESC, p.slot",
        (last1,),
    )
    best: list[str] = []
    for r in p1:
        if r["genome"] not in best:
            best.append(r["genome"])
    best = best[: cfg.phase2.seeds_from_phase1]
    p2_first = [
        r["genome"]
        for r in store.query("SELECT genome FROM individuals WHERE phase = 2 AND generation = 0 ORDER BY idx")
    ]
    assert p2_first[: len(best)] == best
    assert len(p2_first) == cfg.phase2.population


def test_phase2_seeds_are_the_best_distinct_chromosomes_and_none_for_a_count_of_zero() -> None:
    bits = np.array([[0, 1], [1, 1], [0, 1], [1, 0]], np.uint8)
    distance = np.array([3.0, 1.0, 3.0, 2.0])  # rows 0 and 2 are one chromosome
    assert phase2_seeds(bits, distance, 2) == [0, 3]
    assert phase2_seeds(bits, distance, 10) == [0, 3, 1]
    assert phase2_seeds(bits, distance, 0) == []  # once: every distinct chromosome


def test_phase1_keeps_its_elites_and_improves_monotonically(plain: tuple[dict, Path]) -> None:
    store = RunStore(plain[1])
    best = [
        r["best_distance"]
        for r in store.query("SELECT best_distance FROM generations WHERE phase = 1 ORDER BY generation")
    ]
    assert best == sorted(best)  # with elites the best can only stay or improve
    rows = store.query("SELECT COUNT(*) AS n FROM individuals WHERE phase = 1 AND generation = 1")
    assert rows[0]["n"] == 12 - 2  # elites are carried, not re-evaluated


def test_roulette_wheel_prefers_the_fit(rng: np.random.Generator) -> None:
    from bipedevo.evolution.operators import BitProblem, RouletteWheelSelection, population

    fitness = np.array([0.0, 1.0, 3.0])
    pop = population(np.zeros((3, 4), np.uint8), fitness)
    picks = RouletteWheelSelection().do(BitProblem(4, 1), pop, 6000, 1, to_pop=False, random_state=rng)
    share = np.bincount(picks.ravel(), minlength=3) / picks.size
    np.testing.assert_allclose(share, [0.0, 0.25, 0.75], atol=0.02)


def test_crowding_distance_on_a_hand_made_front() -> None:
    objs = np.array([[0.0, 4.0], [1.0, 3.0], [2.0, 1.0], [4.0, 0.0], [0.5, 0.5]])
    rank, crowd = operators.rank_and_crowding(objs)
    assert rank.tolist() == [0, 0, 0, 0, 1]
    assert np.isinf(crowd[0]) and np.isinf(crowd[3])
    # normalised neighbour gaps, averaged over the two objectives (pymoo's convention):
    # ((2-0)/4 + (4-1)/4) / 2 = 0.625 and ((4-1)/4 + (3-0)/4) / 2 = 0.75
    assert crowd[1] == pytest.approx(0.625)
    assert crowd[2] == pytest.approx(0.75)


def test_a_shortfall_ranks_the_members_short_of_the_distance_behind_the_rest() -> None:
    objs = np.array([[0.0, 4.0], [1.0, 3.0], [4.0, 0.0], [9.0, 9.0], [8.0, 8.0], [0.5, 0.5]])
    short = np.array([0.0, 0.0, 0.0, 0.3, 0.1, 0.0])  # the two best by the objectives are short
    rank, crowd = operators.rank_and_crowding(objs, short)
    assert rank.tolist() == [0, 0, 0, 3, 2, 1]  # the rest first, then the smaller shortfall
    assert crowd[3] == crowd[4] == 0.0
    np.testing.assert_array_equal(crowd[:3], operators.rank_and_crowding(objs[:3])[1])
    assert operators.front(objs, short).tolist() == [0, 1, 2]
    assert operators.front(objs).tolist() == [3]  # without the rule: the paper's front
    keep = operators.survive_phase2(objs, 5, np.random.default_rng(0), short)
    assert sorted(keep.tolist()) == [0, 1, 2, 4, 5]  # the larger shortfall goes first
    # with no member going the distance, the front is the closest
    assert operators.front(objs, np.array([0.2, 0.1, 0.3, 0.1, 0.4, 0.5])).tolist() == [1, 3]


def test_a_tournament_with_a_member_short_of_the_distance_goes_to_the_other() -> None:
    bits = np.array([[1, 1, 1, 1], [0, 0, 0, 0]], np.uint8)
    objs = np.array([[9.0, 9.0], [1.0, 1.0]])  # member 0 dominates, but falls short
    rng = np.random.default_rng(3)
    plain = operators.offspring_phase2(bits, objs, 40, 0.0, rng)
    assert (plain == 1).all()  # the dominating member wins every tournament
    kept = operators.offspring_phase2(bits, objs, 40, 0.0, rng, np.array([0.2, 0.0]))
    assert (kept == 0).all()


def test_min_distance_keeps_phase_2_s_front_to_robots_that_go_it(
    tmp_path: Path, plain: tuple[dict, Path]
) -> None:
    paper, paper_dir = plain
    assert min(m["distance"] for m in paper["front"]) < 0.05  # the paper's front keeps a non-walker
    summary = run(tiny(phase2={"min_distance": 0.05}), tmp_path / "kept")
    assert summary["run"] != paper["run"]
    assert summary["front"] and min(m["distance"] for m in summary["front"]) >= 0.05
    store = RunStore(tmp_path / "kept")
    rows = store.query(
        "SELECT d.genome, d.distance, p.rank FROM population p JOIN individuals d ON d.phase = 2 "
        "AND d.generation = p.src_generation AND d.idx = p.src_idx WHERE p.phase = 2 AND p.generation = 2"
    )
    assert {r["genome"] for r in rows if r["rank"] == 0} == {m["genome"] for m in summary["front"]}
    assert all(r["rank"] > 0 for r in rows if r["distance"] < 0.05)
    # phase 1 is the paper's, row for row
    p1 = "SELECT genome, distance FROM individuals WHERE phase = 1 ORDER BY generation, idx"
    assert store.query(p1) == RunStore(paper_dir).query(p1)
    last_mean = "SELECT mean_distance FROM generations WHERE phase = 2 ORDER BY generation DESC LIMIT 1"
    assert store.query(last_mean)[0][0] > RunStore(paper_dir).query(last_mean)[0][0]


def test_failed_simulations_are_counted(tmp_path: Path) -> None:
    cfg = tiny()
    store = RunStore(tmp_path / "r")
    store.create(cfg)
    evo = Evolution(cfg, LocalEvaluator(cfg), store)
    state = evo.start()
    row = store.query("SELECT failed, evaluations FROM generations")[0]
    assert row["evaluations"] == cfg.phase1.population and row["failed"] >= 0
    assert state.evaluations == cfg.phase1.population


def test_robust_phase_2_only_keeps_the_plain_runs_phase_1_bit_for_bit(tmp_path: Path) -> None:
    robust = {"robustness": {"episodes": 2, "factors": "one"}}
    plain = run(tiny(), tmp_path / "plain")
    run(tiny(**robust), tmp_path / "both")
    phase2_only = run(tiny(robustness={**robust["robustness"], "phase1": False}), tmp_path / "p2")

    def phase1(name: str) -> list[tuple]:
        rows = RunStore(tmp_path / name).query(
            "SELECT generation, idx, genome, distance, efficiency, movability FROM individuals "
            "WHERE phase = 1"
        )
        return [tuple(r) for r in rows]

    assert phase1("p2") == phase1("plain") != phase1("both")
    assert phase2_only["phase1_best"] == plain["phase1_best"]
    # phase 2 starts from the same chromosomes as the plain run and evaluates them perturbed
    start = "SELECT genome, distance FROM individuals WHERE phase = 2 AND generation = 0 ORDER BY idx"
    plain_start, p2_start = (RunStore(tmp_path / n).query(start) for n in ("plain", "p2"))
    assert [r["genome"] for r in plain_start] == [r["genome"] for r in p2_start]
    assert [r["distance"] for r in plain_start] != [r["distance"] for r in p2_start]


def test_phase_1_s_floor_steps_change_phase_1_s_selection_and_keep_its_first_population(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the steps within a few cm: tiny's 1 s robots of a few generations seldom go 10 cm
    monkeypatch.setattr(scenarios, "FLOOR_STEP_AHEAD", (0.01, 0.05))
    robust = {"episodes": 2, "factors": "one", "phase1": False, "floor_step": 0.005}
    p2 = run(tiny(robustness=robust), tmp_path / "p2")
    stepped = run(
        tiny(robustness={**robust, "phase1_floor_steps": 1, "floor_rises": 2}), tmp_path / "stepped"
    )
    query = "SELECT genome, distance FROM individuals WHERE phase = 1 AND generation = 0 ORDER BY idx"
    before, after = (RunStore(tmp_path / n).query(query) for n in ("p2", "stepped"))
    # the same first population, its distance now the mean over the nominal and the stepped episode
    assert [r["genome"] for r in before] == [r["genome"] for r in after]
    assert [r["distance"] for r in before] != [r["distance"] for r in after]
    assert p2["phase1_best"] != stepped["phase1_best"]
    cfg = tiny(robustness={**robust, "phase1_floor_steps": 1, "floor_rises": 2})
    bits = np.array([genome.from_hex(r["genome"], Blueprint(cfg).layout.total_bits) for r in after])
    _, combined = scenarios.simulate(plan.evaluated_in(cfg, 1, 0), bits, 1)
    assert [r["distance"] for r in after] == pytest.approx(combined["distance"].tolist(), rel=1e-12)


# phase 1 on its staircase and, with phase1_push_episodes, the push episodes beside it
PUSHED_STAIRS = {
    "episodes": 2,
    "factors": "one",
    "magnitudes": "bounds",
    "phase1": False,
    "floor_step": 0.005,
    "phase1_floor_steps": 1,
    "push": 0.07,
    "push_window": [0.1, 0.6],  # within tiny's 1 s episodes
}


def test_phase1_push_episodes_change_phase_1_s_selection_by_the_mean_over_its_pushes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(scenarios, "FLOOR_STEP_AHEAD", (0.01, 0.05))  # within tiny's few cm
    stairs = PUSHED_STAIRS
    plain = run(tiny(robustness=stairs), tmp_path / "stairs")
    pushed = run(tiny(robustness={**stairs, "phase1_push_episodes": 2}), tmp_path / "pushed")
    query = "SELECT genome, distance FROM individuals WHERE phase = 1 AND generation = 0 ORDER BY idx"
    before, after = (RunStore(tmp_path / n).query(query) for n in ("stairs", "pushed"))
    assert [r["genome"] for r in before] == [r["genome"] for r in after]  # the same first population
    assert [r["distance"] for r in before] != [r["distance"] for r in after]
    assert plain["phase1_best"] != pushed["phase1_best"]
    # each stored distance the mean over the nominal episode, the floor step and the two pushes
    cfg = tiny(robustness={**stairs, "phase1_push_episodes": 2})
    bits = np.array([genome.from_hex(r["genome"], Blueprint(cfg).layout.total_bits) for r in after])
    nominal, perturbed = scenarios.episodes(plan.evaluated_in(cfg, 1, 0), bits, 1)
    assert [s.kind for s in scenarios.scenarios(plan.evaluated_in(cfg, 1, 0))] == [
        "floor step",
        "push forward",
        "push backward",
    ]
    assert all((e.distance != nominal.distance).any() for e in perturbed[1:])  # the pushes act
    mean = (nominal.distance + sum(e.distance for e in perturbed)) / 4
    assert [r["distance"] for r in after] == pytest.approx(mean.tolist(), rel=1e-9)


def test_phase1_push_from_runs_phase_1_on_its_staircase_alone_until_then_and_on_its_pushes_after(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(scenarios, "FLOOR_STEP_AHEAD", (0.01, 0.05))  # within tiny's few cm
    stairs = {**PUSHED_STAIRS, "redraw": "phase1"}
    pushes = {**stairs, "phase1_push_episodes": 2}
    for name, keys in (("stairs", stairs), ("pushed", pushes), ("later", {**pushes, "phase1_push_from": 2})):
        run(tiny(robustness=keys), tmp_path / name)
    query = "SELECT generation, genome, distance FROM individuals WHERE phase = 1 ORDER BY generation, idx"
    rows = {n: RunStore(tmp_path / n).query(query) for n in ("stairs", "pushed", "later")}

    def by_generation(name: str, generations: range) -> list[tuple[str, float]]:
        return [(r["genome"], r["distance"]) for r in rows[name] if r["generation"] in generations]

    # generations 0 and 1 as the staircase alone, bit for bit; from 2 on the pushes count
    assert by_generation("later", range(2)) == by_generation("stairs", range(2))
    assert by_generation("later", range(2)) != by_generation("pushed", range(2))
    later = tiny(robustness={**pushes, "phase1_push_from": 2})
    at2 = [r for r in rows["later"] if r["generation"] == 2]
    bits = np.array([genome.from_hex(r["genome"], Blueprint(later).layout.total_bits) for r in at2])
    _, combined = scenarios.simulate(plan.evaluated_in(later, 1, 2), bits, 1)
    assert [r["distance"] for r in at2] == pytest.approx(combined["distance"].tolist(), rel=1e-12)
    assert plan.evaluated_in(later, 1, 2).robustness.perturbed_episodes == 3


def test_redraw_phase1_evaluates_phase_1_s_elites_again_and_phase_2_s_parents_not(tmp_path: Path) -> None:
    robust = {"episodes": 2, "factors": "one", "phase1": False, "floor_step": 0.005, "phase1_floor_steps": 1}
    counts = {}
    for redraw in ("never", "phase1", "generation"):
        run(tiny(robustness={**robust, "redraw": redraw}), tmp_path / redraw)
        rows = RunStore(tmp_path / redraw).query(
            "SELECT phase, evaluations FROM generations ORDER BY phase, generation"
        )
        totals = [r["evaluations"] for r in rows]
        counts[redraw] = [b - a for a, b in zip([0, *totals], totals, strict=False)]
    # tiny: 12 a generation in phase 1 (2 elites carried), phase 2 12 children of 12 parents
    assert counts["never"] == [12, 10, 10, 10, 12, 12, 12]
    assert counts["phase1"] == [12, 12, 12, 12, 12, 12, 12]  # the elites again, the parents not
    assert counts["generation"] == [12, 12, 12, 12, 12, 24, 24]


def test_a_redrawn_run_evaluates_every_member_of_a_generation_on_that_generation_s_episodes(
    tmp_path: Path,
) -> None:
    robust = {"episodes": 2, "factors": "one", "redraw": "generation"}
    cfg = tiny(robustness=robust, choice={"rule": "validated", "episodes": 2})
    one = run(cfg, tmp_path / "one", workers=1)
    two = run(cfg, tmp_path / "two", workers=2)
    assert one == two and deterministic_dump(tmp_path / "one") == deterministic_dump(tmp_path / "two")
    store = RunStore(tmp_path / "one")
    p1, p2 = cfg.phase1, cfg.phase2
    counts = {
        (r["phase"], r["generation"]): r["n"]
        for r in store.query(
            "SELECT phase, generation, COUNT(*) AS n FROM individuals GROUP BY phase, generation"
        )
    }
    # phase 1's elites and phase 2's parents are evaluated again beside the children
    assert counts == {
        **{(1, g): p1.population for g in range(p1.generations)},
        (2, 0): p2.population,
        **{(2, g): 2 * p2.population for g in range(1, p2.generations)},
    }
    members = store.query(
        "SELECT p.phase, p.generation, p.src_generation, d.genome, d.distance, d.efficiency, d.movability "
        "FROM population p JOIN individuals d ON d.phase = p.phase AND d.generation = p.src_generation "
        "AND d.idx = p.src_idx ORDER BY p.phase, p.generation, p.slot"
    )
    assert all(m["src_generation"] == m["generation"] for m in members)  # nobody keeps an old value
    # a member's objectives are those of its genes on its generation's episodes, which differ
    # from generation to generation (the same chromosome scores differently in two of them)
    evaluator = LocalEvaluator(cfg, workers=1)
    scores: dict[str, set[tuple[float, float, float]]] = {}
    for phase, generation in ((1, 1), (2, 2)):
        rows = [m for m in members if (m["phase"], m["generation"]) == (phase, generation)]
        bits = np.array([genome.from_hex(m["genome"], Blueprint(cfg).layout.total_bits) for m in rows])
        ev = evaluator.evaluate(bits, plan.evaluated_in(cfg, phase, generation))
        for name in ("distance", "efficiency", "movability"):
            np.testing.assert_array_equal(ev.objectives[name], [m[name] for m in rows])
    for m in members:
        scores.setdefault(m["genome"], set()).add((m["distance"], m["efficiency"], m["movability"]))
    assert any(len(s) > 1 for s in scores.values())
    # the validation replays the front's episodes: those of phase 2's last generation
    assert one["validation"]["episodes"] == {"nominal": 1, "evolved_on": 2, "fresh": 2}
    # another fixed draw is a run like any fixed one: its carried members keep their values
    run(tiny(robustness={**robust, "redraw": "never", "draw": 3}), tmp_path / "other-draw")
    fixed = RunStore(tmp_path / "other-draw").query(
        "SELECT phase, generation, COUNT(*) AS n FROM individuals GROUP BY phase, generation"
    )
    assert {(r["phase"], r["generation"]): r["n"] for r in fixed} == {
        (1, 0): p1.population,
        **{(1, g): p1.population - p1.elites for g in range(1, p1.generations)},
        **{(2, g): p2.population for g in range(p2.generations)},
    }
