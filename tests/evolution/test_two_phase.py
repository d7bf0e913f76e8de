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


def test_a_drawn_run_evaluates_both_phases_perturbed_from_the_plain_run_s_first_population(
    tmp_path: Path,
) -> None:
    run(tiny(), tmp_path / "plain")
    run(tiny(robustness={"plan": "drawn-v1", "episodes": 2}), tmp_path / "drawn")
    query = "SELECT genome, distance FROM individuals WHERE phase = 1 AND generation = 0 ORDER BY idx"
    plain, drawn = (RunStore(tmp_path / n).query(query) for n in ("plain", "drawn"))
    assert [r["genome"] for r in plain] == [r["genome"] for r in drawn]
    assert [r["distance"] for r in plain] != [r["distance"] for r in drawn]


# the curriculum on tiny: 4 phase-1 generations, its pushes from generation 2 on
CURRICULUM = {"plan": "curriculum-v1", "episodes": 2, "ranges": {"floor_step": 0.005, "push": 0.07}}


def test_the_curriculum_s_phase_1_is_the_mean_over_its_staircases_and_then_its_pushes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the steps within a few cm: tiny's 1 s robots of a few generations seldom go 10 cm
    monkeypatch.setattr(scenarios, "FLOOR_STEP_AHEAD", (0.01, 0.05))
    cfg = tiny(robustness=CURRICULUM)
    run(tiny(), tmp_path / "plain")
    run(cfg, tmp_path / "curriculum")
    query = "SELECT generation, genome, distance FROM individuals WHERE phase = 1 ORDER BY generation, idx"
    plain, rows = (RunStore(tmp_path / n).query(query) for n in ("plain", "curriculum"))
    first = [r for r in rows if r["generation"] == 0]
    assert [r["genome"] for r in first] == [r["genome"] for r in plain if r["generation"] == 0]
    for generation, kinds in (
        (0, ["floor step"]),
        (2, ["floor step"] * 3 + ["push forward", "push backward"]),
    ):
        under = plan.episodes(cfg, 1, generation)
        assert [s.kind for s in scenarios.scenarios(cfg, under)] == kinds
        these = [r for r in rows if r["generation"] == generation]
        bits = np.array([genome.from_hex(r["genome"], Blueprint(cfg).layout.total_bits) for r in these])
        nominal, perturbed = scenarios.episodes(cfg, under, bits, 1)
        mean = (nominal.distance + sum(e.distance for e in perturbed)) / (1 + len(perturbed))
        assert [r["distance"] for r in these] == pytest.approx(mean.tolist(), rel=1e-9)
        assert [r["distance"] for r in these] != pytest.approx(nominal.distance.tolist(), rel=1e-9)


def test_a_redrawn_phase_evaluates_its_carried_members_again_and_a_fixed_one_not(tmp_path: Path) -> None:
    counts = {}
    for name, robustness in (("drawn", {"plan": "drawn-v1", "episodes": 2}), ("curriculum", CURRICULUM)):
        run(tiny(robustness=robustness), tmp_path / name)
        rows = RunStore(tmp_path / name).query(
            "SELECT phase, evaluations FROM generations ORDER BY phase, generation"
        )
        totals = [r["evaluations"] for r in rows]
        counts[name] = [b - a for a, b in zip([0, *totals], totals, strict=False)]
    # tiny: 12 a generation in phase 1 (2 elites carried), phase 2 12 children of 12 parents
    assert counts["drawn"] == [12, 10, 10, 10, 12, 12, 12]
    assert counts["curriculum"] == [12, 12, 12, 12, 12, 12, 12]  # phase 1's elites again, the parents not


def test_a_redrawn_generation_evaluates_every_member_on_that_generation_s_episodes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(scenarios, "FLOOR_STEP_AHEAD", (0.01, 0.05))  # within tiny's few cm
    cfg = tiny(robustness=CURRICULUM, choice={"rule": "validated", "episodes": 2})
    one = run(cfg, tmp_path / "one", workers=1)
    two = run(cfg, tmp_path / "two", workers=2)
    assert one == two and deterministic_dump(tmp_path / "one") == deterministic_dump(tmp_path / "two")
    store = RunStore(tmp_path / "one")
    members = store.query(
        "SELECT p.phase, p.generation, p.src_generation, d.genome, d.distance, d.efficiency, d.movability "
        "FROM population p JOIN individuals d ON d.phase = p.phase AND d.generation = p.src_generation "
        "AND d.idx = p.src_idx WHERE p.phase = 1 ORDER BY p.generation, p.slot"
    )
    assert all(m["src_generation"] == m["generation"] for m in members)  # nobody keeps an old value
    # a member's objectives are those of its genes on its generation's episodes, which differ
    # from generation to generation (the same chromosome scores differently in two of them)
    evaluator = LocalEvaluator(cfg, workers=1)
    for generation in (1, 3):
        rows = [m for m in members if m["generation"] == generation]
        bits = np.array([genome.from_hex(m["genome"], Blueprint(cfg).layout.total_bits) for m in rows])
        ev = evaluator.evaluate(bits, episodes=plan.episodes(cfg, 1, generation))
        for name in ("distance", "efficiency", "movability"):
            np.testing.assert_array_equal(ev.objectives[name], [m[name] for m in rows])
    scores: dict[str, set[float]] = {}
    for m in members:
        scores.setdefault(m["genome"], set()).add(m["distance"])
    assert any(len(s) > 1 for s in scores.values())
    # the validation replays the front's episodes: phase 2's two and its six pushes
    assert one["validation"]["episodes"] == {"nominal": 1, "evolved_on": 8, "fresh": 2}
