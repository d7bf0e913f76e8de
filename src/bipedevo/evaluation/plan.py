"""The run's plan: which episodes each phase and generation of a run is simulated under.

The config is data; this module reads it once per question and answers it: for a generation, the
config its robots are simulated under (phase 1 of a curriculum sees its floor-step and push
episodes, phase 2 its own count, a redrawn generation its own draw), and every config a run's
generations are simulated under (what a lockstep sweep checks a seat's calls against). The
evolution loop, the choice and the summaries ask here; nothing here writes back into a config.
"""

from __future__ import annotations

import dataclasses

from bipedevo.config import Config, RobustnessConfig


def generation_draw(phase: int, generation: int) -> int:
    """The draw of the scenario stream generation `generation` of `phase` takes under
    `robustness.redraw = "generation"`: never 0, the run's fixed one."""
    return phase * 1_000_000 + generation


def evaluated_in(config: Config, phase: int, generation: int | None = None) -> Config:
    """The config generation `generation` of `phase` is simulated under (None: the phase's
    last, whose members the phase ends with): this one, or with `robustness.phase1 = false`
    phase 1's without its perturbed episodes (with `phase1_floor_steps`, with its floor-step
    episodes only, and its push episodes from `phase1_push_from` on), and with `robustness.redraw
    = "generation"` the generation's own draw (with "phase1", in phase 1 only)."""
    rb = config.robustness
    if generation is None:
        generation = (config.phase1 if phase == 1 else config.phase2).generations - 1
    if phase == 1 and not rb.phase1 and rb.episodes > 0:
        if rb.phase1_floor_steps:
            # and drawn anew by generation below, as phase 2's
            rb = phase1_perturbed(rb, pushed=generation >= rb.phase1_push_from)
        else:
            nominal = dataclasses.replace(
                rb,
                episodes=0,
                push_episodes=0,
                phase1_push_episodes=0,
                phase1_push_from=0,
                phase1_pushed_floor_steps=0,
            )
            return dataclasses.replace(config, robustness=nominal)
    if phase == 1 and rb.redraw == "phase1":
        rb = dataclasses.replace(rb, redraw="generation")  # phase 1's own: drawn by generation
    if rb.redrawn:
        rb = dataclasses.replace(rb, draw=generation_draw(phase, generation))
    return config if rb is config.robustness else dataclasses.replace(config, robustness=rb)


def simulated_under(config: Config) -> tuple[Config, ...]:
    """Every config this run's generations are simulated under (evaluated_in), each with the
    scenario stream's own draw: the run's, phase 1's at its first generation and at its last
    (they differ with `phase1_push_from`), and phase 2's (one for all its generations, draws
    aside)."""
    return (
        config,
        undrawn(evaluated_in(config, 1, 0)),
        undrawn(evaluated_in(config, 1)),
        undrawn(evaluated_in(config, 2)),
    )


def undrawn(config: Config) -> Config:
    """This config with the scenario stream's own draw: what a phase's generations share."""
    if config.robustness.draw == 0:
        return config
    return dataclasses.replace(config, robustness=dataclasses.replace(config.robustness, draw=0))


def phase1_perturbed(rb: RobustnessConfig, pushed: bool = True) -> RobustnessConfig:
    """Phase 1's evaluation under `phase1_floor_steps`: that many episodes that perturb the
    floor step alone (every other range at 0, one factor), evaluated in phase 1, and with
    `phase1_push_episodes` (where `pushed`: from `phase1_push_from` on) that many of the push
    alone after them, and the floor steps `phase1_pushed_floor_steps` where it is set."""
    pushed = pushed and rb.phase1_push_episodes > 0
    floor_steps = dataclasses.replace(
        rb,
        episodes=(rb.phase1_pushed_floor_steps if pushed else 0) or rb.phase1_floor_steps,
        phase1=True,
        phase1_floor_steps=0,
        push_episodes=0,
        factors="one",
        mass=0.0,
        upper_body_mass=0.0,
        friction=0.0,
        torque_limit=0.0,
        push=0.0,
        pushes="drawn",  # none to alternate or keep apart: the push is 0
        noise=0.0,
        delay=0,
        finest_timestep_divisor=1,
        phase1_push_episodes=0,
        phase1_push_from=0,
        phase1_pushed_floor_steps=0,
    )
    if not pushed:
        return floor_steps
    # the run's push, in its own episodes only
    return dataclasses.replace(
        floor_steps,
        push=rb.push,
        pushes="separate",
        push_episodes=rb.phase1_push_episodes,
    )
