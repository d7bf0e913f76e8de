"""A replay written from docs/export.md alone (numpy and mujoco, no bipedevo), held against
`bipedevo replay`: the docs say everything a re-implementation needs, bit for bit."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from bipedevo.interop.export import _quantities, replay
from bipedevo.interop.robot import from_export

BAD_WARNINGS = ("mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC", "mjWARN_BADCTRL")


def _network(c: dict, order: list[str], scalar: bool = False):
    w_hidden, w_out = np.array(c["w_hidden"]), np.array(c["w_out"])
    scale = np.array(c["input_scale"][:-1])
    columns = [order.index(name) for name in c["inputs"][:-1]]  # the observation column of each input
    m = c["mirror"]
    perm, sign = np.array(m["input_permutation"]), np.array(m["input_sign"])
    out_perm, out_sign = np.array(m["output_permutation"]), np.array(m["output_sign"])
    limit = c["torque_limit"]

    def sigmoid(a):
        return 0.5 + 0.5 * np.tanh(0.5 * a)

    def act(obs, state):
        x = obs[columns] * scale
        both = np.stack([np.append(x, 1.0), np.append(x[perm] * sign, 1.0)])[None]
        hidden = sigmoid(np.matmul(both, w_hidden[None]))
        u = np.matmul(hidden, w_out[None])[0]
        a = u[0] + u[1][out_perm] * out_sign
        return limit * np.tanh(0.5 * a), state

    def layer(inputs, weights):
        # the compiled loop's arithmetic (docs/export.md): each sum from 0.0, term by term
        out = []
        for column in range(weights.shape[1]):
            total = 0.0
            for value, weight in zip(inputs, weights[:, column], strict=True):
                total += float(value) * float(weight)
            out.append(total)
        return out

    def scalar_act(obs, state):
        x = [float(obs[c]) * float(k) for c, k in zip(columns, scale, strict=True)]
        mirrored = [x[int(p)] * float(q) for p, q in zip(perm, sign, strict=True)]
        h1 = [0.5 + 0.5 * math.tanh(0.5 * a) for a in layer([*x, 1.0], w_hidden)]
        h2 = [0.5 + 0.5 * math.tanh(0.5 * a) for a in layer([*mirrored, 1.0], w_hidden)]
        u1, u2 = layer(h1, w_out), layer(h2, w_out)
        a = [u1[o] + u2[int(out_perm[o])] * float(out_sign[o]) for o in range(len(u1))]
        return np.array([limit * math.tanh(0.5 * v) for v in a]), state

    return scalar_act if scalar else act


def _oscillator(c: dict):
    assert c.get("drive", "torque") == "torque", "this re-implementation covers the torque drive"
    tau_u, tau_v, beta, tonic = (np.array(c[k]) for k in ("tau_u", "tau_v", "beta", "tonic"))
    w, feedback, gain = np.array(c["w"]), np.array(c["feedback"]), np.array(c["gain"])
    limit = c["torque_limit"]
    legs = {0: (1, 0, 2, 4, 5), 1: (1, 0, 2, 4, 5), 2: (2, 3, 1, 5, 4), 3: (2, 3, 1, 5, 4)}

    def derivative(z, drive):
        u, v = z[:8], z[8:]
        y = np.maximum(u, 0.0)
        return np.concatenate([(-u - w @ y - beta * v + drive) / tau_u, (-v + y) / tau_v])

    def act(obs, z):
        fb = np.zeros(4)
        for j, (own_hip, own_knee, other_hip, own_foot, other_foot) in legs.items():
            sources = obs[[own_hip, own_knee, other_hip, own_foot, other_foot, 6]]
            fb[j] = sum(feedback[j][s] * sources[s] for s in range(6))
        drive = tonic + np.stack([fb, -fb], axis=1).reshape(8)
        dt = 0.005
        k1 = derivative(z, drive)
        k2 = derivative(z + 0.5 * dt * k1, drive)
        k3 = derivative(z + 0.5 * dt * k2, drive)
        k4 = derivative(z + dt * k3, drive)
        z = z + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        y = np.maximum(z[:8], 0.0)
        return np.clip(gain * (y[0::2] - y[1::2]), -limit, limit), z

    return act


def _servo_oscillator(c: dict, dt: float, config: dict):
    """The servo oscillator from docs/export.md, with a compiled run's arithmetic: the derivative
    as [z, max(u, 0)] @ S + drive summed row by row from 0.0, RK4 in the page's grouping. An export
    made before controller.json recorded the mechanisms names them in its config (version 2-3:
    one key each; the swing 0.1 s)."""
    osc = config["controller"]["oscillator"]
    mech = c.get("mechanisms") or {k: bool(osc[k]) for k in ("posture", "phase_reset", "placement")}
    swing = c.get("phase_reset_swing", osc.get("phase_reset_swing", 0.1))
    touch = c.get("touch_threshold", osc.get("touch_threshold", 0.0))
    tau_u, tau_v, beta, tonic = (np.array(c[k], float) for k in ("tau_u", "tau_v", "beta", "tonic"))
    w, feedback = np.array(c["w"], float), np.array(c["feedback"], float)
    bias, amplitude = np.array(c["bias"], float), np.array(c["amplitude"], float)
    kp, kd, limit = np.array(c["kp"], float), np.array(c["kd"], float), c["torque_limit"]
    posture = np.array(c["posture"], float) if mech["posture"] else None
    placement = np.array(c["placement"], float) if mech["placement"] else None
    absolute = c["thigh_angle"] == "absolute"
    start = np.concatenate([np.array(c["initial_u"], float), np.zeros(8)])
    mirror = np.array([2 * (3 - j) + r for j in range(4) for r in (0, 1)])
    mirrored = np.concatenate([start[:8][mirror], start[8:][mirror]])
    legs = {0: (1, 0, 2, 4, 5), 1: (1, 0, 2, 4, 5), 2: (2, 3, 1, 5, 4), 3: (2, 3, 1, 5, 4)}
    S = np.zeros((24, 16))
    for i in range(8):
        S[i, i] = -1.0 / tau_u[i]
        S[8 + i, i] = -beta[i] / tau_u[i]
        S[8 + i, 8 + i] = -1.0 / tau_v[i]
        S[16 + i, 8 + i] = 1.0 / tau_v[i]
        for j in range(8):
            S[16 + j, i] = -w[i][j] / tau_u[i]

    def f(z, drive):
        zy = np.concatenate([z, np.maximum(z[:8], 0.0)])
        out = np.zeros(16)
        for r in range(24):  # each column's sum from 0.0, row by row
            out = out + zy[r] * S[r]
        return out + drive

    def act(obs, state):
        state = np.array(state, float)
        z, air, stance = state[:16], state[16:18], state[18]
        if mech["phase_reset"]:
            contact = obs[4:6] > touch
            landed = contact & (air >= swing - 1e-12)
            air = np.where(contact, 0.0, air)
            stance = 1.0 if landed[1] else stance
            stance = 0.0 if landed[0] else stance
            if landed[0]:
                z = start.copy()
            elif landed[1]:
                z = mirrored.copy()
            air = air + dt
            share = np.array([stance == 0.0, stance == 1.0], float)
        else:
            total = obs[4] + obs[5]
            share = obs[4:6] / total if total > 1e-9 else np.zeros(2)
        sensed = obs.copy()
        if absolute:
            sensed[1], sensed[2] = obs[1] - obs[6], obs[2] - obs[6]
        fb = np.zeros(4)
        for j, (own_hip, own_knee, other_hip, own_foot, other_foot) in legs.items():
            sources = sensed[[own_hip, own_knee, other_hip, own_foot, other_foot, 6]]
            total_fb = feedback[j][0] * sources[0]
            for k in range(1, 6):
                total_fb = total_fb + feedback[j][k] * sources[k]
            fb[j] = total_fb
        drive = np.concatenate([(tonic + np.stack([fb, -fb], axis=1).reshape(8)) / tau_u, np.zeros(8)])
        k1 = f(z, drive)
        k2 = f(z + (0.5 * dt) * k1, drive)
        k3 = f(z + (0.5 * dt) * k2, drive)
        k4 = f(z + dt * k3, drive)
        z = z + (dt / 6.0) * (((k1 + 2.0 * k2) + 2.0 * k3) + k4)
        y = np.maximum(z[:8], 0.0)
        target = bias + amplitude * (y[0::2] - y[1::2])
        if placement is not None:
            d = -(share[0] * obs[13] + share[1] * obs[14])
            target = target + (placement[0] * d + placement[1] * obs[12]) * np.array([0.0, 1.0, 1.0, 0.0])
        angle, rate = obs[:4].copy(), obs[8:12].copy()
        if absolute:
            angle[1], angle[2] = obs[1] - obs[6], obs[2] - obs[6]
            rate[1], rate[2] = rate[1] - obs[7], rate[2] - obs[7]
        tau = kp * (target - angle) - kd * rate
        if posture is not None:
            trunk = -(posture[0] * (obs[6] - posture[2]) + posture[1] * obs[7])
            left, right = tau[1], tau[2]
            tau[1] = (1 - share[0]) * left + share[0] * (trunk - (1 - share[1]) * right)
            tau[2] = (1 - share[1]) * right + share[1] * (trunk - (1 - share[0]) * left)
        return np.clip(tau, -limit, limit), np.concatenate([z, air, [stance]])

    return act


def replay_from_the_docs(folder: Path, scalar: bool = False) -> dict:
    """The docs' episode; scalar: the network with the compiled loop's scalar arithmetic."""
    doc = json.loads((folder / "controller.json").read_text())
    model = mujoco.MjModel.from_xml_path(str(folder / "robot.xml"))
    data = mujoco.MjData(model)
    sim, init, c = doc["simulation"], doc["initial_state"], doc["controller"]
    if c["kind"] == "network":
        act = _network(c, doc["observation"]["order"], scalar)
    elif c.get("drive", "torque") == "servo":
        act = _servo_oscillator(c, sim["control_dt"], doc["config"])
    else:
        act = _oscillator(c)
    joints = doc["joints"]
    qadr = [model.jnt_qposadr[model.joint(j).id] for j in joints]
    vadr = [model.jnt_dofadr[model.joint(j).id] for j in joints]
    feet = [model.geom(g).id for g in ("left_foot", "right_foot")]
    # 1. placement
    data.qpos[model.jnt_qposadr[model.joint("root_pitch").id]] = init["root_pitch"]
    data.qpos[qadr] = init["joint_angles"]
    mujoco.mj_forward(model, data)
    z = data.geom_xpos[feet, 2].copy()
    data.qpos[model.jnt_qposadr[model.joint("root_z").id]] = -(z.min() - sim["foot_radius"])
    data.qvel[model.jnt_dofadr[model.joint("root_x").id]] = init["forward_speed"]
    data.qvel[model.jnt_dofadr[model.joint("root_pitch").id]] = init["pitch_rate"]
    data.qvel[vadr] = init["joint_rates"]
    # 2. support at t = 0
    support = {0} if z[0] + 1e-3 < z[1] else {1} if z[1] + 1e-3 < z[0] else {0, 1}
    if sim.get("planted_start"):  # the supporting foot's centre still vertically (the left if both)
        mujoco.mj_forward(model, data)
        foot = feet[1] if support == {1} else feet[0]
        jacp = np.zeros((3, model.nv))
        mujoco.mj_jac(model, data, jacp, None, data.geom_xpos[foot], model.geom_bodyid[foot])
        rz = model.jnt_dofadr[model.joint("root_z").id]
        data.qvel[rz] = 0.0
        # the product as NumPy's einsum over a batch row computes it (docs/export.md)
        data.qvel[rz] = -np.einsum("nv,nv->n", jacp[2][None, :], data.qvel[None, :])[0] / jacp[2, rz]
    mujoco.mj_forward(model, data)
    weight = model.body_mass.sum() * sim["gravity"]
    root = 1

    def sensor(name):
        return data.sensor(name).data

    def observation():
        force = [abs(sensor(f)[3]) / weight for f in ("left_foot", "right_foot")]
        hip_x = data.qpos[0]
        return np.concatenate(
            [
                data.qpos[qadr],
                force,
                [data.qpos[2], data.qvel[2]],
                data.qvel[vadr],
                [data.qvel[0]],
                data.geom_xpos[feet, 0] - hip_x,
            ]
        )

    com_start = com = data.subtree_com[root, 0]
    state = np.array(doc["controller_state"], float)
    limit, dt = doc["torque_limit"], sim["control_dt"]
    substeps = round(dt / sim["timestep"])
    steps = math.ceil(round(sim["episode_seconds"] / dt, 9))
    air, status, k_done = 0.0, "time_limit", steps
    margin = sim.get("touch_margin", 0.0)
    links = [g for g in range(model.ngeom) if model.geom_bodyid[g] != 0 and g not in feet]
    contacts, foot_x = [], []
    for k in range(steps):
        tau, state = act(observation(), state)
        if not np.isfinite(tau).all():
            status, k_done = "unstable", k
            break
        data.ctrl[:] = np.clip(tau, -limit, limit)
        for _ in range(substeps):
            mujoco.mj_step(model, data)
        warned = any(data.warning[getattr(mujoco.mjtWarning, w)].number for w in BAD_WARNINGS)
        fast = not np.abs(data.qvel).max() <= sim["max_speed"]
        if warned or fast or not np.isfinite(data.qpos).all():
            status, k_done = "unstable", k + 1
            break
        com = data.subtree_com[root, 0]
        contact = [sensor(f)[0] > 0 for f in ("left_foot", "right_foot")]
        if margin > 0:
            contact = [
                c or data.geom_xpos[g, 2] - model.geom_size[g, 0] < margin
                for c, g in zip(contact, feet, strict=True)
            ]
        contacts.append(contact)
        foot_x.append(data.geom_xpos[feet, 0].copy())
        touched = sensor("any_contact")[0] > sensor("left_foot")[0] + sensor("right_foot")[0] + 0.5
        if margin > 0:
            lowest = [
                data.geom_xpos[g, 2]
                - abs(data.geom_xmat[g, 8]) * model.geom_size[g, 1]
                - model.geom_size[g, 0]
                for g in links
            ]
            touched = touched or min(lowest) < margin
        if touched:
            status, k_done = "fell", k + 1
            break
        air = 0.0 if any(contact) else air + dt
        if air > sim["flight_tolerance"] + 1e-12:
            status, k_done = "airborne", k + 1
            break
    # 5. steps
    times = dt * np.arange(1, len(contacts) + 1)
    events = []
    for foot in (0, 1):
        on, lifted_at = foot in support, None
        for k, c in enumerate(contacts):
            if on and not c[foot]:
                lifted_at = k
            if c[foot] and not on:
                swing = math.inf if lifted_at is None else times[k] - times[lifted_at]
                if swing >= sim["min_swing_time"] - 1e-12:
                    events.append((times[k], foot, k))
            on = c[foot]
    last = next(iter(support)) if len(support) == 1 else -1
    lengths = []
    for _t, foot, k in sorted(events):
        if foot != last:
            lead = (foot_x[k][foot] - foot_x[k][1 - foot]) * (1.0 if com - com_start >= 0 else -1.0)
            lengths.append(lead if sim.get("step_length") == "signed" else abs(lead))
            last = foot
    return {
        "status": status,
        "distance": abs(com - com_start),
        "sim_time": k_done * dt,
        "step_lengths": lengths,
    }


def test_a_replay_written_from_the_docs_matches_bipedevo_replay(exported: Path) -> None:
    doc = json.loads((exported / "controller.json").read_text())
    if doc["controller"].get("drive", "torque") == "servo":
        # the servo oscillator re-implemented with a compiled run's arithmetic: the run's episode
        ours, compiled = replay_from_the_docs(exported), replay(exported)
        assert (ours["status"], ours["sim_time"]) == (compiled["status"], compiled["sim_time"])
        assert ours["distance"] == compiled["distance"]
        assert ours["step_lengths"] == compiled["step_lengths"]
        return
    ours, theirs = replay_from_the_docs(exported), numpy_loop_replay(exported)
    assert ours["status"] == theirs["status"]
    assert ours["sim_time"] == theirs["sim_time"]
    assert ours["distance"] == theirs["distance"]  # bit for bit
    assert ours["step_lengths"] == theirs["step_lengths"]
    # the run itself used the compiled loop (the presets' choice), which agrees to its kernels'
    # rounding (docs/engine.md): the same ending, distances to 1e-9
    compiled = replay(exported)
    assert json.loads((exported / "controller.json").read_text())["simulation"]["loop"] == "compiled"
    assert compiled["status"] == ours["status"] and compiled["sim_time"] == ours["sim_time"]
    assert compiled["distance"] == pytest.approx(ours["distance"], rel=1e-9, abs=1e-12)
    assert compiled["step_lengths"] == pytest.approx(ours["step_lengths"], rel=1e-9, abs=1e-12)
    if doc["controller"]["kind"] == "network":
        # with the compiled loop's scalar arithmetic, the docs replay the run's episode bit for bit
        scalar = replay_from_the_docs(exported, scalar=True)
        assert (scalar["status"], scalar["sim_time"]) == (compiled["status"], compiled["sim_time"])
        assert scalar["distance"] == compiled["distance"]
        assert scalar["step_lengths"] == compiled["step_lengths"]


def numpy_loop_replay(folder: Path) -> dict:
    """bipedevo's replay on the NumPy loop, the reference the docs describe bit for bit."""
    robot = from_export(folder)
    sim = dataclasses.replace(robot.sim, loop="python")
    return _quantities(robot.rollout(sim=sim), sim)


def test_the_docs_replay_the_shipped_walker_step_for_step() -> None:
    """A real gait (24 alternating steps in 5 s): every step's length must agree to the last bit,
    in the compiled loop's arithmetic its run used and in the NumPy loop's."""
    from bipedevo.interop.robot import EXAMPLE_WALKER

    expected = json.loads((EXAMPLE_WALKER / "controller.json").read_text())["expected"]
    run_s = replay(EXAMPLE_WALKER)  # bipedevo's replay, on the run's own (compiled) loop
    assert run_s["n_steps"] == 24 and run_s["status"] == "time_limit"
    assert run_s["step_lengths"] == json.loads(expected["step_lengths"])  # the run's episode
    scalar = replay_from_the_docs(EXAMPLE_WALKER, scalar=True)
    assert scalar["step_lengths"] == run_s["step_lengths"]
    assert scalar["distance"] == run_s["distance"] == expected["episode"]["distance"]
    ours, theirs = replay_from_the_docs(EXAMPLE_WALKER), numpy_loop_replay(EXAMPLE_WALKER)
    assert ours["step_lengths"] == theirs["step_lengths"] and ours["distance"] == theirs["distance"]
    assert theirs["n_steps"] == 24


def test_the_docs_replay_the_shipped_oscillator_walker_step_for_step() -> None:
    """The servo oscillator written from docs/export.md (every mechanism: servo drive, absolute
    thighs, posture reflex, phase reset, foot placement; a planted start) replays the shipped
    model-B walker, a compiled run's robot, bit for bit over its whole 5 s."""
    from bipedevo.interop.robot import resolve_target

    walker = resolve_target("example-b")
    ours, theirs = replay_from_the_docs(walker), replay(walker)
    assert theirs["status"] == "time_limit" and theirs["n_steps"] == 38
    assert ours["status"] == theirs["status"] and ours["sim_time"] == theirs["sim_time"]
    assert ours["step_lengths"] == theirs["step_lengths"]
    assert ours["distance"] == theirs["distance"]


@pytest.mark.parametrize("preset", ["quick-oscillator", "paper-oscillator"])
def test_the_docs_replay_random_robots_of_the_oscillator_presets(preset: str, tmp_path: Path) -> None:
    """Random chromosomes of each oscillator preset (the six of 200 that live longest), written as
    exports: the docs' servo oscillator gives each the episode bipedevo gives it, bit for bit."""
    from bipedevo import config as config_mod
    from bipedevo.evaluation.evaluators import simulate
    from bipedevo.evaluation.phenotype import Blueprint
    from bipedevo.interop.robot import controller_document
    from bipedevo.simulation import body
    from bipedevo.simulation.morphology import to_mjcf

    cfg = config_mod.load(preset=preset)
    drawn = Blueprint(cfg).layout.random(200, np.random.default_rng(11))
    # the six that live longest (a random robot falls within half a second): the most steps to hold
    lived = simulate(cfg, drawn, threads=2).end_time
    chosen = drawn[np.argsort(-lived, kind="stable")[:6]]
    assert lived.max() > 0.4
    endings = set()
    for k, bits in enumerate(chosen):
        folder = tmp_path / f"robot-{k}"
        folder.mkdir()
        doc = controller_document(cfg, bits)
        (folder / "controller.json").write_text(json.dumps(doc))
        (folder / "robot.xml").write_text(to_mjcf(body.from_table(doc["body"]), cfg.sim))
        ours, theirs = replay_from_the_docs(folder), replay(folder)
        assert (ours["status"], ours["sim_time"]) == (theirs["status"], theirs["sim_time"]), k
        assert ours["step_lengths"] == theirs["step_lengths"] and ours["distance"] == theirs["distance"], k
        endings.add(theirs["status"])
    assert endings <= {"fell", "airborne", "time_limit"} and endings
