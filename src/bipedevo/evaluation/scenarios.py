"""Evaluation under perturbation (`[robustness]`, docs/robustness.md): each chromosome runs its
nominal episode and the perturbed ones its generation's `Episodes` name (plan.py), and its
objectives are combined over them.

The perturbed episodes (scenarios) are drawn from the run's seed, on a stream of their own, and
are the same for every chromosome of a generation: a robot's objectives then depend on nothing
but its genes and its generation's episodes, so that a resumed run goes on exactly, and a
result is bit-identical at any worker count and on Ray. A redrawn generation (`Episodes.draw`)
takes its own draw of the stream. Each scenario draws every quantity of the robustness suite:
link and upper-body masses, floor friction, torque limit, timestep, a push, sensor noise, a
delay, and with a floor step a step up in the floor (in the direction each robot's nominal
episode went: a model of its own; with `floor_rises` a staircase); with `factors = "one"` an
episode perturbs one of them, in turn, as the suite does; `push_episodes` more follow with that
push alone, forward and backward in turn (with `pushes = "separate"` the push is in those alone).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from bipedevo import engine
from bipedevo.config import Config, ConfigError, SimConfig
from bipedevo.evaluation import plan
from bipedevo.evaluation.phenotype import Blueprint, Phenotypes
from bipedevo.evaluation.plan import Episodes
from bipedevo.simulation import objectives
from bipedevo.simulation.disturbance import (
    Disturbance,
    noise_table,
    perturbed_model,
    step_place,
    stepped_model,
)
from bipedevo.simulation.morphology import to_mjcf
from bipedevo.simulation.numpy_loop import compile_batch
from bipedevo.simulation.readout import free_base
from bipedevo.simulation.results import RolloutResult

# the scenarios' own stream of the run's seed: drawing them takes nothing from the GA's generator
SCENARIO_STREAM = 0x5CE7A210
PUSH_EPISODE_STREAM = 0x9054  # the push episodes' own, within the scenarios' stream
FLOOR_STEP_AHEAD = (0.1, 0.5)  # m: where a drawn floor step begins, from the robot's start
NOTHING_TO_PERTURB = "one-factor episodes need at least one quantity with a range above 0 to perturb"
# a Scenario's quantities at the values that perturb nothing (a one-factor episode's others)
NOMINAL: dict[str, Any] = {
    "mass": 1.0,
    "upper_body_mass": 1.0,
    "friction": 1.0,
    "torque_limit": 1.0,
    "timestep_divisor": 1,
    "push_impulse": 0.0,
    "noise": 0.0,
    "delay": 0,
    "floor_step": 0.0,
}


@dataclass(frozen=True)
class Scenario:
    """One perturbed episode, as scenarios() draws it."""

    mass: float
    upper_body_mass: float
    friction: float
    torque_limit: float
    timestep_divisor: int
    push_time: float
    push_impulse: float
    noise: float
    delay: int
    noise_seed: int
    floor_step: float = 0.0  # m high; 0: a flat floor
    floor_step_ahead: float = 0.0  # m from the robot's start, in the direction it went
    floor_step_more: tuple[float, ...] = ()  # m ahead: a staircase's further rises (Episodes.floor_rises)
    kind: str = "all"  # what the episode perturbs: "all" drawn quantities, or one factors() names

    def describe(self) -> str:
        return (
            f"masses x{self.mass:.3f} (upper body x{self.upper_body_mass:.3f}), friction "
            f"x{self.friction:.3f}, torque limit x{self.torque_limit:.3f}, timestep / "
            f"{self.timestep_divisor}, push {self.push_impulse:+.4f} N·s at {self.push_time:.2f} s"
            f", noise {self.noise:.4f}, delay {self.delay}"
            + (
                f", a {self.floor_step * 1000:.2f} mm floor step {self.floor_step_ahead:.3f} m ahead"
                + "".join(f", another {a:.3f} m ahead" for a in self.floor_step_more)
                if self.floor_step > 0
                else ""
            )
        )


def scenarios(config: Config, rb: Episodes) -> list[Scenario]:
    """The perturbed episodes of `rb` for the run of `config` (its seed, its body): the same list
    wherever they are evaluated."""
    # draw 0 is the run's fixed list; another (a generation's under redraw) a stream of its own
    rng = np.random.default_rng([config.seed, SCENARIO_STREAM, *([rb.draw] if rb.draw else [])])
    divisors = timestep_divisors(rb)
    kinds = factors(config, rb) if rb.factors == "one" and rb.episodes > 0 else []
    out = []
    for i in range(rb.episodes):
        upper = rng.uniform(1 - rb.upper_body_mass, 1 + rb.upper_body_mass)
        s = Scenario(
            mass=float(rng.uniform(1 - rb.mass, 1 + rb.mass)),
            upper_body_mass=float(upper) if config.body.model == "B" else 1.0,
            friction=float(rng.uniform(1 - rb.friction, 1 + rb.friction)),
            torque_limit=float(rng.uniform(1 - rb.torque_limit, 1.0)),
            timestep_divisor=int(divisors[rng.integers(len(divisors))]),
            push_time=float(rng.uniform(*rb.push_window)),
            push_impulse=float(rng.uniform(-rb.push, rb.push)),
            noise=float(rng.uniform(0.0, rb.noise)),
            delay=int(rng.integers(rb.delay + 1)),
            noise_seed=int(rng.integers(2**63)),
        )
        if rb.pushes == "separate":  # the push in the push episodes alone
            s = dataclasses.replace(s, push_impulse=0.0)
        if rb.floor_step > 0:  # drawn only then: runs from before the key draw what they drew
            height, ahead = rng.uniform(0.0, rb.floor_step), rng.uniform(*FLOOR_STEP_AHEAD)
            s = dataclasses.replace(s, floor_step=float(height), floor_step_ahead=float(ahead))
            if rb.floor_rises > 1:  # its draws after the episode's others: one rise draws as before
                s = staircase(s, rb.floor_rises, rng)
        if kinds:  # drawn all the same, so that "one" keeps the stream "all" draws
            s = one_factor(s, kinds[i % len(kinds)], i // len(kinds), rb)
        out.append(s)
    return out + push_episodes(config, rb) if rb.episodes > 0 else out


def push_episodes(config: Config, rb: Episodes) -> list[Scenario]:
    """The `push_episodes` of rb: the push alone perturbed, forward and backward in
    turn, each at a time drawn in the push window, of the full push with `magnitudes = "bounds"`
    and else of a strength drawn up to it. Their own stream (of the run's seed and draw), so
    that the other episodes are the draws they were without them, and the validation's (K + V
    drawn) holds these same ones."""
    rng = np.random.default_rng([config.seed, SCENARIO_STREAM, PUSH_EPISODE_STREAM, rb.draw])
    out = []
    for j in range(rb.push_episodes):
        # the strength drawn at the bounds too, so that the times are the same either way
        time, strength = float(rng.uniform(*rb.push_window)), float(rng.uniform(0.0, rb.push))
        forward = j % 2 == 0
        s = dataclasses.replace(
            UNPERTURBED,
            push_time=time,
            push_impulse=(rb.push if rb.magnitudes == "bounds" else strength) * (1.0 if forward else -1.0),
            kind="push forward" if forward else "push backward",
        )
        out.append(s)
    return out


# a scenario that perturbs nothing: what a grid episode (below) starts from
UNPERTURBED = Scenario(**{**NOMINAL, "push_time": 0.0, "noise_seed": 0})


def offset_grid(lo: float, hi: float, n: int) -> np.ndarray:
    """n points evenly spaced in [lo, hi], each in the middle of its 1/n of the range: over the
    default push window (0.5, 3.0) s no n puts one at 1 s or 2 s, and over FLOOR_STEP_AHEAD no
    even n at 0.3 m, the robustness suite's push times and floor-step place."""
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def grid_scenarios(push: float, times: np.ndarray, floor_step: float, aheads: np.ndarray) -> list[Scenario]:
    """The push of `push` N·s forward and backward at each time (in that order, time by time),
    then the floor step `floor_step` m high at each place ahead; nothing else perturbed."""
    out = [
        dataclasses.replace(UNPERTURBED, push_time=float(t), push_impulse=sign * push, kind=kind)
        for t in times
        for sign, kind in ((1.0, "push forward"), (-1.0, "push backward"))
    ]
    out += [
        dataclasses.replace(UNPERTURBED, floor_step=floor_step, floor_step_ahead=float(a), kind="floor step")
        for a in aheads
    ]
    return out


def validation_grid(config: Config) -> list[Scenario]:
    """The validated choice's grid (`choice.pushes`, `choice.steps`): the full push of the run's
    range (robustness.ranges.push; choice.push where set) forward and backward at choice.pushes
    times evenly over the push window, and the full floor step of its ranges at choice.steps
    places evenly over FLOOR_STEP_AHEAD. Fixed
    episodes draw a push's time and a step's place once, and a gait can pass at those and fail
    between them (studies/LOG.md, "How hard a push the walkers take at every phase"); the grid
    looks at every phase."""
    choice, rb = config.choice, plan.ranged(config)
    times = offset_grid(*rb.push_window, choice.pushes)  # n = 0: empty
    aheads = offset_grid(*FLOOR_STEP_AHEAD, choice.steps)
    return grid_scenarios(config.grid_push, times, rb.floor_step, aheads)


def staircase(s: Scenario, rises: int, rng: np.random.Generator) -> Scenario:
    """Scenario s with its floor step a staircase of `rises` rises: FLOOR_STEP_AHEAD cut into
    that many equal parts, the drawn place moved to the same place in the first part and a
    place drawn in each of the others (uniformly: evenly spaced rises would meet a gait whose
    stride is their spacing at one phase of its step, as one step does)."""
    lo, hi = FLOOR_STEP_AHEAD
    part = (hi - lo) / rises
    first = lo + (s.floor_step_ahead - lo) / rises
    more = tuple(float(lo + (j + rng.uniform()) * part) for j in range(1, rises))
    return dataclasses.replace(s, floor_step_ahead=first, floor_step_more=more)


def factors(config: Config, rb: Episodes) -> list[str]:
    """The quantities a one-factor episode of rb for this config's robots can perturb, in the
    order episodes take them (Episodes.perturbed_kinds)."""
    kinds = rb.perturbed_kinds(config.body.model)
    if not kinds:  # a model-A robot whose ranges perturb its upper body only
        raise ConfigError(NOTHING_TO_PERTURB)
    return kinds


def one_factor(s: Scenario, kind: str, occurrence: int, rb: Episodes) -> Scenario:
    """Scenario s with every quantity nominal but `kind`, its `occurrence`-th episode: the drawn
    value where one was drawn, or with `magnitudes = "bounds"` its range's end (FACTORS); the
    timestep's divisors finest first over its episodes (÷ 1 is no perturbation); the push
    forward or backward, of the drawn strength; the full delay (0..d may draw none)."""
    if kind == "timestep":
        finer = timestep_divisors(rb)[1:][::-1]
        value: dict[str, Any] = {"timestep_divisor": finer[occurrence % len(finer)] if finer else 1}
    else:
        # where the suite tests both ends, the low one in a kind's first episode and the high one
        # in its next (friction -30 % is where our walkers slip: the harder end leads when K
        # covers a kind once)
        name, drawn, bound = FACTORS[kind]
        side = -1.0 if occurrence % 2 == 0 else 1.0
        value = {name: bound(rb, side) if rb.magnitudes == "bounds" else drawn(s, rb)}
    return dataclasses.replace(s, **{**NOMINAL, **value}, kind=kind)


def timestep_divisors(rb: Episodes) -> list[int]:
    """The timestep's divisors an episode can take, 1 (the run's own step) first."""
    return [2**k for k in range(rb.finest_timestep_divisor.bit_length())]


def _push_strength(s: Scenario, rb: Episodes) -> float:
    return abs(s.push_impulse)


Drawn = Callable[[Scenario, Episodes], Any]
Bound = Callable[[Episodes, float], Any]
# each one-factor kind but the timestep: the Scenario field it sets, its value drawn (from the
# episode's draws), and its value at the end of its range on a side (-1: low, +1: high)
FACTORS: dict[str, tuple[str, Drawn, Bound]] = {
    "push forward": ("push_impulse", _push_strength, lambda rb, side: rb.push),
    "push backward": ("push_impulse", lambda s, rb: -_push_strength(s, rb), lambda rb, side: -rb.push),
    "link masses": ("mass", lambda s, rb: s.mass, lambda rb, side: 1.0 + side * rb.mass),
    "upper body mass": (
        "upper_body_mass",
        lambda s, rb: s.upper_body_mass,
        lambda rb, side: 1.0 + side * rb.upper_body_mass,
    ),
    "friction": ("friction", lambda s, rb: s.friction, lambda rb, side: 1.0 + side * rb.friction),
    "torque limit": ("torque_limit", lambda s, rb: s.torque_limit, lambda rb, side: 1.0 - rb.torque_limit),
    "sensor noise": ("noise", lambda s, rb: s.noise, lambda rb, side: rb.noise),
    "delay": ("delay", lambda s, rb: rb.delay, lambda rb, side: rb.delay),
    "floor step": ("floor_step", lambda s, rb: s.floor_step, lambda rb, side: rb.floor_step),
}


def _episode(
    bp: Blueprint,
    ph: Phenotypes,
    models: list[mujoco.MjModel],
    sim: SimConfig,
    threads: int,
    s: Scenario | None,
) -> RolloutResult:
    """One episode of every robot on models: the nominal one (s None), or scenario s's, whose
    floor step, if any, models already carry."""
    disturbance = Disturbance()
    if s is not None:
        sim = dataclasses.replace(sim, timestep=sim.timestep / s.timestep_divisor)
        models = [
            perturbed_model(m, s.mass, s.upper_body_mass, s.friction, s.torque_limit, sim.timestep)
            for m in models
        ]
        noise = noise_table(s.noise_seed, s.noise, sim.control_steps, models[0].nu, free_base(models[0]))
        disturbance = Disturbance(noise, s.delay, (s.push_time,), s.push_impulse)
    return engine.rollout_models(
        models,
        ph.initial,
        bp.controller,
        ph.params,
        ph.controller_state,
        sim,
        threads=threads,
        terminate=sim.terminate,
        disturbance=disturbance,
    )


def _stepped(xmls: Sequence[str], nominal: RolloutResult, s: Scenario) -> list[mujoco.MjModel]:
    """Each robot (its MJCF text) on a floor with the scenario's step, ahead of it in the
    direction its nominal episode went (robots walk either way): a model per robot, as the
    suite's floor step has."""
    out = []
    for i, xml in enumerate(xmls):
        start, end = float(nominal.com_start[i]), float(nominal.com_end[i])
        at, direction = step_place(start, end, s.floor_step_ahead)
        more = [step_place(start, end, ahead)[0] for ahead in s.floor_step_more]
        out.append(stepped_model(xml, at, direction, s.floor_step, more))
    return out


def episodes(
    config: Config, rb: Episodes, bits: np.ndarray, threads: int, these: Sequence[Scenario] | None = None
) -> tuple[RolloutResult, list[RolloutResult]]:
    """The nominal episode of every chromosome and, in the order scenarios() draws rb's (or in
    the order of `these`, a list of scenarios laid out by hand), its perturbed ones."""
    bp = Blueprint(config)
    ph = bp.decode(bits)  # once: every episode runs the same robots
    models = compile_batch(ph.morphologies, config.sim)
    nominal = _episode(bp, ph, models, config.sim, threads, None)
    perturbed = []
    xmls: list[str] = []  # the robots' MJCF, written once for every scenario with a floor step
    for s in scenarios(config, rb) if these is None else these:
        episode_models = models
        if s.floor_step > 0:
            xmls = xmls or [to_mjcf(m, config.sim) for m in ph.morphologies]
            episode_models = _stepped(xmls, nominal, s)
        perturbed.append(_episode(bp, ph, episode_models, config.sim, threads, s))
    return nominal, perturbed


def simulate(
    config: Config, rb: Episodes, bits: np.ndarray, threads: int
) -> tuple[RolloutResult, dict[str, np.ndarray]]:
    """The nominal episode of every chromosome (what the run's records describe, what a replay
    shows) and the objectives combined over it and rb's perturbed ones."""
    nominal, perturbed = episodes(config, rb, bits, threads)
    everyone = (nominal, *perturbed)
    runs = [objectives.evaluate(r) for r in everyone]
    if rb.falls == "scaled":
        seconds = config.sim.episode_seconds
        runs = [objectives.scaled_by_time_up(v, r, seconds) for v, r in zip(runs, everyone, strict=True)]
    return nominal, combine(runs, rb.combine)


# combine = "worst-in-phase-2": phase 1's objective by the mean, phase 2's by the worst
WORST_IN_PHASE_2: dict[str, Callable[..., np.ndarray]] = {
    "distance": np.mean,
    "efficiency": np.min,
    "movability": np.min,
}


def combine(runs: Sequence[dict[str, np.ndarray]], how: str) -> dict[str, np.ndarray]:
    """Each objective's mean over the episodes, or its worst (all are maximised), or with
    "worst-in-phase-2" the mean distance (phase 1 selects on it alone) and the worst
    efficiency and movability (phase 2's): phase 1 then finds gaits that walk on the whole,
    and phase 2 keeps those that step regularly in every episode."""
    if how == "worst-in-phase-2":
        reducers = WORST_IN_PHASE_2
    else:
        reducers = dict.fromkeys(objectives.NAMES, np.mean if how == "mean" else np.min)
    return {name: reducers[name](np.stack([r[name] for r in runs]), axis=0) for name in objectives.NAMES}
