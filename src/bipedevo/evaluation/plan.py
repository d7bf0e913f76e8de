"""The run's plan: which episodes each phase and generation of a run is simulated under.

The config names a plan (`robustness.plan`) and sets its size and ranges; the plan, a function
in the registry PLANS, resolves them once per question into `Episodes`, the data the scenarios
are drawn from (scenarios.py). Evaluators, the evolution loop, the choice and the summaries ask
here; nothing here writes back into a config. A plan's name carries a version, as Gymnasium's
ids do: a plan that changed would be another name, so a run that names one stays that run.

- "nominal": the paper's one episode, in both phases.
- "drawn-v1": `episodes` episodes beside the nominal one in both phases, each drawing every
  quantity of the ranges at once, drawn once for the run; objectives the mean over them.
- "timestep-v1": the nominal episode and one at half the timestep in both phases, the worst of
  the two: walkers whose gait a finer integrator step does not undo (issue 59).
- "curriculum-v1": the schedule that met the robustness target (docs/robustness.md). Phase 2:
  `episodes` one-factor episodes at the ends of the ranges and six full pushes, forward and
  backward; the mean distance and the worst efficiency and movability; a fall costs the time
  it was down. Phase 1: the nominal episode and a two-rise staircase drawn anew each
  generation, and from the middle of phase 1 on three staircases and two full pushes.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

from bipedevo.config import Config, PerturbationRanges

_RANGES = PerturbationRanges()
PUSH_WINDOW = (0.5, 3.0)  # s: when a push comes (the robustness suite's pushes at 1 s and 2 s lie in it)


@dataclass(frozen=True)
class Episodes:
    """What one generation's robots are simulated under: their nominal episode and `episodes`
    perturbed ones (then `push_episodes` more), and how their objectives combine."""

    episodes: int = 0  # perturbed episodes beside the nominal one (0: the nominal alone)
    # the objectives over the episodes: the mean, or "worst-in-phase-2": the mean distance and
    # the worst efficiency and movability (phase 2 keeps what steps regularly in every episode)
    combine: Literal["mean", "worst", "worst-in-phase-2"] = "mean"
    # "scaled": a fall costs phase 2's objectives the time the robot was down (docs/paper.md)
    falls: Literal["kept", "scaled"] = "kept"
    # "all" quantities drawn at once, or "one": episode i perturbs the i-th in turn (factors())
    factors: Literal["all", "one"] = "all"
    # a one-factor episode's value: "drawn" in its range, or the range's end ("bounds")
    magnitudes: Literal["drawn", "bounds"] = "drawn"
    # "separate": no push in the `episodes`, the push in the `push_episodes` alone
    pushes: Literal["drawn", "separate"] = "drawn"
    push_episodes: int = 0  # full pushes after the episodes, forward and backward in turn
    floor_rises: int = 1  # the floor step's rises: 1, one step up; n, a staircase
    draw: int = 0  # which draw of the scenario stream: 0 the run's own, others a generation's
    redrawn: bool = False  # each generation draws its own: carried members are evaluated again
    # the ranges (config.robustness.ranges, its defaults; 0 where the plan perturbs nothing of it)
    mass: float = _RANGES.mass
    upper_body_mass: float = _RANGES.upper_body_mass
    friction: float = _RANGES.friction
    torque_limit: float = _RANGES.torque_limit
    push: float = _RANGES.push
    push_window: tuple[float, float] = PUSH_WINDOW
    noise: float = _RANGES.noise
    delay: int = _RANGES.delay
    finest_timestep_divisor: int = _RANGES.finest_timestep_divisor
    floor_step: float = _RANGES.floor_step

    @property
    def perturbed_episodes(self) -> int:
        """How many perturbed episodes a chromosome runs beside its nominal one: `episodes` and
        the `push_episodes` after them (none where there are no episodes)."""
        return self.episodes + self.push_episodes if self.episodes > 0 else 0

    def perturbed_kinds(self, model: str) -> list[str]:
        """What a `factors = "one"` episode of a robot of body `model` can perturb, in the order
        episodes take them: the quantities whose range is above 0."""
        pushed = self.push > 0 and self.pushes != "separate"  # "separate": in push_episodes alone
        candidates = {
            "timestep": self.finest_timestep_divisor > 1,
            "push forward": pushed,
            "push backward": pushed,
            "link masses": self.mass > 0,
            "upper body mass": self.upper_body_mass > 0 and model == "B",
            "friction": self.friction > 0,
            "torque limit": self.torque_limit > 0,
            "sensor noise": self.noise > 0,
            "delay": self.delay > 0,
            "floor step": self.floor_step > 0,
        }
        return [name for name, on in candidates.items() if on]


NOMINAL = Episodes()


def generation_draw(phase: int, generation: int) -> int:
    """The draw of the scenario stream a redrawn generation takes: never 0, the run's fixed one."""
    return phase * 1_000_000 + generation


def ranged(config: Config) -> Episodes:
    """No perturbed episode, the config's ranges: what every plan starts from (and what the
    validated choice draws its fresh episodes from under the nominal plan)."""
    r = config.robustness.ranges
    return Episodes(**{f.name: getattr(r, f.name) for f in dataclasses.fields(r)})


def _nominal(config: Config, phase: int, generation: int) -> Episodes:
    return ranged(config)


def _drawn(config: Config, phase: int, generation: int) -> Episodes:
    return dataclasses.replace(ranged(config), episodes=config.robustness.episodes)


# curriculum-v1's counts (studies/LOG.md's sweeps chose each; docs/robustness.md says why)
CURRICULUM_PHASE2_PUSHES = 6  # full pushes beside phase 2's one-factor episodes
CURRICULUM_RISES = 2  # a staircase's rises: a foot that drags trips on one of them
CURRICULUM_STAIRCASES = (1, 3)  # phase 1's staircases before and after its pushes begin
CURRICULUM_PHASE1_PUSHES = 2  # phase 1's full pushes from the middle of phase 1 on


def _unperturbed(ep: Episodes) -> Episodes:
    """ep with no mass, friction, torque, push, noise or delay perturbed (its floor step and
    timestep left as they are): what a plan that perturbs one thing starts from."""
    return dataclasses.replace(
        ep, mass=0.0, upper_body_mass=0.0, friction=0.0, torque_limit=0.0, push=0.0, noise=0.0, delay=0
    )


def _curriculum(config: Config, phase: int, generation: int) -> Episodes:
    base = dataclasses.replace(
        ranged(config),
        combine="worst-in-phase-2",
        falls="scaled",
        factors="one",
        magnitudes="bounds",
        floor_rises=CURRICULUM_RISES,
    )
    if phase == 2:  # drawn once for the run
        return dataclasses.replace(
            base, episodes=config.robustness.episodes, push_episodes=CURRICULUM_PHASE2_PUSHES
        )
    # phase 1 finds walkers on its staircases first; the pushes then select among them
    pushed = generation >= config.phase1.generations // 2
    floor_only = dataclasses.replace(
        _unperturbed(base),
        episodes=CURRICULUM_STAIRCASES[pushed],
        finest_timestep_divisor=1,
        redrawn=True,  # a fixed staircase's places can be fitted; drawn anew they cannot
        draw=generation_draw(phase, generation),
    )
    if not pushed:
        return floor_only
    return dataclasses.replace(
        floor_only, push=base.push, pushes="separate", push_episodes=CURRICULUM_PHASE1_PUSHES
    )


def _timestep(config: Config, phase: int, generation: int) -> Episodes:
    """The nominal episode and one at half the timestep, in both phases; the worst of the two
    (phase 1's distance, phase 2's efficiency and movability), a fall costing its time. Nothing
    else is perturbed, whatever the ranges say."""
    return dataclasses.replace(
        _unperturbed(ranged(config)),
        floor_step=0.0,
        finest_timestep_divisor=2,
        episodes=1,
        combine="worst",
        falls="scaled",
        factors="one",
        magnitudes="bounds",
    )


Plan = Callable[[Config, int, int], Episodes]
PLANS: dict[str, Plan] = {
    "nominal": _nominal,
    "drawn-v1": _drawn,
    "curriculum-v1": _curriculum,
    "timestep-v1": _timestep,
}


def episodes(config: Config, phase: int, generation: int | None = None) -> Episodes:
    """The episodes generation `generation` of `phase` is simulated under (None: the phase's
    last, whose members the phase ends with)."""
    if generation is None:
        generation = (config.phase1 if phase == 1 else config.phase2).generations - 1
    return PLANS[config.robustness.plan](config, phase, generation)


def final(config: Config) -> Episodes:
    """The episodes phase 2's last generation saw: what the final front's objectives are
    combined over, and what an evaluation outside a run (bipedevo.evaluate) runs."""
    return episodes(config, 2)


def undrawn(ep: Episodes) -> Episodes:
    """These episodes with the scenario stream's own draw: what a phase's generations share."""
    return ep if ep.draw == 0 else dataclasses.replace(ep, draw=0)


def simulated_under(config: Config) -> tuple[Episodes, ...]:
    """Every set of episodes this run's generations are simulated under, each with the stream's
    own draw: phase 1's at its first generation and at its last (a curriculum's differ), and
    phase 2's (one for all its generations, draws aside)."""
    return (
        undrawn(episodes(config, 1, 0)),
        undrawn(episodes(config, 1)),
        undrawn(final(config)),
    )
