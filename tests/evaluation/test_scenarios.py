"""Evaluation under perturbation (`[robustness]`): scenarios drawn from the run's seed, the
objectives combined over them, the same wherever and however they are evaluated."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from bipedevo import config as config_mod
from bipedevo import genome
from bipedevo.config import ConfigError
from bipedevo.evaluation import plan, scenarios
from bipedevo.evaluation.evaluators import LocalEvaluator, simulate
from bipedevo.evaluation.lockstep import Lockstep
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.interop.robot import EXAMPLE_WALKER, EvolvedRobot
from bipedevo.simulation import objectives
from bipedevo.simulation.status import Status
from bipedevo.store.directory import run_id

SHORT = {"sim": {"episode_seconds": 1.0}}


def _example() -> tuple[dict, str, str]:
    doc = json.loads((EXAMPLE_WALKER / "controller.json").read_text())
    return doc, (EXAMPLE_WALKER / "robot.xml").read_text(), "example"


def _config(seed: int = 0, preset: str = "quick", **robustness) -> config_mod.Config:
    """The preset under the plan named (the paper's one episode where none is)."""
    plan_of = {"plan": "nominal", **robustness}
    return config_mod.load(preset=preset, overrides={**SHORT, "seed": seed, "robustness": plan_of})


def _ep(**fields) -> plan.Episodes:
    """Episodes as a plan would resolve them, with these fields."""
    return dataclasses.replace(plan.NOMINAL, **fields)


def _draw(seed: int = 0, preset: str = "quick", **fields) -> list[scenarios.Scenario]:
    """The scenarios of _ep(**fields) for a run of preset and seed."""
    return scenarios.scenarios(_config(seed, preset), _ep(**fields))


def test_scenarios_come_from_the_seed_and_stay_in_their_ranges() -> None:
    a, again, other = (_draw(s, episodes=20) for s in (3, 3, 4))
    assert a == again and a != other
    rb = _ep(episodes=1)
    for s in a:
        assert 1 - rb.mass <= s.mass <= 1 + rb.mass
        assert s.upper_body_mass == 1.0  # model A has none
        assert 1 - rb.friction <= s.friction <= 1 + rb.friction
        assert 1 - rb.torque_limit <= s.torque_limit <= 1.0
        assert s.timestep_divisor in (1, 2, 4)
        assert rb.push_window[0] <= s.push_time <= rb.push_window[1] and abs(s.push_impulse) <= rb.push
        assert 0 <= s.noise <= rb.noise and s.delay in (0, 1)
    assert {s.timestep_divisor for s in a} == {1, 2, 4}
    b = _draw(3, "quick-oscillator", episodes=20)
    assert any(s.upper_body_mass != 1.0 for s in b)


def test_the_objectives_are_the_mean_or_the_worst_over_the_episodes() -> None:
    cfg = _config()
    bits = Blueprint(cfg).layout.random(30, np.random.default_rng(2))
    nominal_result, mean = scenarios.simulate(cfg, _ep(episodes=3), bits, 2)
    _, worst = scenarios.simulate(cfg, _ep(episodes=3, combine="worst"), bits, 2)
    nominal = objectives.evaluate(simulate(cfg, bits, 2))
    for name in objectives.NAMES:
        assert np.array_equal(objectives.evaluate(nominal_result)[name], nominal[name])
        assert np.all(worst[name] <= nominal[name]) and np.all(worst[name] <= mean[name] + 1e-12)
    # the perturbations matter: the mean differs from the nominal for most robots
    assert np.mean(mean["distance"] != nominal["distance"]) > 0.5


def test_robust_evaluation_is_bit_identical_at_any_thread_count_and_alone() -> None:
    cfg = _config(plan="drawn-v1", episodes=2)
    bits = Blueprint(cfg).layout.random(24, np.random.default_rng(7))
    one = LocalEvaluator(cfg, 1).evaluate(bits)
    two = LocalEvaluator(cfg, 2).evaluate(bits)
    alone = LocalEvaluator(cfg, 1).evaluate(bits[5:6])
    for name in objectives.NAMES:
        assert np.array_equal(one.objectives[name], two.objectives[name])
        assert alone.objectives[name][0] == one.objectives[name][5]
    nominal = LocalEvaluator(_config(), 1).evaluate(bits)
    assert not np.array_equal(one.objectives["distance"], nominal.objectives["distance"])


def test_a_sweep_evaluates_each_seed_under_its_own_scenarios() -> None:
    configs = [_config(s, plan="drawn-v1", episodes=2) for s in (0, 1)]
    bits = [Blueprint(c).layout.random(10, np.random.default_rng(s)) for s, c in enumerate(configs)]
    table = Lockstep(LocalEvaluator(configs[0], 2), configs)
    answers: dict[int, object] = {}
    import threading

    def ask(i: int) -> None:
        answers[i] = table.seat(i).evaluate(bits[i])

    threads = [threading.Thread(target=ask, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, cfg in enumerate(configs):
        want = LocalEvaluator(cfg, 2).evaluate(bits[i])
        assert np.array_equal(answers[i].objectives["distance"], want.objectives["distance"])  # type: ignore[attr-defined]
    with pytest.raises(ValueError, match="its own episodes only"):
        table.seat(0).evaluate(bits[0], episodes=_ep(episodes=5))


def test_the_nominal_plan_leaves_the_run_id_and_another_changes_it() -> None:
    nominal = {"plan": "nominal"}
    plain = config_mod.load(preset="quick", overrides={"robustness": nominal})
    off = config_mod.load(
        preset="quick", overrides={"robustness": {**nominal, "episodes": 3, "ranges": {"push": 0.2}}}
    )
    on = config_mod.load(preset="quick", overrides={"robustness": {"plan": "drawn-v1", "episodes": 2}})
    assert run_id(plain) == run_id(off) != run_id(on)
    # the validated choice draws its fresh episodes from the ranges: then they count
    validated = {"choice": {"rule": "validated"}, "robustness": nominal}
    a = config_mod.load(preset="quick", overrides=validated)
    b = config_mod.load(
        preset="quick", overrides={**validated, "robustness": {**nominal, "ranges": {"push": 0.2}}}
    )
    assert run_id(a) != run_id(b)


def test_bad_robustness_settings_are_refused() -> None:
    with pytest.raises(ConfigError, match="power of two"):
        _config(ranges={"finest_timestep_divisor": 3})
    with pytest.raises(ConfigError, match=r"robustness\.plan = 'curriculum' is not allowed"):
        _config(plan="curriculum")
    with pytest.raises(ConfigError, match=r"unknown config key 'robustness\.episode'"):
        _config(episode=1)
    with pytest.raises(
        ConfigError, match=r"pushes: it needs robustness\.ranges\.floor_step above 0 \(it is 0\.0\)$"
    ):
        _config(plan="curriculum-v1")  # the push's range is above 0: only the floor step is named
    with pytest.raises(ConfigError, match=r"floor_step above 0 \(it is 0\.0\) and robustness\.ranges\.push"):
        _config(plan="curriculum-v1", ranges={"push": 0.0})
    # a version-4 file with version 3's keys is told where they went
    with pytest.raises(
        ConfigError, match=r"robustness\.push is robustness\.ranges\.push since config version 4"
    ):
        _config(push=0.07)
    with pytest.raises(ConfigError, match=r"robustness\.factors is part of the plan since config version 4"):
        _config(factors="one")


def test_a_drawn_floor_step_is_drawn_after_the_rest_and_in_its_range() -> None:
    flat = _draw(5, episodes=8)
    stepped = _draw(5, episodes=8, floor_step=0.005)
    assert all(s.floor_step == 0.0 for s in flat)
    for s in stepped:
        assert 0 < s.floor_step <= 0.005 and 0.1 <= s.floor_step_ahead <= 0.5
    assert stepped[0].mass == flat[0].mass  # the first scenario's other quantities come first
    assert "floor step" in stepped[0].describe() and "floor step" not in flat[0].describe()


def test_a_floor_step_in_the_way_changes_the_walk_and_a_flat_scenario_does_not() -> None:
    # the shipped walker (24 steps, 2.45 m) under one scenario that changes only the floor
    robot = EvolvedRobot.from_document(*_example())
    flat = _ep(
        episodes=1, mass=0.0, friction=0.0, torque_limit=0.0, push=0.0, noise=0.0, delay=0,
        finest_timestep_divisor=1,
    )  # fmt: skip
    cfg = robot.config
    bits = genome.from_hex(robot.doc["genome"], Blueprint(cfg).layout.total_bits)[None, :]
    stepped = dataclasses.replace(flat, floor_step=0.02)
    nominal, same = scenarios.simulate(cfg, flat, bits, 1)
    _, on_step = scenarios.simulate(cfg, stepped, bits, 1)
    plain = objectives.evaluate(nominal)
    assert plain["distance"][0] > 2.0
    assert np.array_equal(same["distance"], plain["distance"])  # a scenario that changes nothing
    (s,) = scenarios.scenarios(cfg, stepped)
    assert 0 < s.floor_step <= 0.02
    # the mean of the two episodes: the one on the step went less far
    assert on_step["distance"][0] < plain["distance"][0]


def test_worst_in_phase_2_takes_the_mean_distance_and_the_worst_of_phase_2s_objectives() -> None:
    runs = [
        {
            "distance": np.array([2.0, 0.0]),
            "efficiency": np.array([1.0, 5.0]),
            "movability": np.array([3.0, 1.0]),
        },
        {
            "distance": np.array([1.0, 4.0]),
            "efficiency": np.array([2.0, 4.0]),
            "movability": np.array([0.5, 2.0]),
        },
    ]
    got = scenarios.combine(runs, "worst-in-phase-2")
    assert got["distance"].tolist() == [1.5, 2.0]
    assert got["efficiency"].tolist() == [1.0, 4.0] and got["movability"].tolist() == [0.5, 1.0]
    assert scenarios.combine(runs, "mean")["movability"].tolist() == [1.75, 1.5]
    assert scenarios.combine(runs, "worst")["distance"].tolist() == [1.0, 0.0]


def test_one_factor_episodes_perturb_each_quantity_in_turn_and_keep_the_rest_nominal() -> None:
    drawn = _draw(5, episodes=18, floor_step=0.005)
    one = _draw(5, episodes=18, floor_step=0.005, factors="one")
    kinds = scenarios.factors(_config(), _ep(episodes=1, floor_step=0.005, factors="one"))
    assert kinds == [
        "timestep", "push forward", "push backward", "link masses", "friction", "torque limit",
        "sensor noise", "delay", "floor step",
    ]  # fmt: skip
    nominal = scenarios.NOMINAL
    field_of = {
        "timestep": "timestep_divisor", "push forward": "push_impulse", "push backward": "push_impulse",
        "link masses": "mass", "friction": "friction", "torque limit": "torque_limit",
        "sensor noise": "noise", "delay": "delay", "floor step": "floor_step",
    }  # fmt: skip
    for i, (d, s) in enumerate(zip(drawn, one, strict=True)):
        kind = kinds[i % len(kinds)]
        assert (s.kind, d.kind) == (kind, "all")
        changed = {k for k, v in nominal.items() if getattr(s, k) != v}
        assert changed == {field_of[kind]}, (i, kind, changed)
        # the drawn value where one was drawn, and nothing else drawn differently
        if kind in ("link masses", "friction", "torque limit", "sensor noise", "floor step"):
            assert getattr(s, field_of[kind]) == getattr(d, field_of[kind])
        drawn_alike = ("push_time", "noise_seed", "floor_step_ahead")
        assert [getattr(s, k) for k in drawn_alike] == [getattr(d, k) for k in drawn_alike]
    assert [s.timestep_divisor for s in one[0::9]] == [4, 2]  # finest first over its episodes
    assert one[1].push_impulse == abs(drawn[1].push_impulse)
    assert one[2].push_impulse == -abs(drawn[2].push_impulse)
    assert one[7].delay == 1


def test_one_factor_episodes_name_only_the_quantities_the_ranges_perturb() -> None:
    assert "floor step" not in scenarios.factors(_config(), _ep(episodes=1, factors="one"))
    model_b = _config(preset="quick-oscillator")
    assert "upper body mass" in scenarios.factors(model_b, _ep(episodes=1, factors="one"))
    nothing = {
        "mass": 0.0, "friction": 0.0, "torque_limit": 0.0, "push": 0.0, "noise": 0.0, "delay": 0,
        "finest_timestep_divisor": 1, "factors": "one",
    }  # fmt: skip
    with pytest.raises(ConfigError, match="at least one quantity"):  # model A has no upper body
        scenarios.factors(_config(), _ep(episodes=1, upper_body_mass=0.1, **nothing))
    assert scenarios.factors(model_b, _ep(episodes=1, upper_body_mass=0.1, **nothing)) == ["upper body mass"]


def test_bounded_one_factor_episodes_take_each_quantity_to_the_end_of_its_range() -> None:
    keys = {"floor_step": 0.005, "factors": "one", "push": 0.04, "noise": 0.02, "delay": 2}
    drawn = _draw(5, episodes=18, **keys)
    bounds = _draw(5, episodes=18, magnitudes="bounds", **keys)
    rb = _ep(episodes=1, magnitudes="bounds", **keys)
    first, second = bounds[:9], bounds[9:]
    assert [s.push_impulse for s in first[1:3]] == [0.04, -0.04] == [s.push_impulse for s in second[1:3]]
    assert (first[3].mass, second[3].mass) == (1 - rb.mass, 1 + rb.mass)  # low first, then high
    assert (first[4].friction, second[4].friction) == (1 - rb.friction, 1 + rb.friction)
    assert first[5].torque_limit == second[5].torque_limit == 1 - rb.torque_limit
    assert first[6].noise == 0.02 and first[7].delay == 2 and first[8].floor_step == 0.005
    assert [s.timestep_divisor for s in (first[0], second[0])] == [4, 2]
    for d, b in zip(drawn, bounds, strict=True):
        # one quantity perturbed, as with drawn values; what is drawn within an episode stays
        assert sum(getattr(b, k) != v for k, v in scenarios.NOMINAL.items()) == 1
        assert (b.push_time, b.noise_seed, b.floor_step_ahead) == (
            d.push_time,
            d.noise_seed,
            d.floor_step_ahead,
        )


def test_a_redrawn_generation_takes_a_draw_of_its_own_and_draw_0_is_the_run_s() -> None:
    keys = {"episodes": 4, "factors": "one", "magnitudes": "bounds", "floor_step": 0.005}
    fixed = _draw(**keys)
    lists = {
        (phase, g): _draw(**keys, draw=plan.generation_draw(phase, g)) for phase in (1, 2) for g in (0, 1, 5)
    }
    places = {(key, s.push_time, s.floor_step_ahead) for key, drawn in lists.items() for s in drawn}
    # every generation draws anew: no two generations (or phases) share a push time or step place
    assert len({(t, a) for _, t, a in places}) == len(places) == 6 * 4
    for drawn in lists.values():  # each draw is of the same kinds, at the same bounds
        assert [s.kind for s in drawn] == [s.kind for s in fixed]
        assert [s.push_impulse for s in drawn] == [s.push_impulse for s in fixed]
    assert _draw(**keys, draw=3) == _draw(**keys, draw=3) != fixed
    assert plan.undrawn(_ep(**keys, draw=7)) == _ep(**keys)


def test_scaled_falls_take_phase_2_s_objectives_times_the_time_up_in_each_episode() -> None:
    cfg = _config()
    kept = _ep(episodes=3, factors="one", magnitudes="bounds", combine="worst")
    scaled = dataclasses.replace(kept, falls="scaled")
    bits = Blueprint(cfg).layout.random(30, np.random.default_rng(5))
    nominal, perturbed = scenarios.episodes(cfg, kept, bits, 1)
    runs = (nominal, *perturbed)
    up = [np.where(r.status == Status.TIME_LIMIT, 1.0, r.end_time / cfg.sim.episode_seconds) for r in runs]
    values = [objectives.evaluate(r) for r in runs]
    _, got = scenarios.simulate(cfg, scaled, bits, 1)
    _, paper = scenarios.simulate(cfg, kept, bits, 1)
    for name in ("efficiency", "movability"):
        expected = np.min([v[name] * u for v, u in zip(values, up, strict=True)], axis=0)
        np.testing.assert_array_equal(got[name], expected)
    # distance, phase 1's objective, counts a fall already: unchanged
    np.testing.assert_array_equal(got["distance"], paper["distance"])
    fell_early = up[0] < 0.5
    assert fell_early.sum() >= 5  # random robots: most fall within the (1 s) episode
    # kept, a robot that falls at once spends little torque and scores a high f_efficiency
    assert (got["efficiency"][fell_early] < 0.5 * paper["efficiency"][fell_early]).all()
    # a robot up the whole of every episode keeps its objectives
    whole = np.all([u == 1.0 for u in up], axis=0)
    np.testing.assert_array_equal(got["efficiency"][whole], paper["efficiency"][whole])


def test_a_staircase_puts_one_rise_in_each_part_and_one_rise_draws_what_it_drew() -> None:
    one = _draw(episodes=6, floor_step=0.005)
    assert one == _draw(episodes=6, floor_step=0.005, floor_rises=1)
    stairs = _draw(episodes=6, floor_step=0.005, floor_rises=4)
    lo, hi = scenarios.FLOOR_STEP_AHEAD
    part = (hi - lo) / 4
    for s in stairs:
        places = (s.floor_step_ahead, *s.floor_step_more)
        assert len(places) == 4 and s.describe().count("m ahead") == 4
        for j, place in enumerate(places):  # one in each quarter of the range, in order
            assert lo + j * part <= place <= lo + (j + 1) * part
    # the first episode draws every quantity before its rises: all but the places alike
    first_alike = dataclasses.replace(stairs[0], floor_step_ahead=one[0].floor_step_ahead, floor_step_more=())
    assert first_alike == one[0]
    assert stairs[0].floor_step_ahead == pytest.approx(lo + (one[0].floor_step_ahead - lo) / 4)


def test_a_staircase_episode_lowers_a_walker_s_distance_by_its_share() -> None:
    # the shipped walker (2.45 m) on a two-rise staircase: it climbs it, a little less far
    robot = EvolvedRobot.from_document(*_example())
    cfg = robot.config
    bits = genome.from_hex(robot.doc["genome"], Blueprint(cfg).layout.total_bits)[None, :]
    # the curriculum's phase-1 staircase, of a drawn height up to 5 mm, the run's own draw
    stairs_only = dataclasses.replace(
        plan.episodes(_config(**CURRICULUM), 1, 0), magnitudes="drawn", draw=0, redrawn=False
    )
    nominal, (stairs,) = scenarios.episodes(cfg, stairs_only, bits, 1)
    _, combined = scenarios.simulate(cfg, stairs_only, bits, 1)
    assert nominal.distance[0] == pytest.approx(2.447, abs=1e-3)
    assert 0.5 * nominal.distance[0] < stairs.distance[0] < nominal.distance[0]
    assert combined["distance"][0] == pytest.approx((nominal.distance[0] + stairs.distance[0]) / 2)


def test_push_episodes_follow_the_run_s_episodes_on_their_own_stream_both_ways_at_full_push() -> None:
    base = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "push": 0.07}
    without, with_pushes = _ep(**base), _ep(**base, push_episodes=6)
    first, both = _draw(**base), _draw(**base, push_episodes=6)
    assert len(first) == 9 and len(both) == 15 and both[:9] == first  # the other draws as they were
    pushes = both[9:]
    assert [s.kind for s in pushes] == ["push forward", "push backward"] * 3
    assert [s.push_impulse for s in pushes] == [0.07, -0.07] * 3
    window = with_pushes.push_window
    assert all(window[0] <= s.push_time <= window[1] for s in pushes)
    assert len({s.push_time for s in pushes}) == 6  # each its own time
    # nothing but the push perturbed
    assert all(
        dataclasses.replace(s, push_time=0.0, push_impulse=0.0, kind="all") == scenarios.UNPERTURBED
        for s in pushes
    )
    assert _draw(seed=1, **base, push_episodes=6)[9:] != pushes  # the seed's own
    assert with_pushes.perturbed_episodes == 15 and without.perturbed_episodes == 9
    # drawn magnitudes: a strength up to the full push, the direction still in turn
    drawn = _draw(episodes=2, push=0.07, push_episodes=4)[2:]
    assert all(0 < s.push_impulse * (1 if i % 2 == 0 else -1) <= 0.07 for i, s in enumerate(drawn))
    assert [s.push_time for s in drawn] == [s.push_time for s in _draw(episodes=2, push_episodes=4)[2:]]


def test_separate_pushes_keep_the_push_out_of_the_run_s_episodes_and_in_its_push_episodes() -> None:
    one = {"episodes": 10, "factors": "one", "push": 0.07, "push_episodes": 2}
    kinds = [s.kind for s in _draw(**one, pushes="separate")]
    assert "push forward" not in kinds[:10] and kinds[10:] == ["push forward", "push backward"]
    drawn = _draw(episodes=4, push=0.07, push_episodes=2, pushes="separate")
    plain = _draw(episodes=4, push=0.07, push_episodes=2)
    assert all(s.push_impulse == 0.0 for s in drawn[:4]) and any(s.push_impulse != 0.0 for s in plain[:4])
    # everything else drawn as the run without it draws it
    assert [dataclasses.replace(s, push_impulse=0.0) for s in plain] == [
        dataclasses.replace(s, push_impulse=0.0) for s in drawn
    ]


# -- the plans -------------------------------------------------------------------------------------
CURRICULUM = {"plan": "curriculum-v1", "episodes": 9, "ranges": {"floor_step": 0.005, "push": 0.07}}


def test_the_nominal_and_drawn_plans_are_the_same_episodes_in_every_generation() -> None:
    nominal, drawn = _config(), _config(plan="drawn-v1", episodes=3)
    for phase, g in ((1, 0), (1, 7), (2, 0), (2, 3)):
        assert plan.episodes(nominal, phase, g).perturbed_episodes == 0
        assert plan.episodes(drawn, phase, g) == _ep(episodes=3)
    assert plan.simulated_under(drawn) == (_ep(episodes=3),) * 3


def test_the_timestep_plan_is_the_nominal_episode_and_half_the_step_in_both_phases() -> None:
    # whatever the ranges say (the defaults perturb masses, friction, pushes...), only the step
    cfg = _config(plan="timestep-v1", episodes=9)
    for phase, g in ((1, 0), (1, 99), (2, 0), (2, 39)):
        ep = plan.episodes(cfg, phase, g)
        assert (ep.episodes, ep.combine, ep.falls, ep.factors, ep.magnitudes) == (
            1,
            "worst",
            "scaled",
            "one",
            "bounds",
        )
        assert ep.perturbed_kinds("B") == ["timestep"] and ep.finest_timestep_divisor == 2
    # issue 59's A/B ran this schedule at 6ca9f8b in version 3's keys; HEAD's plan gives the same
    # rows (checked on a cut-short quick-oscillator run, 96 rows): its scenario is half the step
    (only,) = scenarios.scenarios(cfg, plan.final(cfg))
    assert only.timestep_divisor == 2
    assert (only.mass, only.friction, only.torque_limit, only.push_impulse) == (1.0, 1.0, 1.0, 0.0)


def test_the_curriculum_plan_is_staircases_then_pushes_in_phase_1_and_one_factor_bounds_in_phase_2() -> None:
    cfg = _config(preset="quick-oscillator", **CURRICULUM)
    half = cfg.phase1.generations // 2
    before, after, final = plan.episodes(cfg, 1, half - 1), plan.episodes(cfg, 1, half), plan.final(cfg)
    assert (before.perturbed_episodes, after.perturbed_episodes, final.perturbed_episodes) == (1, 5, 15)
    assert before.redrawn and after.redrawn and not final.redrawn and final.draw == 0
    first, later = scenarios.scenarios(cfg, before), scenarios.scenarios(cfg, after)
    assert [s.kind for s in first] == ["floor step"]
    assert [s.kind for s in later] == ["floor step"] * 3 + ["push forward", "push backward"]
    for s in first + later[:3]:  # the full step, two rises, nothing else perturbed
        assert s.floor_step == 0.005 and len(s.floor_step_more) == 1
        assert dataclasses.replace(s, floor_step=0.0, floor_step_ahead=0.0, floor_step_more=()) == (
            dataclasses.replace(
                scenarios.UNPERTURBED, kind="floor step", push_time=s.push_time, noise_seed=s.noise_seed
            )
        )
    assert [s.push_impulse for s in later[3:]] == [0.07, -0.07]
    # each phase-1 generation its own staircase; phase 2 fixed
    places = {scenarios.scenarios(cfg, plan.episodes(cfg, 1, g))[0].floor_step_ahead for g in range(5)}
    assert len(places) == 5
    assert scenarios.scenarios(cfg, plan.episodes(cfg, 2, 0)) == scenarios.scenarios(cfg, final)
    phase2 = scenarios.scenarios(cfg, final)
    assert [s.kind for s in phase2[:10]][:9] == scenarios.factors(cfg, final)[:9]
    assert (final.combine, final.falls, final.magnitudes) == ("worst-in-phase-2", "scaled", "bounds")
    for g in (0, half, cfg.phase1.generations - 1):
        assert plan.undrawn(plan.episodes(cfg, 1, g)) in plan.simulated_under(cfg)


# version 3's 25 keys of the curriculum, as the robust preset held them at 6ca9f8b
V3_CURRICULUM = {
    "episodes": 9, "factors": "one", "magnitudes": "bounds", "combine": "worst-in-phase-2",
    "falls": "scaled", "floor_step": 0.005, "push": 0.07, "push_episodes": 6, "phase1": False,
    "phase1_floor_steps": 1, "floor_rises": 2, "redraw": "phase1", "phase1_push_episodes": 2,
    "phase1_push_from": 50, "phase1_pushed_floor_steps": 3,
}  # fmt: skip


def _v3(robustness: dict, generations: int = 100) -> config_mod.Config:
    table = {"version": 3, "phase1": {"generations": generations}, "robustness": robustness}
    return config_mod.from_dict(config_mod.Config, table)


def test_a_version_3_schedule_loads_as_its_plan_and_keeps_its_run_id() -> None:
    old = _v3(V3_CURRICULUM)
    assert (old.robustness.plan, old.robustness.episodes) == ("curriculum-v1", 9)
    assert (old.robustness.ranges.floor_step, old.robustness.ranges.push) == (0.005, 0.07)
    # its run id is version 3's rule over version 3's keys: the id 6ca9f8b gave it
    assert run_id(old) == "365ce93f8421"
    drawn = _v3({"episodes": 4, "combine": "mean"})
    assert (drawn.robustness.plan, drawn.robustness.episodes) == ("drawn-v1", 4)
    assert run_id(_v3({"episodes": 4})) == "1e7fa8fb9af7"  # the id 6ca9f8b gave it
    assert _v3({"episodes": 0, "push": 0.2}).robustness.plan == "nominal"
    # the push start is the middle of phase 1: 2 of 4 generations (the v1-robust-oscillator fixture's)
    assert _v3({**V3_CURRICULUM, "phase1_push_from": 2}, generations=4).robustness.plan == "curriculum-v1"


def test_a_version_3_schedule_no_plan_runs_is_refused_naming_its_commit() -> None:
    for key, value in (("redraw", "never"), ("phase1_push_from", 30), ("pushes", "alternating")):
        with pytest.raises(ConfigError, match=rf"robustness\.{key} = .*git checkout 6ca9f8b"):
            _v3({**V3_CURRICULUM, key: value})
    with pytest.raises(ConfigError, match=r"robustness\.combine = 'worst' .*drawn-v1"):
        _v3({"episodes": 3, "combine": "worst"})
