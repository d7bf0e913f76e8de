from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from bipedevo.config import SimConfig
from bipedevo.simulation.morphology import Morphology, MorphologyError, build_spec, compile_model, to_mjcf


@pytest.mark.parametrize("shank", [0.05, 0.13, 0.15, 0.23])
def test_model_a_masses_are_density_times_length(shank: float) -> None:
    morph = Morphology("A", shank)
    model = compile_model(morph, SimConfig())
    mass = {model.body(i).name: model.body_mass[i] for i in range(1, model.nbody)}
    thigh = 0.28 - shank
    # the simulated model comes from MJCF text, which keeps 6 significant digits
    assert mass["left_thigh"] == pytest.approx(0.314 * thigh, rel=1e-6)
    assert mass["right_thigh"] == pytest.approx(0.314 * thigh, rel=1e-6)
    assert mass["left_shank"] == pytest.approx(0.314 * shank, rel=1e-6)
    assert mass["right_shank"] == pytest.approx(0.314 * shank, rel=1e-6)
    assert model.body_mass.sum() == pytest.approx(0.17584, rel=1e-6)  # 2 legs x 0.28 m x 0.314 kg/m
    assert morph.total_mass == pytest.approx(model.body_mass.sum(), rel=1e-6)


def test_model_a_joints_ranges_and_torque_limits() -> None:
    model = compile_model(Morphology("A", 0.13), SimConfig())
    assert [model.actuator(i).name for i in range(model.nu)] == ["left_knee", "hip", "right_knee"]
    np.testing.assert_allclose(model.joint("left_knee").range, [0, math.pi / 2], atol=1e-5)
    np.testing.assert_allclose(model.joint("right_knee").range, [0, math.pi / 2], atol=1e-5)
    np.testing.assert_allclose(model.joint("hip").range, [-math.pi / 2, math.pi / 2], atol=1e-5)
    np.testing.assert_allclose(model.actuator_ctrlrange, [[-1, 1]] * 3)
    assert model.nq == 6  # planar base (x, z, pitch) and three joints


@pytest.mark.parametrize("shank", [0.08, 0.13, 0.2])
def test_model_b_has_an_upper_body_and_two_hips(shank: float) -> None:
    morph = Morphology("B", shank, torque_limit=2.0)
    model = compile_model(morph, SimConfig())
    assert model.body("upper_body").mass[0] == pytest.approx(1.0)
    geom = model.geom("upper_body")
    assert 2 * geom.size[1] == pytest.approx(0.3)  # capsule half-length
    assert model.body_mass.sum() == pytest.approx(1.0 + 0.17584, rel=1e-6)
    for hip in ("left_hip", "right_hip"):
        np.testing.assert_allclose(model.joint(hip).range, [-math.pi / 2, math.pi / 2], atol=1e-5)
        assert model.body(model.joint(hip).bodyid[0]).parentid[0] == model.body("upper_body").id
    np.testing.assert_allclose(model.actuator_ctrlrange, [[-2, 2]] * 4)
    assert model.nq == 7


@pytest.mark.parametrize("shank", [0.0, -0.1, 0.28, 0.3, float("nan")])
def test_impossible_legs_are_clear_errors(shank: float) -> None:
    with pytest.raises(MorphologyError, match="shank_length"):
        build_spec(Morphology("A", shank), SimConfig())


@pytest.mark.parametrize("shank", [0.13, 0.2011764705882353])
def test_the_simulated_model_is_its_own_mjcf(shank: float) -> None:
    morph = Morphology("B", shank, torque_limit=2.0)
    text = to_mjcf(morph, SimConfig())
    again = mujoco.MjSpec.from_string(text).to_xml()
    assert again == text  # MJCF text is a fixed point: what is exported is what ran
    model, reloaded = compile_model(morph, SimConfig()), mujoco.MjModel.from_xml_string(again)
    for name in ("body_mass", "body_inertia", "geom_size", "jnt_range", "body_pos"):
        np.testing.assert_array_equal(getattr(model, name), getattr(reloaded, name))
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_AUTORESET
