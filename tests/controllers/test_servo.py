"""The servo drive, the posture reflex and the phase reset of model B's oscillator."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np

from bipedevo.config import OscillatorConfig
from bipedevo.controllers import MatsuokaOscillator, servo
from bipedevo.controllers.oscillator import _MIRROR, NEURONS
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_names

N_OBS = len(observation_names(Morphology("B", 0.13).actuated_joints))
# observation columns exchanged with the legs: joints and rates reversed, feet swapped
OBS_MIRROR = np.array([3, 2, 1, 0, 5, 4, 6, 7, 11, 10, 9, 8, 12, 14, 13])


MECHANISMS = ("drive", "thigh_angle", "posture", "phase_reset", "placement", "phase_reset_swing")


def _controller(**cfg: object) -> MatsuokaOscillator:
    """The oscillator with these mechanisms (and settings): a config names only the paper's
    set and servo-v1's, and each mechanism is tested here alone, as the controller composes them."""
    base = OscillatorConfig()
    fields = {f.name: getattr(base, f.name) for f in dataclasses.fields(base)}
    mechanisms = {name: getattr(base, name) for name in MECHANISMS}
    config = SimpleNamespace(**{**fields, **mechanisms, **cfg})
    return MatsuokaOscillator(config, Morphology("B", 0.13, torque_limit=2.0))  # type: ignore[arg-type]


def _random_genes(osc: MatsuokaOscillator, n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    return {f.name: rng.uniform(f.low, f.high, (n, *f.shape)) for f in osc.genome_fields()}


def _obs(rng: np.random.Generator, n: int) -> np.ndarray:
    obs = rng.normal(0.0, 0.3, (n, N_OBS))
    obs[:, 4:6] = rng.uniform(0.0, 1.0, (n, 2))  # foot forces are never negative
    return obs


def test_servo_drive_is_a_pd_toward_the_bias_when_the_oscillator_is_silent(rng: np.random.Generator) -> None:
    osc = _controller(drive="servo", thigh_angle="absolute")
    genes = _random_genes(osc, 3, rng)
    genes["initial_u"][:] = 0.0
    genes["tonic"][:] = 0.0  # no input, no output: y = 0 for the whole step
    genes["feedback"][:] = 0.0
    params = osc.params(genes, np.full(3, 100.0))
    obs = _obs(rng, 3)
    torque, _ = osc.act(params, obs, osc.init_state(params), 0.005)
    hip_abs = obs[:, [1, 2]] - obs[:, [6]]
    hip_rate_abs = obs[:, [9, 10]] - obs[:, [7]]
    kp, kd = genes["servo_kp"], np.stack([genes["hip_kd"], genes["knee_kd"]], 1)
    expected_hips = kp[:, [0]] * (genes["hip_bias"][:, None] - hip_abs) - kd[:, [0]] * hip_rate_abs
    knee_error = genes["knee_bias"][:, None] - obs[:, [0, 3]]
    expected_knees = kp[:, [1]] * knee_error - kd[:, [1]] * obs[:, [8, 11]]
    np.testing.assert_allclose(torque[:, [1, 2]], expected_hips, rtol=1e-12)
    np.testing.assert_allclose(torque[:, [0, 3]], expected_knees, rtol=1e-12)


def test_posture_gives_the_trunk_exactly_its_torque_in_single_stance(rng: np.random.Generator) -> None:
    torque = rng.normal(0.0, 1.0, (4, 4))
    obs = _obs(rng, 4)
    obs[:2, 4:6] = [1.0, 0.0]  # left stance
    obs[2:, 4:6] = [0.0, 0.7]  # right stance
    posture = rng.uniform(0.0, 5.0, (4, 3))
    out = servo.with_posture(torque, obs, posture, servo.stance_shares(obs))
    trunk = -(posture[:, 0] * (obs[:, 6] - posture[:, 2]) + posture[:, 1] * obs[:, 7])
    # the hips' reactions on the trunk add up to the posture torque
    np.testing.assert_allclose(out[:, 1] + out[:, 2], trunk, rtol=1e-12, atol=1e-12)
    # the swing hip keeps its own torque; the knees are untouched
    np.testing.assert_array_equal(out[:2, 2], torque[:2, 2])
    np.testing.assert_array_equal(out[2:, 1], torque[2:, 1])
    np.testing.assert_array_equal(out[:, [0, 3]], torque[:, [0, 3]])


def test_posture_is_off_in_flight(rng: np.random.Generator) -> None:
    torque = rng.normal(0.0, 1.0, (2, 4))
    obs = _obs(rng, 2)
    obs[:, 4:6] = 0.0
    share = servo.stance_shares(obs)
    np.testing.assert_array_equal(servo.with_posture(torque, obs, np.ones((2, 3)), share), torque)


def test_every_mechanism_keeps_the_controller_mirror_symmetric(rng: np.random.Generator) -> None:
    """The same state with the legs exchanged gives the same action on the other leg (Fig. 5)."""
    osc = _controller(drive="servo", thigh_angle="absolute", posture=True, phase_reset=True)
    genes = _random_genes(osc, 5, rng)
    params = osc.params(genes, np.full(5, 2.0))
    obs = _obs(rng, 5)
    air = rng.uniform(0, 0.05, (5, 2))
    stance = np.array([[-1.0], [0.0], [1.0], [0.0], [1.0]])
    state = np.concatenate([rng.normal(0, 1, (5, 2 * NEURONS)), air, stance], axis=1)
    mirrored_stance = np.where(stance < 0, stance, 1 - stance)
    mirrored_state = np.concatenate([state[:, _MIRROR], air[:, ::-1], mirrored_stance], axis=1)
    torque, new = osc.act(params, obs, state, 0.005)
    torque_m, new_m = osc.act(params, obs[:, OBS_MIRROR], mirrored_state, 0.005)
    np.testing.assert_allclose(torque_m, torque[:, ::-1], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(new_m[:, : 2 * NEURONS], new[:, _MIRROR], rtol=1e-9, atol=1e-12)


def test_phase_reset_restarts_the_neurons_mirrored_when_the_right_foot_lands(
    rng: np.random.Generator,
) -> None:
    osc = _controller(drive="servo", phase_reset=True, phase_reset_swing=0.1)
    genes = _random_genes(osc, 3, rng)
    params = osc.params(genes, np.full(3, 2.0))
    obs = _obs(rng, 3)
    obs[:, 4:6] = [[1.0, 0.5], [1.0, 0.5], [1.0, 0.0]]  # the right foot lands in rows 0 and 1
    state = np.concatenate([rng.normal(0, 1, (3, 2 * NEURONS)), np.zeros((3, 2)), np.zeros((3, 1))], 1)
    state[0, -2] = 0.2  # row 0: the right foot was in the air long enough
    state[1, -2] = 0.05  # row 1: a tap, not a swing
    reset = osc._reset_at_touchdown(params, obs, state)
    start = np.concatenate([params.initial_u, np.zeros_like(params.initial_u)], axis=1)
    np.testing.assert_array_equal(reset[0, : 2 * NEURONS], start[0, _MIRROR])
    np.testing.assert_array_equal(reset[1, : 2 * NEURONS], state[1, : 2 * NEURONS])
    np.testing.assert_array_equal(reset[2, : 2 * NEURONS], state[2, : 2 * NEURONS])
    np.testing.assert_array_equal(reset[:, -3:-1], np.zeros((3, 2)))  # both feet touch: air time 0
    np.testing.assert_array_equal(reset[:, -1], [1.0, 0.0, 0.0])  # only row 0's stance changed


def test_a_force_below_the_touch_threshold_is_no_touchdown(rng: np.random.Generator) -> None:
    """Sensor noise on an unloaded foot (a few hundredths of a body weight) neither lands it nor
    zeroes its time in the air; a force above the threshold does both."""
    osc = _controller(drive="servo", phase_reset=True, phase_reset_swing=0.1, touch_threshold=0.05)
    params = osc.params(_random_genes(osc, 2, rng), np.full(2, 2.0))
    obs = _obs(rng, 2)
    obs[:, 4:6] = [[1.0, 0.03], [1.0, 0.08]]  # the right foot reads 0.03 (noise) and 0.08 body weights
    state = np.concatenate([rng.normal(0, 1, (2, 2 * NEURONS)), np.zeros((2, 2)), np.zeros((2, 1))], 1)
    state[:, -2] = 0.2  # the right foot has swung long enough in both rows
    reset = osc._reset_at_touchdown(params, obs, state)
    start = np.concatenate([params.initial_u, np.zeros_like(params.initial_u)], axis=1)
    np.testing.assert_array_equal(reset[0, : 2 * NEURONS], state[0, : 2 * NEURONS])
    np.testing.assert_array_equal(reset[1, : 2 * NEURONS], start[1, _MIRROR])
    np.testing.assert_array_equal(reset[:, -2], [0.2, 0.0])  # the air time runs on under noise
    np.testing.assert_array_equal(reset[:, -1], [0.0, 1.0])
    with_zero = _controller(drive="servo", phase_reset=True, phase_reset_swing=0.1)
    assert with_zero._reset_at_touchdown(params, obs, state)[0, -1] == 1.0  # at 0 the noise lands it


def test_the_torque_drive_ignores_the_new_observation_columns(rng: np.random.Generator) -> None:
    """The first oscillator reads only the paper's 7 columns: earlier runs reproduce bit for bit."""
    osc = _controller()
    params = osc.params(_random_genes(osc, 4, rng), np.full(4, 2.0))
    obs = _obs(rng, 4)
    state = osc.init_state(params)
    torque, new = osc.act(params, obs, state, 0.005)
    torque_7, new_7 = osc.act(params, obs[:, :7], state, 0.005)
    np.testing.assert_array_equal(torque, torque_7)
    np.testing.assert_array_equal(new, new_7)
    assert state.shape[1] == 2 * NEURONS
