"""The Gymnasium environment: Gymnasium's own checker, and exactly the run's episode under the
evolved controller."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason="the gym extra is not installed")

from gymnasium.utils.env_checker import check_env  # noqa: E402

import bipedevo.gym  # noqa: E402, F401  (registers bipedevo/Biped-v0)
from bipedevo.interop.export import replay  # noqa: E402


def _episode(env, policy) -> dict:
    obs, info = env.reset(seed=0)
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        assert env.observation_space.contains(obs)
        total += reward
        if terminated or truncated:
            return {**info["episode_result"], "return": total, "terminated": terminated}


def test_the_environment_passes_gymnasiums_checker(exported: Path) -> None:
    env = gymnasium.make("bipedevo/Biped-v0", robot=exported)
    check_env(env.unwrapped, skip_render_check=True)


def test_the_evolved_controller_as_a_policy_reproduces_replay_exactly(exported: Path) -> None:
    env = gymnasium.make("bipedevo/Biped-v0", robot=exported).unwrapped
    robot, state = env.robot, env.robot.controller_state

    def evolved(obs: np.ndarray, info: dict) -> np.ndarray:
        nonlocal state
        torque, state = robot.act(info["controller_observation"][None, :], state)
        return torque[0] / env.torque_limit  # exact: the torque limits (1, 2 N·m) are powers of two

    got = _episode(env, evolved)
    expected = replay(exported)
    # the environment steps as the NumPy loop does; the run's compiled loop agrees with it to the
    # kernels' rounding (docs/engine.md), so: the same episode, the distance to 1e-9
    assert got["distance"] == pytest.approx(expected["distance"], rel=1e-9, abs=1e-12)
    assert got["n_steps"] == expected["n_steps"]
    assert got["status"] == expected["status"]
    assert got["sim_time"] == expected["sim_time"]
    assert got["terminated"] == (expected["status"] in ("fell", "airborne"))


def test_reward_terms_are_named_and_add_up(exported: Path) -> None:
    env = gymnasium.make("bipedevo/Biped-v0", robot=exported, torque_weight=0.5)
    env.reset(seed=1)
    _obs, reward, _term, _trunc, info = env.step(np.full(env.action_space.shape, 0.25))
    terms = info["reward_forward"] + info["reward_torque"] + info["reward_alive"]
    assert reward == pytest.approx(terms)
    limit = env.unwrapped.torque_limit
    assert info["reward_torque"] == pytest.approx(-0.5 * 0.25 * limit * env.action_space.shape[0])


def test_reset_noise_draws_from_the_seed(exported: Path) -> None:
    env = gymnasium.make("bipedevo/Biped-v0", robot=exported, reset_noise_scale=0.05)
    a, _ = env.reset(seed=3)
    b, _ = env.reset(seed=3)
    c, _ = env.reset(seed=4)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_the_residual_policy_example_improves_on_or_keeps_the_evolved_return(
    exported: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import runpy

    example = Path(__file__).resolve().parents[2] / "examples" / "gym_residual.py"
    results = runpy.run_path(str(example))["main"](str(exported), iterations=3)
    assert results["residual"]["return"] >= results["evolved"]["return"]
    assert results["evolved"]["distance"] == pytest.approx(replay(exported)["distance"], rel=1e-9, abs=1e-12)
    assert capsys.readouterr().out.count("return") == 2


def test_termination_options_let_a_random_policy_run_on_for_learning(exported: Path) -> None:
    import gymnasium

    from bipedevo.interop.gym_env import BipedEnv, register_envs
    from bipedevo.interop.robot import load_robot

    def episode(env: BipedEnv, seed: int) -> tuple[int, bool, bool]:
        env.reset(seed=seed)
        env.action_space.seed(seed)
        steps, terminated, truncated = 0, False, False
        while not (terminated or truncated):
            _, _, terminated, truncated, _ = env.step(env.action_space.sample())
            steps += 1
        return steps, terminated, truncated

    length = load_robot(exported).sim.control_steps
    paper = [episode(BipedEnv(exported), s) for s in range(3)]
    assert all(t and n < length for n, t, _ in paper)  # a random policy falls within the episode
    assert episode(BipedEnv(exported, termination="none"), 0) == (length, False, True)
    falls = episode(BipedEnv(exported, termination="falls"), 0)
    assert falls[0] >= paper[0][0] and (falls[1] or falls[0] == length)
    with pytest.raises(ValueError, match="termination 'sometimes' is not one of"):
        BipedEnv(exported, termination="sometimes")
    register_envs()
    assert gymnasium.spec("bipedevo/Biped-v0").max_episode_steps == 1000
    assert "termination" in (BipedEnv.__doc__ or "")


def test_the_evolved_policy_carries_its_own_state_and_is_the_controller(exported: Path) -> None:
    env = gymnasium.make("bipedevo/Biped-v0", robot=exported).unwrapped
    policy = env.evolved_policy()
    first = _episode(env, policy)
    again = _episode(env, policy)  # the reset set the policy's state back
    expected = replay(exported)
    assert first == again
    assert first["n_steps"] == expected["n_steps"] and first["status"] == expected["status"]
    assert first["distance"] == pytest.approx(expected["distance"], rel=1e-9, abs=1e-12)


# a servo body acts in its joints' ranges (radians, not [-1, 1]): its targets reach the servos
# exactly, so the evolved policy's episode is the replay's; Gymnasium recommends [-1, 1]
@pytest.mark.filterwarnings("ignore:.*symmetric and normalized space")
@pytest.mark.parametrize("model", ["A", "B", "C"])
def test_a_body_no_run_evolved_is_an_environment_for_learning_from_scratch(model: str) -> None:
    import bipedevo
    from bipedevo.interop.gym_env import BipedEnv

    body: dict = {"model": model}
    controller = {"A": "network", "B": "oscillator", "C": "pattern"}[model]
    if model == "C":
        body["actuator"] = "servo"
    cfg = bipedevo.load_config(preset="quick", overrides={"body": body, "controller": {"kind": controller}})
    env = BipedEnv.from_body(cfg, termination="none")
    check_env(env, skip_render_check=True)
    assert env.robot.morph.shank_length == pytest.approx(0.14, abs=0.002)  # the middle of its range
    obs, _ = env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        assert not terminated  # "none": a random policy's episode runs on to the time limit
        steps += 1
    assert steps == cfg.sim.control_steps and env.observation_space.contains(obs)
