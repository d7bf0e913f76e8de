from __future__ import annotations

import math

import numpy as np
import pytest

from bipedevo.config import NetworkConfig
from bipedevo.controllers import MirroredNetwork, mirror_maps
from bipedevo.simulation.morphology import Morphology
from bipedevo.simulation.readout import observation_names, observation_width


def _network(model: str, hidden: int = 10) -> tuple[MirroredNetwork, Morphology]:
    morph = Morphology(model, 0.14, torque_limit=1.0 if model == "A" else 2.0)
    return MirroredNetwork(NetworkConfig(hidden=hidden), morph), morph


def _random_params(net: MirroredNetwork, n: int, rng: np.random.Generator, limit: float):
    genes = {f.name: rng.uniform(f.low, f.high, (n, *f.shape)) for f in net.genome_fields()}
    return net.params(genes, np.full(n, limit))


def _random_obs(n: int, joints: int, rng: np.random.Generator) -> np.ndarray:
    """Every observation column: angles, feet's forces, then the pitch, rates, speed, feet's distances."""
    angles, feet, rest = (
        rng.uniform(-1.5, 1.5, (n, joints)),
        rng.uniform(0, 2, (n, 2)),
        rng.uniform(-1, 1, (n, observation_width(joints) - joints - 2)),
    )
    return np.concatenate([angles, feet, rest], axis=1)


@pytest.mark.parametrize("model", ["A", "B"])
def test_mirroring_the_state_mirrors_the_torques_exactly(model: str, rng) -> None:
    net, morph = _network(model)
    n, nj = 64, len(morph.actuated_joints)
    params = _random_params(net, n, rng, morph.torque_limit)
    obs = _random_obs(n, nj, rng)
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


@pytest.mark.parametrize("model", ["A", "B"])
def test_balance_inputs_keep_the_mirror_exact(model: str, rng) -> None:
    morph = Morphology(model, 0.14, torque_limit=1.0 if model == "A" else 2.0)
    net = MirroredNetwork(NetworkConfig(hidden=4, inputs="paper+balance"), morph)
    params = _random_params(net, 64, rng, morph.torque_limit)
    obs = _random_obs(64, len(morph.actuated_joints), rng)
    perm, sign, tau_perm, tau_sign = mirror_maps(morph)
    torque, _ = net.act(params, obs, net.init_state(params), 0.005)
    mirrored, _ = net.act(params, obs[:, perm] * sign, net.init_state(params), 0.005)
    np.testing.assert_array_equal(mirrored, torque[:, tau_perm] * tau_sign)
    assert not np.allclose(mirrored, torque)


def test_balance_inputs_read_the_speed_and_the_feet_and_the_paper_inputs_do_not(rng) -> None:
    morph = Morphology("A", 0.14)
    names = observation_names(morph.actuated_joints)
    paper = MirroredNetwork(NetworkConfig(hidden=3), morph)
    balance = MirroredNetwork(NetworkConfig(hidden=3, inputs="paper+balance"), morph)
    # three more inputs, each with a weight to every hidden neuron
    sizes = {net.cfg.inputs: net.genome_fields()[0].shape for net in (paper, balance)}
    assert sizes == {"paper": (len(names[:5]) + 1, 3), "paper+balance": (len(names[:5]) + 4, 3)}
    obs = _random_obs(16, len(morph.actuated_joints), rng)
    for column in ("root_forward_speed", "left_foot_x_from_hip", "right_foot_x_from_hip"):
        pushed = obs.copy()
        pushed[:, names.index(column)] += 0.3
        for net, reads in ((paper, False), (balance, True)):
            params = _random_params(net, 16, rng, 1.0)
            before, _ = net.act(params, obs, net.init_state(params), 0.005)
            after, _ = net.act(params, pushed, net.init_state(params), 0.005)
            assert (not np.allclose(before, after)) == reads, (net.cfg.inputs, column)
    # each read in leg lengths (per second)
    assert balance.obs_scale[-3:].tolist() == [1 / morph.leg_length] * 3


def _placement_network(model: str, inputs: str = "paper") -> tuple[MirroredNetwork, Morphology]:
    morph = Morphology(model, 0.14, torque_limit=1.0 if model == "A" else 2.0)
    return MirroredNetwork(NetworkConfig(hidden=4, inputs=inputs, placement=True), morph), morph


@pytest.mark.parametrize(("model", "inputs"), [("A", "paper"), ("B", "paper"), ("A", "paper+balance")])
def test_foot_placement_keeps_the_mirror_exact(model: str, inputs: str, rng) -> None:
    net, morph = _placement_network(model, inputs)
    params = _random_params(net, 64, rng, morph.torque_limit)
    obs = _random_obs(64, len(morph.actuated_joints), rng)
    obs[:8, [len(morph.actuated_joints), len(morph.actuated_joints) + 1]] = 0.0  # a few in flight
    perm, sign, tau_perm, tau_sign = mirror_maps(morph)
    torque, _ = net.act(params, obs, net.init_state(params), 0.005)
    mirrored, _ = net.act(params, obs[:, perm] * sign, net.init_state(params), 0.005)
    np.testing.assert_array_equal(mirrored, torque[:, tau_perm] * tau_sign)
    assert params.placement is not None and not np.allclose(net.placement_activation(params, obs), 0.0)


def test_foot_placement_adds_the_hand_computed_feedback_to_the_swing_hip_only() -> None:
    net, morph = _placement_network("A")
    names = observation_names(morph.actuated_joints)
    genes = {f.name: np.zeros((1, *f.shape)) for f in net.genome_fields()}
    genes["placement_d"], genes["placement_v"] = np.array([2.0]), np.array([-1.5])
    params = net.params(genes, np.array([1.0]))
    obs = np.zeros((1, len(names)))
    leg = morph.leg_length
    obs[0, names.index("ext1_left_foot")], obs[0, names.index("ext2_right_foot")] = 0.75, 0.25
    obs[0, names.index("root_forward_speed")] = 0.5 * leg
    obs[0, names.index("left_foot_x_from_hip")] = -0.2 * leg  # the hip 0.2 leg lengths ahead of it
    obs[0, names.index("right_foot_x_from_hip")] = 0.4 * leg
    # d = -(0.75 * -0.2 + 0.25 * 0.4) = 0.05, v = 0.5: feedback 2 * 0.05 - 1.5 * 0.5 = -0.65, and
    # model A's hip (the right thigh against the left) weighs it 0.75 - 0.25
    expected = 0.5 * -0.65
    np.testing.assert_allclose(net.placement_activation(params, obs), [[0.0, expected, 0.0]], atol=1e-15)
    torque, _ = net.act(params, obs, net.init_state(params), 0.005)  # every weight 0: a is the path's
    np.testing.assert_allclose(torque, [[0.0, math.tanh(0.5 * expected), 0.0]], atol=1e-15)
    feet = [names.index("ext1_left_foot"), names.index("ext2_right_foot")]
    obs[0, feet] = 0.0  # in flight: nothing
    assert net.placement_activation(params, obs).tolist() == [[0.0, 0.0, 0.0]]
    # a light touch counts as its fraction of a quarter body weight, a negative (noisy) reading
    # as no force: left 0.05, right -0.01 -> shares 0.2, 0; d = -(0.2 * -0.2) = 0.04
    obs[0, feet] = 0.05, -0.01
    light = 0.2 * (2.0 * 0.04 - 1.5 * 0.5)
    np.testing.assert_allclose(net.placement_activation(params, obs), [[0.0, light, 0.0]], atol=1e-15)
    # model B: each hip takes the other foot's share
    net_b, morph_b = _placement_network("B")
    names_b = observation_names(morph_b.actuated_joints)
    genes_b = {f.name: np.zeros((1, *f.shape)) for f in net_b.genome_fields()}
    genes_b["placement_v"] = np.array([1.0])
    obs_b = np.zeros((1, len(names_b)))
    obs_b[0, names_b.index("ext1_left_foot")] = 1.0  # left stance
    obs_b[0, names_b.index("root_forward_speed")] = morph_b.leg_length
    got = net_b.placement_activation(net_b.params(genes_b, np.array([2.0])), obs_b)
    assert got.tolist() == [[0.0, 0.0, 1.0, 0.0]]  # the right hip swings its leg forward


def test_foot_placement_is_two_genes_and_survives_the_export_format(rng) -> None:
    plain = MirroredNetwork(NetworkConfig(hidden=3, weight_bits=5), Morphology("A", 0.14))
    net = MirroredNetwork(NetworkConfig(hidden=3, weight_bits=5, placement=True), Morphology("A", 0.14))
    bits = [sum(f.total_bits for f in n.genome_fields()) for n in (plain, net)]
    assert bits[1] - bits[0] == 2 * 5
    assert [f.name for f in net.genome_fields()][-2:] == ["placement_d", "placement_v"]
    assert all((f.low, f.high) == (-0.5, 0.5) for f in net.genome_fields()[-2:])
    params = _random_params(net, 3, rng, 1.0)
    back = net.from_json(net.to_json(params, 2))
    assert back.placement is not None and params.placement is not None
    assert back.placement.tolist() == params.placement[2:3].tolist()
    assert "placement" not in plain.to_json(_random_params(plain, 1, rng, 1.0), 0)
    assert params.take(np.array([1])).placement.tolist() == params.placement[1:2].tolist()
