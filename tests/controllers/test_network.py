from __future__ import annotations

import math

import numpy as np
import pytest

from bipedevo.config import NetworkConfig
from bipedevo.controllers import MirroredNetwork, mirror_maps
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_width


def _network(model: str, hidden: int = 10) -> tuple[MirroredNetwork, Morphology]:
    morph = Morphology(model, 0.14, torque_limit=1.0 if model == "A" else 2.0)
    return MirroredNetwork(NetworkConfig(hidden=hidden), morph), morph


def _random_params(net: MirroredNetwork, n: int, rng: np.random.Generator, limit: float):
    genes = {f.name: rng.uniform(f.low, f.high, (n, *f.shape)) for f in net.genome_fields()}
    return net.params(genes, np.full(n, limit))


def _random_obs(n: int, joints: int, rng: np.random.Generator, spatial: bool = False) -> np.ndarray:
    """Every observation column: angles, feet's forces, then the pitch, rates, speed, feet's distances
    (and a 3-D body's columns)."""
    angles, feet, rest = (
        rng.uniform(-1.5, 1.5, (n, joints)),
        rng.uniform(0, 2, (n, 2)),
        rng.uniform(-1, 1, (n, observation_width(joints, spatial) - joints - 2)),
    )
    return np.concatenate([angles, feet, rest], axis=1)


@pytest.mark.parametrize("model", ["A", "B", "C"])
def test_mirroring_the_state_mirrors_the_torques_exactly(model: str, rng) -> None:
    net, morph = _network(model)
    n, nj = 64, len(morph.actuated_joints)
    params = _random_params(net, n, rng, morph.torque_limit)
    obs = _random_obs(n, nj, rng, morph.spatial)
    obs_perm, obs_sign, tau_perm, tau_sign = mirror_maps(morph)
    torque, _ = net.act(params, obs, net.init_state(params), 0.005)
    mirrored, _ = net.act(params, obs[:, obs_perm] * obs_sign, net.init_state(params), 0.005)
    np.testing.assert_array_equal(mirrored, torque[:, tau_perm] * tau_sign)
    assert not np.allclose(mirrored, torque)  # the test is not vacuous


def test_model_a_mirror_exchanges_knees_and_negates_the_hip() -> None:
    perm, sign, tperm, tsign = mirror_maps(Morphology("A", 0.14))
    # angles, feet's forces, pitch, pitch rate | joint rates, speed, feet's distances from the hip
    assert perm.tolist() == [2, 1, 0, 4, 3, 5, 6, 9, 8, 7, 10, 12, 11]
    assert sign.tolist() == [1, -1, 1, 1, 1, 1, 1, 1, -1, 1, 1, 1, 1]
    assert tperm.tolist() == [2, 1, 0] and tsign.tolist() == [1, -1, 1]


def test_outputs_stay_within_the_torque_limits(rng) -> None:
    for model, limit in (("A", 1.0), ("B", 2.0)):
        net, morph = _network(model)
        params = _random_params(net, 200, rng, limit)
        obs = _random_obs(200, len(morph.actuated_joints), rng) * 1e3  # far outside the usual range
        torque, _ = net.act(params, obs, net.init_state(params), 0.005)
        assert np.abs(torque).max() <= limit
        assert np.abs(torque).max() > 0.9 * limit  # and the range is used


def test_a_hand_computed_network_gives_the_same_numbers() -> None:
    net, _morph = _network("A", hidden=1)
    w_hidden = np.array([[[0.5], [-1.0], [0.25], [2.0], [-0.5], [0.1]]])  # (1, 6 inputs, 1 hidden)
    w_out = np.array([[[0.8, -0.3, 0.4]]])  # (1, 1 hidden, 3 joints)
    params = net.params({"w_hidden": w_hidden, "w_out": w_out}, np.array([1.0]))
    obs = np.array([[0.3, -0.2, 0.6, 0.9, 0.1, 0.7]])  # the last (root pitch) is not an input
    torque, _ = net.act(params, obs, net.init_state(params), 0.005)

    sig = lambda a: 1 / (1 + math.exp(-a))  # noqa: E731
    s = 2 / math.pi
    x = [0.3 * s, -0.2 * s, 0.6 * s, 0.9, 0.1, 1.0]
    xm = [0.6 * s, 0.2 * s, 0.3 * s, 0.1, 0.9, 1.0]  # legs exchanged, hip negated
    w = [0.5, -1.0, 0.25, 2.0, -0.5, 0.1]
    h1 = sig(sum(a * b for a, b in zip(w, x, strict=False)))
    h2 = sig(sum(a * b for a, b in zip(w, xm, strict=False)))
    v = [0.8, -0.3, 0.4]
    # outputs from layer 2 use layer 1's output weights with the outputs exchanged (hip negated)
    a = [v[0] * h1 + v[2] * h2, v[1] * h1 - v[1] * h2, v[2] * h1 + v[0] * h2]
    expected = [2.0 * (sig(ai) - 0.5) for ai in a]
    np.testing.assert_allclose(torque[0], expected, rtol=1e-12)


def test_a_robot_s_torque_does_not_depend_on_its_batch(rng) -> None:
    net, _morph = _network("A")
    params = _random_params(net, 200, rng, 1.0)
    obs = _random_obs(200, 3, rng)
    full, _ = net.act(params, obs, net.init_state(params), 0.005)
    for i in (0, 1, 77, 199):
        rows = np.array([i])
        alone, _ = net.act(params.take(rows), obs[rows], np.zeros((1, 0)), 0.005)
        np.testing.assert_array_equal(alone[0], full[i])


def test_genome_size_is_near_the_papers_thousand_bits() -> None:
    net, _ = _network("A")
    bits = sum(f.total_bits for f in net.genome_fields())
    assert bits == 900  # (5 inputs + bias) x 10 hidden + 10 x 3 outputs, 10 bits each
