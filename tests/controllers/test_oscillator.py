from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bipedevo.config import OscillatorConfig
from bipedevo.controllers import MatsuokaOscillator
from bipedevo.controllers.oscillator import NEURONS
from bipedevo.simulation.morphology import Morphology

TAU_U, TAU_V, BETA, W_PAIR, U0 = 0.05, 0.6, 2.5, 2.0, 1.0


def _oscillator():
    return MatsuokaOscillator(OscillatorConfig(), Morphology("B", 0.13, torque_limit=2.0))


def _genes(n: int, feedback: float = 0.0, couple: float = 0.0) -> dict[str, np.ndarray]:
    per_type = lambda v: np.full((n, 2), v)  # noqa: E731
    return {
        "tau_u": per_type(TAU_U),
        "tau_v": per_type(TAU_V),
        "beta": per_type(BETA),
        "tonic": per_type(U0),
        "w_pair": per_type(W_PAIR),
        "gain": per_type(1.0),
        "c_hips": np.full(n, couple),
        "c_knees": np.full(n, couple),
        "c_hip_knee": np.full(n, couple),
        "c_knee_hip": np.full(n, couple),
        "feedback": np.full((n, 2, 6), feedback),
        "initial_u": np.tile([0.1, 0.0], (n, NEURONS // 2)),
    }


def _metrics(t: np.ndarray, x: np.ndarray, y_flexor: np.ndarray) -> tuple[float, float]:
    """Mean period from upward zero crossings of x, and the flexor output's peak-to-peak."""
    late = t > 3.0  # past the transient
    t, x, y_flexor = t[late], x[late], y_flexor[late]
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    return float(np.mean(np.diff(crossings))), float(y_flexor.max() - y_flexor.min())


def _simulate(dt: float, seconds: float = 10.0) -> tuple[float, float]:
    osc = _oscillator()
    params = osc.params(_genes(1), np.array([2.0]))
    state = osc.init_state(params)
    obs = np.zeros((1, 7))
    ts, xs, ys = [], [], []
    for k in range(round(seconds / dt)):
        _torque, state = osc.act(params, obs, state, dt)
        y = np.maximum(state[0, :2], 0.0)
        ts.append((k + 1) * dt)
        xs.append(y[0] - y[1])
        ys.append(y[0])
    return _metrics(np.array(ts), np.array(xs), np.array(ys))


def _reference(seconds: float = 10.0) -> tuple[float, float]:
    """The same half-centre, written out from Matsuoka's equations and solved to 1e-10."""

    def rhs(_t: float, z: np.ndarray) -> list[float]:
        u1, u2, v1, v2 = z
        y1, y2 = max(u1, 0.0), max(u2, 0.0)
        return [
            (-u1 - W_PAIR * y2 - BETA * v1 + U0) / TAU_U,
            (-u2 - W_PAIR * y1 - BETA * v2 + U0) / TAU_U,
            (-v1 + y1) / TAU_V,
            (-v2 + y2) / TAU_V,
        ]

    t = np.arange(1, int(seconds / 1e-3) + 1) * 1e-3
    sol = solve_ivp(
        rhs,
        (0, seconds),
        [0.1, 0.0, 0.0, 0.0],
        method="DOP853",
        t_eval=t,
        rtol=1e-10,
        atol=1e-12,
        max_step=1e-3,
    )
    y1, y2 = np.maximum(sol.y[0], 0), np.maximum(sol.y[1], 0)
    return _metrics(sol.t, y1 - y2, y1)


def test_an_isolated_half_centre_oscillates_as_the_exact_solution_does() -> None:
    period, amplitude = _simulate(0.005)
    ref_period, ref_amplitude = _reference()
    assert 0.2 < ref_period < 3.0 and ref_amplitude > 0.1  # it does oscillate
    assert period == pytest.approx(ref_period, rel=0.01)
    assert amplitude == pytest.approx(ref_amplitude, rel=0.01)


def test_halving_the_control_timestep_changes_the_period_by_under_one_percent() -> None:
    coarse, _ = _simulate(0.005)
    fine, _ = _simulate(0.0025)
    assert coarse == pytest.approx(fine, rel=0.01)


def test_with_zero_feedback_the_output_ignores_the_body(rng) -> None:
    osc = _oscillator()
    params = osc.params(_genes(2, feedback=0.0, couple=0.3), np.array([2.0, 2.0]))
    state = osc.init_state(params)
    for _ in range(400):
        obs = np.stack([np.zeros(7), rng.uniform(-2, 2, 7)])  # two bodies, wildly different
        torque, state = osc.act(params, obs, state, 0.005)
        np.testing.assert_array_equal(torque[0], torque[1])
    params_fb = osc.params(_genes(2, feedback=0.5, couple=0.3), np.array([2.0, 2.0]))
    state = osc.init_state(params_fb)
    obs = np.stack([np.zeros(7), np.ones(7)])
    torque, state = osc.act(params_fb, obs, state, 0.005)
    assert not np.array_equal(torque[0], torque[1])  # with feedback it does not


def test_torques_stay_within_the_limit_and_rows_are_independent(rng) -> None:
    osc = _oscillator()
    genes = {f.name: rng.uniform(f.low, f.high, (50, *f.shape)) for f in osc.genome_fields()}
    params = osc.params(genes, np.full(50, 2.0))
    state = osc.init_state(params)
    single = osc.init_state(params.take(np.array([7])))
    for _ in range(200):
        obs = rng.uniform(-1, 1, (50, 7))
        torque, state = osc.act(params, obs, state, 0.005)
        t7, single = osc.act(params.take(np.array([7])), obs[7:8], single, 0.005)
        assert np.abs(torque).max() <= 2.0
        np.testing.assert_array_equal(t7[0], torque[7])


def test_genome_size_is_near_the_papers_three_hundred_bits() -> None:
    from bipedevo.config import BodyConfig, Config, ControllerConfig
    from bipedevo.evaluation.phenotype import Blueprint

    bp = Blueprint(Config(body=BodyConfig(model="B"), controller=ControllerConfig(kind="oscillator")))
    assert bp.layout.total_bits == 310
