"""How robust an evolved robot is: its episode re-simulated under a fixed suite of perturbations.

Each perturbation re-simulates the whole episode (on the run's episode loop, with
its rules) with one thing changed: the timestep, the masses, the floor's
friction, a push, noisy sensors, a weaker motor, a delayed controller, a step
in the floor. What is kept is measured against the unperturbed episode:
`distance_kept` = distance / nominal distance, `steps_kept` = alternating steps
/ nominal steps (both capped at 1: doing better under a push is not more
robust), with how the episode ended. The score is the median of distance_kept.
Everything is deterministic: the sensor noise comes from a generator seeded by
`seed`. docs/robustness.md lists the suite and its reasons.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
from dataclasses import dataclass
from typing import Any

import mujoco

from bipedevo import engine
from bipedevo.assess.gait_metrics import foot_drag
from bipedevo.config import SimConfig
from bipedevo.interop.robot import EvolvedRobot
from bipedevo.simulation.disturbance import (
    Disturbance,
    noise_table,
    perturbed_model,
    step_place,
    stepped_model,
)
from bipedevo.simulation.kept import KEPT_LINE, fraction_kept
from bipedevo.simulation.readout import free_base
from bipedevo.simulation.results import RolloutResult
from bipedevo.simulation.status import Status

NOISE = 0.01  # standard deviation of the noise on every controller input (rad, rad/s, body weights, m, m/s)
STEP_HEIGHT, STEP_AHEAD = 0.005, 0.3  # the floor step: 5 mm high, 0.3 m ahead in the walking direction
PUSH_TIMES = (1.0, 2.0)  # s: when the suite pushes, each impulse once at each


@dataclass(frozen=True)
class Perturbation:
    """One change to the episode; the defaults change nothing."""

    name: str
    timestep_divisor: int = 1
    mass: float = 1.0  # factor on every link's mass and inertia
    upper_body_mass: float = 1.0  # factor on the upper body's (model B)
    friction: float = 1.0  # factor on every sliding friction coefficient
    torque_limit: float = 1.0  # factor on the motors' torque limit
    push: tuple[float, float] | None = None  # (time s, forward impulse N·s) on the root body
    sideways: bool = False  # the push to the left (positive) or right instead (a 3-D body's)
    # the push by the robot's step (Disturbance.push_phases): at its first touchdown after the
    # push's time, this fraction of its last step later; None: at the time (the suite's)
    push_phase: float | None = None
    noise: bool = False
    delay: int = 0  # control periods between the sensors and the motors
    floor_step: bool = False


def suite(model: str) -> list[Perturbation]:
    """The documented suite; the upper body's mass only for model B; model C's sideways pushes."""
    out = [
        Perturbation("timestep 1/2", timestep_divisor=2),
        Perturbation("timestep 1/4", timestep_divisor=4),
        Perturbation("link masses -5 %", mass=0.95),
        Perturbation("link masses +5 %", mass=1.05),
    ]
    if model == "B":
        out += [
            Perturbation("upper body mass -10 %", upper_body_mass=0.9),
            Perturbation("upper body mass +10 %", upper_body_mass=1.1),
        ]
    out += [
        Perturbation("floor friction -30 %", friction=0.7),
        Perturbation("floor friction +30 %", friction=1.3),
    ]
    for impulse in (0.02, -0.02, 0.05, -0.05):
        for at in PUSH_TIMES:
            direction = "forward" if impulse > 0 else "backward"
            out.append(Perturbation(f"push {direction} {abs(impulse)} N·s at {at:g} s", push=(at, impulse)))
    if model == "C":  # a 3-D body falls sideways too
        for impulse in (0.02, -0.02):
            for at in PUSH_TIMES:
                side = "left" if impulse > 0 else "right"
                label = f"push to the {side} {abs(impulse)} N·s at {at:g} s"
                out.append(Perturbation(label, push=(at, impulse), sideways=True))
    out += [
        Perturbation(f"sensor noise {NOISE}", noise=True),
        Perturbation("torque limit -10 %", torque_limit=0.9),
        Perturbation("one control period of delay", delay=1),
        Perturbation(f"a {STEP_HEIGHT * 1000:g} mm step in the floor", floor_step=True),
    ]
    return out


def _model(
    robot: EvolvedRobot, p: Perturbation, timestep: float, step_at: float, direction: float
) -> mujoco.MjModel:
    model = stepped_model(robot.xml, step_at, direction, STEP_HEIGHT) if p.floor_step else robot.model()
    return perturbed_model(model, p.mass, p.upper_body_mass, p.friction, p.torque_limit, timestep)


def disturbance(p: Perturbation, sim: SimConfig, model: mujoco.MjModel, seed: int) -> Disturbance:
    """What the loop adds for p: its push, its delay, and noise drawn from a generator seeded by
    seed, a column for each observation of model's robot."""
    noise = noise_table(seed, NOISE, sim.control_steps, model.nu, free_base(model)) if p.noise else None
    times, impulse = ((p.push[0],), p.push[1]) if p.push is not None else ((), 0.0)
    phases = (p.push_phase,) if p.push is not None and p.push_phase is not None else ()
    return Disturbance(
        noise=noise, delay=p.delay, push_times=times, push_impulse=impulse, push_phases=phases,
        push_axis=1 if p.sideways else 0,
    )  # fmt: skip


def run_perturbed(
    robot: EvolvedRobot,
    p: Perturbation,
    seed: int = 0,
    step_at: float = 0.0,
    direction: float = 1.0,
    trace: bool = False,
) -> RolloutResult:
    """robot's whole episode under p, with the robot's own episode rules (robot.sim); seed: the
    sensor noise's, step_at and direction: where a floor step begins and which way it goes;
    trace: record it step by step (the same episode)."""
    timestep = robot.sim.timestep / p.timestep_divisor
    sim = dataclasses.replace(robot.sim, timestep=timestep)
    model = _model(robot, p, timestep, step_at, direction)
    return engine.rollout_models(
        [model],
        robot.initial,
        robot.controller,
        robot.params,
        robot.controller_state,
        sim,
        1,
        trace,
        sim.terminate,
        disturbance(p, sim, model, seed),
    )


def below_line(result: dict[str, Any]) -> list[str]:
    """The perturbations of an assess() result that keep less than KEPT_LINE of the distance:
    what the issue's target allows none of."""
    return [p["name"] for p in result["perturbations"] if p["distance_kept"] < KEPT_LINE]


def assess(robot: EvolvedRobot, seed: int = 0) -> dict[str, Any]:
    """The suite's results for robot: each perturbation's distance and steps kept, the score."""
    nominal = run_perturbed(robot, Perturbation("nominal"), seed, trace=True)  # traced for foot_drag
    distance, steps = float(nominal.distance[0]), len(nominal.step_lengths[0])
    step_at, direction = step_place(float(nominal.com_start[0]), float(nominal.com_end[0]), STEP_AHEAD)
    rows: list[dict[str, Any]] = []
    kept: list[float] = []
    for p in suite(robot.morph.model):
        r = run_perturbed(robot, p, seed, step_at, direction)
        kept.append(fraction_kept(float(r.distance[0]), distance))
        rows.append(
            {
                "name": p.name,
                "distance_kept": kept[-1],
                "steps_kept": fraction_kept(float(len(r.step_lengths[0])), float(steps)),
                "status": Status(int(r.status[0])).label,
                "end_time": float(r.end_time[0]),
            }
        )
    return {
        "nominal": {
            "distance": distance,
            "steps": steps,
            "status": Status(int(nominal.status[0])).label,
            "end_time": float(nominal.end_time[0]),
            # why a floor step stops it, when one does: the feet drag where its edge may be
            "foot_drag": foot_drag(robot.model(), nominal, robot.sim),
        },
        "perturbations": rows,
        "score": statistics.median(kept) if kept else math.nan,
        "worst": min(kept) if kept else math.nan,
        "seed": seed,
    }
