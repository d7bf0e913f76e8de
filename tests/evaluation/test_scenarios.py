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
    return config_mod.load(preset=preset, overrides={**SHORT, "seed": seed, "robustness": robustness})


def test_scenarios_come_from_the_seed_and_stay_in_their_ranges() -> None:
    a, again, other = (scenarios.scenarios(_config(s, episodes=20)) for s in (3, 3, 4))
    assert a == again and a != other
    rb = _config(episodes=1).robustness
    for s in a:
        assert 1 - rb.mass <= s.mass <= 1 + rb.mass
        assert s.upper_body_mass == 1.0  # model A has none
        assert 1 - rb.friction <= s.friction <= 1 + rb.friction
        assert 1 - rb.torque_limit <= s.torque_limit <= 1.0
        assert s.timestep_divisor in (1, 2, 4)
        assert rb.push_window[0] <= s.push_time <= rb.push_window[1] and abs(s.push_impulse) <= rb.push
        assert 0 <= s.noise <= rb.noise and s.delay in (0, 1)
    assert {s.timestep_divisor for s in a} == {1, 2, 4}
    b = scenarios.scenarios(_config(3, "quick-oscillator", episodes=20))
    assert any(s.upper_body_mass != 1.0 for s in b)


def test_the_objectives_are_the_mean_or_the_worst_over_the_episodes() -> None:
    cfg = _config(episodes=3)
    bits = Blueprint(cfg).layout.random(30, np.random.default_rng(2))
    nominal_result, mean = scenarios.simulate(cfg, bits, 2)
    worst_cfg = dataclasses.replace(cfg, robustness=dataclasses.replace(cfg.robustness, combine="worst"))
    _, worst = scenarios.simulate(worst_cfg, bits, 2)
    nominal = objectives.evaluate(simulate(cfg, bits, 2))
    for name in objectives.NAMES:
        assert np.array_equal(objectives.evaluate(nominal_result)[name], nominal[name])
        assert np.all(worst[name] <= nominal[name]) and np.all(worst[name] <= mean[name] + 1e-12)
    # the perturbations matter: the mean differs from the nominal for most robots
    assert np.mean(mean["distance"] != nominal["distance"]) > 0.5


def test_robust_evaluation_is_bit_identical_at_any_thread_count_and_alone() -> None:
    cfg = _config(episodes=2)
    bits = Blueprint(cfg).layout.random(24, np.random.default_rng(7))
    one = LocalEvaluator(cfg, 1).evaluate(bits)
    two = LocalEvaluator(cfg, 2).evaluate(bits)
    alone = LocalEvaluator(cfg, 1).evaluate(bits[5:6])
    for name in objectives.NAMES:
        assert np.array_equal(one.objectives[name], two.objectives[name])
        assert alone.objectives[name][0] == one.objectives[name][5]


def test_a_sweep_evaluates_each_seed_under_its_own_scenarios() -> None:
    configs = [_config(s, episodes=2) for s in (0, 1)]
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


def test_the_section_off_leaves_the_run_id_and_on_changes_it() -> None:
    plain = config_mod.load(preset="quick")
    off = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 0, "push": 0.2}})
    on = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2}})
    assert run_id(plain) == run_id(off) != run_id(on)


def test_bad_robustness_settings_are_refused() -> None:
    with pytest.raises(ConfigError, match="power of two"):
        _config(episodes=1, finest_timestep_divisor=3)
    with pytest.raises(ConfigError, match=r"robustness\.combine"):
        _config(episodes=1, combine="median")
    with pytest.raises(ConfigError, match=r"unknown config key 'robustness\.episode'"):
        _config(episode=1)


def test_alternating_pushes_are_the_full_impulse_both_ways_and_change_nothing_else() -> None:
    drawn = scenarios.scenarios(_config(5, episodes=5, push=0.04))
    alternating = scenarios.scenarios(_config(5, episodes=5, push=0.04, pushes="alternating"))
    assert [s.push_impulse for s in alternating] == [0.04, -0.04, 0.04, -0.04, 0.04]
    assert all(abs(s.push_impulse) < 0.04 for s in drawn)
    for d, a in zip(drawn, alternating, strict=True):
        assert dataclasses.replace(a, push_impulse=d.push_impulse) == d


def test_a_drawn_floor_step_is_drawn_after_the_rest_and_in_its_range() -> None:
    flat = scenarios.scenarios(_config(5, episodes=8))
    stepped = scenarios.scenarios(_config(5, episodes=8, floor_step=0.005))
    assert all(s.floor_step == 0.0 for s in flat)
    for s in stepped:
        assert 0 < s.floor_step <= 0.005 and 0.1 <= s.floor_step_ahead <= 0.5
    assert stepped[0].mass == flat[0].mass  # the first scenario's other quantities come first
    assert "floor step" in stepped[0].describe() and "floor step" not in flat[0].describe()


def test_a_floor_step_in_the_way_changes_the_walk_and_a_flat_scenario_does_not() -> None:
    # the shipped walker (23 steps, 2.04 m) under one scenario that changes only the floor
    robot = EvolvedRobot.from_document(*_example())
    only_floor = {
        "episodes": 1, "mass": 0.0, "friction": 0.0, "torque_limit": 0.0, "push": 0.0,
        "noise": 0.0, "delay": 0, "finest_timestep_divisor": 1,
    }  # fmt: skip
    flat = config_mod.from_dict(
        config_mod.Config, {**config_mod.to_dict(robot.config), "robustness": only_floor}, "config"
    )
    bits = genome.from_hex(robot.doc["genome"], Blueprint(flat).layout.total_bits)[None, :]
    stepped = dataclasses.replace(flat, robustness=dataclasses.replace(flat.robustness, floor_step=0.02))
    nominal, same = scenarios.simulate(flat, bits, 1)
    _, on_step = scenarios.simulate(stepped, bits, 1)
    plain = objectives.evaluate(nominal)
    assert plain["distance"][0] > 2.0
    assert np.array_equal(same["distance"], plain["distance"])  # a scenario that changes nothing
    (s,) = scenarios.scenarios(stepped)
    assert 0 < s.floor_step <= 0.02
    # the mean of the two episodes: the one on the step went less far
    assert on_step["distance"][0] < plain["distance"][0]


def test_the_new_keys_at_their_neutral_values_keep_an_earlier_robust_run_id() -> None:
    before = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2}})
    neutral = config_mod.load(
        preset="quick",
        overrides={"robustness": {"episodes": 2, "floor_step": 0.0, "pushes": "drawn"}},
    )
    alternating = config_mod.load(
        preset="quick", overrides={"robustness": {"episodes": 2, "pushes": "alternating"}}
    )
    assert run_id(before) == run_id(neutral) != run_id(alternating)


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
    drawn = scenarios.scenarios(_config(5, episodes=18, floor_step=0.005))
    one = scenarios.scenarios(_config(5, episodes=18, floor_step=0.005, factors="one"))
    kinds = scenarios.factors(_config(episodes=1, floor_step=0.005, factors="one"))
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
    full = scenarios.scenarios(_config(5, episodes=3, factors="one", pushes="alternating", push=0.04))
    assert [s.push_impulse for s in full[1:3]] == [0.04, -0.04]


def test_one_factor_episodes_name_only_the_quantities_the_config_perturbs() -> None:
    assert "floor step" not in scenarios.factors(_config(episodes=1, factors="one"))
    model_b = _config(preset="quick-oscillator", episodes=1, factors="one")
    assert "upper body mass" in scenarios.factors(model_b)
    nothing = {
        "mass": 0.0, "friction": 0.0, "torque_limit": 0.0, "push": 0.0, "noise": 0.0, "delay": 0,
        "finest_timestep_divisor": 1, "factors": "one",
    }  # fmt: skip
    with pytest.raises(ConfigError, match="at least one quantity"):
        _config(episodes=1, upper_body_mass=0.0, **nothing)
    with pytest.raises(ConfigError, match="at least one quantity"):  # model A has no upper body
        scenarios.factors(_config(episodes=1, upper_body_mass=0.1, **nothing))
    before = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2}})
    same = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2, "factors": "all"}})
    one = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2, "factors": "one"}})
    assert run_id(before) == run_id(same) != run_id(one)


def test_bounded_one_factor_episodes_take_each_quantity_to_the_end_of_its_range() -> None:
    keys = {"floor_step": 0.005, "factors": "one", "push": 0.04, "noise": 0.02, "delay": 2}
    drawn = scenarios.scenarios(_config(5, episodes=18, **keys))
    bounds = scenarios.scenarios(_config(5, episodes=18, magnitudes="bounds", **keys))
    rb = _config(episodes=1, magnitudes="bounds", **keys).robustness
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
    with pytest.raises(ConfigError, match=r'needs robustness\.factors = "one"'):
        _config(episodes=1, magnitudes="bounds")
    before = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2, "factors": "one"}})
    neutral = config_mod.load(
        preset="quick",
        overrides={"robustness": {"episodes": 2, "factors": "one", "magnitudes": "drawn", "phase1": True}},
    )
    assert run_id(before) == run_id(neutral)
    phase2_only = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2, "phase1": False}})
    assert plan.evaluated_in(phase2_only, 1).robustness.episodes == 0


def test_a_redrawn_run_takes_a_draw_of_its_own_in_each_generation_and_draw_0_is_the_run_s() -> None:
    cfg = _config(episodes=4, factors="one", magnitudes="bounds", floor_step=0.005, redraw="generation")
    fixed = scenarios.scenarios(_config(episodes=4, factors="one", magnitudes="bounds", floor_step=0.005))
    assert scenarios.scenarios(cfg) == fixed  # the run's own config draws what a fixed run draws
    lists = {
        (phase, g): scenarios.scenarios(plan.evaluated_in(cfg, phase, g))
        for phase in (1, 2)
        for g in (0, 1, 5)
    }
    places = {(key, s.push_time, s.floor_step_ahead) for key, drawn in lists.items() for s in drawn}
    # every generation draws anew: no two generations (or phases) share a push time or step place
    assert len({(t, a) for _, t, a in places}) == len(places) == 6 * 4
    for drawn in lists.values():  # each draw is of the same kinds, at the same bounds
        assert [s.kind for s in drawn] == [s.kind for s in fixed]
        assert [s.push_impulse for s in drawn] == [s.push_impulse for s in fixed]
    assert plan.evaluated_in(cfg, 2, 1) == plan.evaluated_in(cfg, 2, 1)  # the same generation: the same draw
    assert plan.evaluated_in(cfg, 2).robustness.draw == plan.generation_draw(2, cfg.phase2.generations - 1)
    assert plan.undrawn(plan.evaluated_in(cfg, 2, 3)) == cfg
    # phase 1 on the nominal episode only draws nothing to redraw
    nominal_first = _config(episodes=4, redraw="generation", phase1=False)
    assert plan.evaluated_in(nominal_first, 1, 3).robustness.episodes == 0
    with pytest.raises(ConfigError, match=r"robustness\.draw = 3 with robustness\.redraw"):
        _config(episodes=4, redraw="generation", draw=3)
    other = _config(episodes=4, draw=3)  # another fixed draw of the same distribution
    assert scenarios.scenarios(other) != scenarios.scenarios(_config(episodes=4))
    neutral = config_mod.load(
        preset="quick", overrides={"robustness": {"episodes": 2, "redraw": "never", "draw": 0}}
    )
    before = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2}})
    assert run_id(before) == run_id(neutral) and plan.evaluated_in(neutral, 2) is neutral


def test_scaled_falls_take_phase_2_s_objectives_times_the_time_up_in_each_episode() -> None:
    kept = _config(episodes=3, factors="one", magnitudes="bounds", combine="worst")
    scaled = dataclasses.replace(kept, robustness=dataclasses.replace(kept.robustness, falls="scaled"))
    bits = Blueprint(kept).layout.random(30, np.random.default_rng(5))
    nominal, perturbed = scenarios.episodes(kept, bits, 1)
    runs = (nominal, *perturbed)
    up = [np.where(r.status == Status.TIME_LIMIT, 1.0, r.end_time / kept.sim.episode_seconds) for r in runs]
    values = [objectives.evaluate(r) for r in runs]
    _, got = scenarios.simulate(scaled, bits, 1)
    _, paper = scenarios.simulate(kept, bits, 1)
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


def test_scaled_falls_need_robust_evaluation_and_kept_keeps_an_earlier_run_id() -> None:
    with pytest.raises(ConfigError, match=r'robustness\.falls = "scaled" acts on robust evaluation only'):
        _config(falls="scaled")
    before = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2}})
    neutral = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2, "falls": "kept"}})
    scaled = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2, "falls": "scaled"}})
    assert run_id(before) == run_id(neutral) != run_id(scaled)


def test_a_staircase_puts_one_rise_in_each_part_and_one_rise_draws_what_it_drew() -> None:
    one = scenarios.scenarios(_config(episodes=6, floor_step=0.005))
    assert one == scenarios.scenarios(_config(episodes=6, floor_step=0.005, floor_rises=1))
    stairs = scenarios.scenarios(_config(episodes=6, floor_step=0.005, floor_rises=4))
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
    with pytest.raises(ConfigError, match=r"robustness\.floor_rises = 2 is the floor step's rises"):
        _config(episodes=1, floor_rises=2)


def test_phase_1_s_floor_steps_perturb_the_floor_alone_and_leave_phase_2_as_it_was() -> None:
    keys = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "phase1": False, "floor_step": 0.005}
    cfg = _config(**keys, phase1_floor_steps=2, floor_rises=2)
    phase1 = scenarios.scenarios(plan.evaluated_in(cfg, 1))
    assert len(phase1) == 2 and {s.kind for s in phase1} == {"floor step"}
    for s in phase1:  # the full step (bounds), two rises, and nothing else perturbed
        assert s.floor_step == 0.005 and len(s.floor_step_more) == 1
        assert dataclasses.replace(s, floor_step=0.0, floor_step_ahead=0.0, floor_step_more=()) == (
            dataclasses.replace(
                scenarios.UNPERTURBED, kind="floor step", push_time=s.push_time, noise_seed=s.noise_seed
            )
        )
    # phase 2: the run's nine episodes, as without the key
    without = _config(**keys, floor_rises=2)
    assert plan.evaluated_in(cfg, 2) is cfg and scenarios.scenarios(cfg) == scenarios.scenarios(without)
    assert plan.evaluated_in(without, 1).robustness.episodes == 0  # the paper's phase 1: nominal only
    assert run_id(_config(**keys, phase1_floor_steps=0, floor_rises=1)) == run_id(_config(**keys))
    for wrong, message in (
        ({**keys, "phase1": True}, "set robustness.phase1 = false"),
        ({**keys, "episodes": 0, "factors": "all", "magnitudes": "drawn"}, "set robustness.phase1 = false"),
        ({**keys, "floor_step": 0.0}, "needs a floor step"),
    ):
        with pytest.raises(ConfigError, match=rf"robustness\.phase1_floor_steps = 1 .*{message}"):
            _config(**wrong, phase1_floor_steps=1)


def test_phase_1_s_floor_steps_lower_a_walker_s_distance_by_its_step_episodes() -> None:
    # the shipped walker (2.04 m) on a two-rise staircase: it climbs it, a little less far
    robot = EvolvedRobot.from_document(*_example())
    keys = {"episodes": 1, "factors": "one", "phase1": False, "floor_step": 0.005}
    doc = {
        **config_mod.to_dict(robot.config),
        "robustness": {**keys, "phase1_floor_steps": 1, "floor_rises": 2},
    }
    cfg = config_mod.from_dict(config_mod.Config, doc, "config")
    bits = genome.from_hex(robot.doc["genome"], Blueprint(cfg).layout.total_bits)[None, :]
    phase1 = plan.evaluated_in(cfg, 1)
    nominal, (stairs,) = scenarios.episodes(phase1, bits, 1)
    _, combined = scenarios.simulate(phase1, bits, 1)
    assert nominal.distance[0] == pytest.approx(2.040, abs=1e-3)
    assert 0.5 * nominal.distance[0] < stairs.distance[0] < nominal.distance[0]
    assert combined["distance"][0] == pytest.approx((nominal.distance[0] + stairs.distance[0]) / 2)


def test_redraw_phase1_draws_phase_1_s_episodes_by_generation_and_keeps_phase_2_s_fixed() -> None:
    keys = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "phase1": False, "floor_step": 0.005}
    cfg = _config(**keys, phase1_floor_steps=1, floor_rises=2, redraw="phase1")
    fixed = _config(**keys, phase1_floor_steps=1, floor_rises=2)
    phase1 = [scenarios.scenarios(plan.evaluated_in(cfg, 1, g)) for g in (0, 1, 2)]
    assert len({s[0].floor_step_ahead for s in phase1}) == 3  # a staircase of its own each generation
    assert all(s[0].kind == "floor step" and s[0].floor_step == 0.005 for s in phase1)
    assert (
        plan.evaluated_in(cfg, 1, 0).robustness.redrawn
        and not plan.evaluated_in(cfg, 2, 0).robustness.redrawn
    )
    # phase 2: the run's fixed episodes, the same in every generation and as without the key
    assert scenarios.scenarios(plan.evaluated_in(cfg, 2, 5)) == scenarios.scenarios(
        plan.evaluated_in(fixed, 2, 5)
    )
    assert scenarios.scenarios(plan.evaluated_in(cfg, 2, 0)) == scenarios.scenarios(
        plan.evaluated_in(cfg, 2, 7)
    )
    with pytest.raises(
        ConfigError, match=r'robustness\.redraw = "phase1" draws phase 1\'s .* phase 1 has none'
    ):
        _config(**keys, redraw="phase1")
    with pytest.raises(ConfigError, match=r'robustness\.draw = 3 with robustness\.redraw = "phase1"'):
        _config(**keys, phase1_floor_steps=1, redraw="phase1", draw=3)


def test_push_episodes_follow_the_run_s_episodes_on_their_own_stream_both_ways_at_full_push() -> None:
    base = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "push": 0.07}
    without, with_pushes = _config(**base), _config(**base, push_episodes=6)
    first, both = scenarios.scenarios(without), scenarios.scenarios(with_pushes)
    assert len(first) == 9 and len(both) == 15 and both[:9] == first  # the other draws as they were
    pushes = both[9:]
    assert [s.kind for s in pushes] == ["push forward", "push backward"] * 3
    assert [s.push_impulse for s in pushes] == [0.07, -0.07] * 3
    window = with_pushes.robustness.push_window
    assert all(window[0] <= s.push_time <= window[1] for s in pushes)
    assert len({s.push_time for s in pushes}) == 6  # each its own time
    # nothing but the push perturbed
    assert all(
        dataclasses.replace(s, push_time=0.0, push_impulse=0.0, kind="all") == scenarios.UNPERTURBED
        for s in pushes
    )
    assert scenarios.scenarios(_config(seed=1, **base, push_episodes=6))[9:] != pushes  # the seed's own
    assert with_pushes.robustness.perturbed_episodes == 15 and without.robustness.perturbed_episodes == 9
    # drawn magnitudes: a strength up to the full push, the direction still in turn
    drawn = scenarios.scenarios(_config(episodes=2, push=0.07, push_episodes=4))[2:]
    assert all(0 < s.push_impulse * (1 if i % 2 == 0 else -1) <= 0.07 for i, s in enumerate(drawn))
    assert [s.push_time for s in drawn] == [
        s.push_time for s in scenarios.scenarios(_config(episodes=2, push_episodes=4))[2:]
    ]


def test_push_episodes_need_robust_evaluation_a_push_and_keep_phase_1_nominal_where_it_is() -> None:
    for wrong in ({"episodes": 0, "push_episodes": 2}, {"episodes": 2, "push": 0.0, "push_episodes": 2}):
        with pytest.raises(ConfigError, match=r"robustness\.push_episodes = 2 adds push episodes"):
            _config(**wrong)
    cfg = _config(episodes=3, phase1=False, push_episodes=2, floor_step=0.005, phase1_floor_steps=1)
    # phase 1 its floor-step episode alone; phase 2 the three and the two pushes after them
    assert [s.kind for s in scenarios.scenarios(plan.evaluated_in(cfg, 1))] == ["floor step"]
    assert [s.kind for s in scenarios.scenarios(plan.evaluated_in(cfg, 2))][3:] == [
        "push forward",
        "push backward",
    ]
    before = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2}})
    neutral = config_mod.load(preset="quick", overrides={"robustness": {"episodes": 2, "push_episodes": 0}})
    assert run_id(before) == run_id(neutral) != run_id(_config(episodes=2, push_episodes=2))


def test_phase1_push_episodes_push_alone_after_phase_1_s_floor_steps() -> None:
    keys = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "phase1": False, "floor_step": 0.005}
    stairs = {**keys, "push": 0.07, "phase1_floor_steps": 1, "floor_rises": 2}
    cfg, without = _config(**stairs, phase1_push_episodes=2), _config(**stairs)
    phase1, before = (
        scenarios.scenarios(plan.evaluated_in(cfg, 1)),
        scenarios.scenarios(plan.evaluated_in(without, 1)),
    )
    # the floor step first, as without the key, then the full push forward and backward alone
    assert [s.kind for s in phase1] == ["floor step", "push forward", "push backward"]
    assert phase1[:1] == before and len(before) == 1
    assert [s.push_impulse for s in phase1[1:]] == [0.07, -0.07]
    assert all(
        dataclasses.replace(s, push_time=0.0, push_impulse=0.0, kind="all") == scenarios.UNPERTURBED
        for s in phase1[1:]
    )
    # the same draws as phase 2's push episodes of the same count: one stream for the push episodes
    phase2_pushes = scenarios.scenarios(plan.evaluated_in(_config(**stairs, push_episodes=2), 2))[9:]
    assert [s.push_time for s in phase1[1:]] == [s.push_time for s in phase2_pushes]
    assert plan.evaluated_in(cfg, 1).robustness.perturbed_episodes == 3
    # phase 2 as without the key, and a run without it hashes as before the key came
    assert scenarios.scenarios(plan.evaluated_in(cfg, 2)) == scenarios.scenarios(
        plan.evaluated_in(without, 2)
    )
    assert run_id(_config(**stairs, phase1_push_episodes=0)) == run_id(without) != run_id(cfg)


def test_phase1_push_episodes_are_drawn_anew_with_phase_1_s_staircase_and_wait_for_its_generation() -> None:
    keys = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "phase1": False, "floor_step": 0.005}
    stairs = {**keys, "push": 0.07, "phase1_floor_steps": 1, "redraw": "phase1", "phase1_push_episodes": 2}
    cfg = _config(**stairs, phase1_push_from=2)
    assert plan.evaluated_in(cfg, 1, 1).robustness.perturbed_episodes == 1  # the staircase alone before it
    times = [
        tuple(s.push_time for s in scenarios.scenarios(plan.evaluated_in(cfg, 1, g))[1:]) for g in (2, 3, 4)
    ]
    assert len(set(times)) == 3  # each generation its own push times
    # phase 2's fixed episodes, the same as without phase 1's pushes
    assert scenarios.scenarios(plan.evaluated_in(cfg, 2, 0)) == scenarios.scenarios(
        plan.evaluated_in(_config(**{**stairs, "phase1_push_episodes": 0}), 2, 0)
    )


def test_phase1_push_from_keeps_phase_1_s_pushes_out_of_its_first_generations_its_staircase_kept() -> None:
    keys = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "phase1": False, "floor_step": 0.005}
    stairs = {**keys, "push": 0.07, "phase1_floor_steps": 1, "redraw": "phase1", "phase1_push_episodes": 2}
    cfg, floor_only = _config(**stairs, phase1_push_from=3), _config(**{**stairs, "phase1_push_episodes": 0})
    kinds = {g: [s.kind for s in scenarios.scenarios(plan.evaluated_in(cfg, 1, g))] for g in (0, 2, 3, 4)}
    assert kinds[0] == kinds[2] == ["floor step"]
    assert kinds[3] == kinds[4] == ["floor step", "push forward", "push backward"]
    for g in (0, 2, 3, 4):  # the staircase each generation draws, pushes or not
        here, alone = (
            scenarios.scenarios(plan.evaluated_in(cfg, 1, g)),
            scenarios.scenarios(plan.evaluated_in(floor_only, 1, g)),
        )
        assert here[:1] == alone
    assert (
        scenarios.scenarios(plan.evaluated_in(cfg, 1, 3))[1:]
        == scenarios.scenarios(plan.evaluated_in(_config(**stairs), 1, 3))[1:]
    )  # from its generation on, the pushes of pushes from generation 0
    assert scenarios.scenarios(plan.evaluated_in(cfg, 2)) == scenarios.scenarios(
        plan.evaluated_in(floor_only, 2)
    )
    assert run_id(_config(**stairs, phase1_push_from=0)) == run_id(_config(**stairs)) != run_id(cfg)
    assert [plan.evaluated_in(cfg, 1, g).robustness.perturbed_episodes for g in (1, 2, 3)] == [1, 1, 3]
    assert plan.undrawn(plan.evaluated_in(cfg, 1, 3)) in plan.simulated_under(cfg)


def test_phase1_pushed_floor_steps_adds_staircases_with_the_pushes_the_first_the_one_drawn_anyway() -> None:
    keys = {"episodes": 9, "factors": "one", "magnitudes": "bounds", "phase1": False, "floor_step": 0.005}
    stairs = {**keys, "push": 0.07, "phase1_floor_steps": 1, "redraw": "phase1", "phase1_push_episodes": 2}
    later = {**stairs, "phase1_push_from": 3}
    cfg, without = _config(**later, phase1_pushed_floor_steps=3), _config(**later)
    kinds = {g: [s.kind for s in scenarios.scenarios(plan.evaluated_in(cfg, 1, g))] for g in (0, 2, 3, 4)}
    assert kinds[0] == kinds[2] == ["floor step"]  # before the pushes: one staircase, as without the key
    assert kinds[3] == kinds[4] == ["floor step"] * 3 + ["push forward", "push backward"]
    for g in (0, 2):
        assert scenarios.scenarios(plan.evaluated_in(cfg, 1, g)) == scenarios.scenarios(
            plan.evaluated_in(without, 1, g)
        )
    for g in (3, 4):
        here, before = (
            scenarios.scenarios(plan.evaluated_in(cfg, 1, g)),
            scenarios.scenarios(plan.evaluated_in(without, 1, g)),
        )
        assert here[:1] == before[:1] and here[3:] == before[1:]  # the same staircase and pushes, two more
        assert len({s.floor_step_ahead for s in here[:3]}) == 3  # each staircase its own place
    assert plan.evaluated_in(cfg, 1, 4).robustness.perturbed_episodes == 5
    assert scenarios.scenarios(plan.evaluated_in(cfg, 2)) == scenarios.scenarios(
        plan.evaluated_in(without, 2)
    )
    assert run_id(_config(**later, phase1_pushed_floor_steps=0)) == run_id(without) != run_id(cfg)
    assert plan.undrawn(plan.evaluated_in(cfg, 1, 2)) in plan.simulated_under(cfg)
    assert plan.undrawn(plan.evaluated_in(cfg, 1, 4)) in plan.simulated_under(cfg)
    with pytest.raises(
        ConfigError, match=r"robustness\.phase1_pushed_floor_steps = 3 .*set robustness\.phase1_push_from"
    ):
        _config(**stairs, phase1_pushed_floor_steps=3)


def test_phase1_push_from_needs_push_episodes_a_redraw_and_a_phase_1_generation_past_the_staircase() -> None:
    keys = {"episodes": 9, "factors": "one", "phase1": False, "floor_step": 0.005, "push": 0.07}
    stairs = {**keys, "phase1_floor_steps": 1, "redraw": "phase1"}
    for wrong, message in (
        (stairs, r"set robustness\.phase1_push_episodes above 0 \(it is 0\)"),
        ({**stairs, "phase1_push_episodes": 2, "redraw": "never"}, r'robustness\.redraw to "phase1"'),
        ({**stairs, "phase1_push_episodes": 2, "phase1_push_from": 100}, r"past phase 1's last generation"),
    ):
        with pytest.raises(
            ConfigError,
            match=rf"robustness\.phase1_push_from = {wrong.get('phase1_push_from', 3)} .*{message}",
        ):
            _config(**{"phase1_push_from": 3, **wrong})


def test_phase1_push_episodes_need_phase_1_s_floor_steps_and_a_push() -> None:
    keys = {"episodes": 9, "factors": "one", "phase1": False, "floor_step": 0.005, "push": 0.07}
    for wrong, message in (
        ({**keys}, r"set robustness\.phase1_floor_steps above 0 \(it is 0\)"),
        ({**keys, "phase1_floor_steps": 1, "push": 0.0}, r"robustness\.push above 0 \(it is 0\.0\)"),
    ):
        with pytest.raises(ConfigError, match=rf"robustness\.phase1_push_episodes = 2 .*{message}"):
            _config(**wrong, phase1_push_episodes=2)


def test_separate_pushes_keep_the_push_out_of_the_run_s_episodes_and_in_its_push_episodes() -> None:
    one = {"episodes": 10, "factors": "one", "push": 0.07, "push_episodes": 2}
    kinds = [s.kind for s in scenarios.scenarios(_config(**one, pushes="separate"))]
    assert "push forward" not in kinds[:10] and kinds[10:] == ["push forward", "push backward"]
    drawn = scenarios.scenarios(_config(episodes=4, push=0.07, push_episodes=2, pushes="separate"))
    plain = scenarios.scenarios(_config(episodes=4, push=0.07, push_episodes=2))
    assert all(s.push_impulse == 0.0 for s in drawn[:4]) and any(s.push_impulse != 0.0 for s in plain[:4])
    # everything else drawn as the run without it draws it
    assert [dataclasses.replace(s, push_impulse=0.0) for s in plain] == [
        dataclasses.replace(s, push_impulse=0.0) for s in drawn
    ]
    alone = r'robustness\.pushes = "separate" pushes in the push episodes alone'
    with pytest.raises(ConfigError, match=alone):
        _config(episodes=4, push=0.07, pushes="separate")
