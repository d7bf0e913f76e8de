"""The settings of a run, as frozen dataclasses: data only.

A setting the paper gives carries its value; one it does not give carries a default a robotics
engineer would defend, and docs/paper.md says which is which. The defaults are the current config
version's (versions.py); validation happens once, at load (io.py): an unknown key, a wrong type or
an out-of-range value is a ConfigError naming the key, the value and what is allowed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from bipedevo.config.fields import ConfigError
from bipedevo.config.fields import bounds as _range
from bipedevo.config.versions import VERSION

PRESETS = ("paper-nn", "paper-oscillator", "quick", "quick-oscillator", "quick-oscillator-robust")


@dataclass(frozen=True)
class BodyConfig:
    """The robot's body (paper Sec. II-A for model A, Sec. IV for model B)."""

    model: Literal["A", "B"] = "A"
    leg_length: float = field(default=0.28, metadata=_range(0.0, 2.0, open_lo=True))
    link_density: float = field(default=0.314, metadata=_range(0.0, 100.0, open_lo=True))
    upper_body_length: float = field(default=0.3, metadata=_range(0.0, 2.0, open_lo=True))
    upper_body_mass: float = field(default=1.0, metadata=_range(0.0, 100.0, open_lo=True))
    # None: the paper's value for the model, 1.0 N·m (A) or 2.0 N·m (B)
    torque_limit: float | None = field(default=None, metadata=_range(0.0, 100.0, open_lo=True))
    # the shank's share of the leg is evolved inside [shank_min, shank_max] (fractions of the leg)
    shank_min: float = field(default=0.1, metadata=_range(0.0, 1.0, open_lo=True))
    shank_max: float = field(default=0.9, metadata=_range(0.0, 1.0, open_lo=True))

    @property
    def max_torque(self) -> float:
        if self.torque_limit is not None:
            return self.torque_limit
        return 1.0 if self.model == "A" else 2.0

    def _check(self) -> None:
        if self.shank_min >= self.shank_max:
            raise ConfigError(
                f"body.shank_min ({self.shank_min}) must be below body.shank_max ({self.shank_max})"
            )


@dataclass(frozen=True)
class SimConfig:
    """Physics and episode settings the paper does not state (see docs/paper.md)."""

    timestep: float = field(default=0.001, metadata=_range(1e-5, 0.02))
    control_dt: float = field(default=0.005, metadata=_range(1e-5, 0.1))
    integrator: Literal["implicitfast", "euler", "rk4", "implicit"] = "implicitfast"
    episode_seconds: float = field(default=5.0, metadata=_range(0.0, 600.0, open_lo=True))
    gravity: float = field(default=9.81, metadata=_range(0.0, 100.0))
    friction: float = field(default=1.0, metadata=_range(0.0, 10.0))
    link_radius: float = field(default=0.01, metadata=_range(0.0, 0.1, open_lo=True))
    foot_radius: float = field(default=0.012, metadata=_range(0.0, 0.1, open_lo=True))
    # viscous friction of a geared servo (0.1 N·m at 5 rad/s, a tenth of model A's torque):
    # near-frictionless joints make walkers too rare for phase 1 to find (docs/paper.md)
    joint_damping: float = field(default=0.02, metadata=_range(0.0, 10.0))
    armature: float = field(default=1e-5, metadata=_range(0.0, 1.0))
    # time constant of the joint-limit constraint: MuJoCo's default (0.02 s) lets a 1 N·m
    # torque push a 40 g shank a whole radian past its stop; 2 ms (two steps) holds it
    joint_limit_timeconst: float = field(default=0.002, metadata=_range(0.0, 1.0, open_lo=True))
    # both feet must stay off the ground this long before the robot counts as airborne:
    # contacts chatter for a few milliseconds at every impact
    flight_tolerance: float = field(default=0.01, metadata=_range(0.0, 1.0))
    # a foot must have been off the floor this long for its landing to be a touchdown: a
    # shorter lift is a bounce or a tap, not a swing (a 0.28 m leg swings in ~0.3-0.5 s)
    min_swing_time: float = field(default=0.1, metadata=_range(0.0, 10.0))
    # a step's length for eq. 6: "absolute", |x_landing - x_other| (the paper's reading), or
    # "signed", the landing foot's lead over the other in the direction the robot went, negative
    # when it lands behind: an absolute length lets a split stance that lifts each foot in turn
    # score regular steps of its width without moving (docs/paper.md, "a step")
    step_length: Literal["absolute", "signed"] = "signed"
    # time constant of every contact with the floor (MuJoCo's solref, damping ratio 1): 2 ms is
    # the stiffest MuJoCo resolves at the 1 ms step, and the same floor at any finer step, where
    # MuJoCo's 20 ms lets a landing foot sink ~2 mm (docs/paper.md, "The floor")
    contact_timeconst: float = field(default=0.002, metadata=_range(0.0, 1.0, open_lo=True))
    # a part of the robot counts as touching the floor once its lowest point comes within this
    # distance of the floor plane, whatever the contact's depth (or when MuJoCo finds a contact):
    # a shank or a trunk ends the episode, a foot is on the floor. 0.5 mm is a quarter of the
    # 2 mm a foot's sphere reaches below its shank's end; 0 counts MuJoCo's contacts only
    touch_margin: float = field(default=0.0005, metadata=_range(0.0, 0.1))
    # when "only the feet touch" is decided: "control_step" reads the
    # state after each control period's physics steps; "physics_step" also ends the episode
    # ("fell", at that control step) for a part other than a foot that touched at any physics
    # step in between: a landing's deepest instant lasts about a millisecond, less than the 5 ms
    # control period. Foot contact and flight are still read at the control steps
    touch_check: Literal["control_step", "physics_step"] = "control_step"
    # "compiled": the controller and the per-step read-outs run in compiled code beside
    # MuJoCo, a whole episode per call (bipedevo.engine, docs/engine.md); "python": the NumPy
    # loop, the reference, one Python step per control step
    loop: Literal["python", "compiled"] = "compiled"
    # true: the root's vertical speed at t = 0 is the one that holds the supporting foot still
    # vertically, so that the evolved initial velocities neither lift it off nor drive it into
    # the floor; false: the root starts with no vertical speed
    planted_start: bool = False
    # false runs every robot for the whole episode whatever it does (benchmarks, studies of
    # failures); the paper terminates on a fall or when both feet leave the floor
    terminate: bool = True
    # a joint or base speed beyond this is a numerical divergence, not a gait
    max_speed: float = field(default=1000.0, metadata=_range(0.0, 1e9, open_lo=True))

    @property
    def substeps(self) -> int:
        """Physics steps per control step."""
        return round(self.control_dt / self.timestep)

    @property
    def control_steps(self) -> int:
        """Control steps in one episode."""
        return math.ceil(round(self.episode_seconds / self.control_dt, 9))

    def _check(self) -> None:
        ratio = self.control_dt / self.timestep
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ConfigError(
                f"sim.control_dt ({self.control_dt}) must be a whole multiple of "
                f"sim.timestep ({self.timestep})"
            )
        if self.joint_limit_timeconst < 2 * self.timestep - 1e-12:
            raise ConfigError(
                f"sim.joint_limit_timeconst ({self.joint_limit_timeconst}) must be at least twice "
                f"sim.timestep ({self.timestep}): MuJoCo cannot resolve a stiffer constraint"
            )
        if self.contact_timeconst < 2 * self.timestep - 1e-12:
            raise ConfigError(
                f"sim.contact_timeconst ({self.contact_timeconst}) must be at least twice "
                f"sim.timestep ({self.timestep}): MuJoCo cannot resolve a stiffer contact"
            )
        if self.touch_margin > 0 and self.touch_margin >= self.foot_radius - self.link_radius:
            raise ConfigError(
                f"sim.touch_margin ({self.touch_margin}) must be less than sim.foot_radius - "
                f"sim.link_radius ({self.foot_radius - self.link_radius:g}): a foot standing on the "
                "floor would count as a shank touching it"
            )
        if self.foot_radius < self.link_radius:
            raise ConfigError(
                f"sim.foot_radius ({self.foot_radius}) must be at least sim.link_radius "
                f"({self.link_radius}): the foot sphere must reach the floor before the shank"
            )


@dataclass(frozen=True)
class NetworkConfig:
    """The mirrored layered network (paper Sec. II-B)."""

    hidden: int = field(default=10, metadata=_range(1, 256))
    weight_bits: int = field(default=10, metadata=_range(1, 32))
    weight_range: float = field(default=4.0, metadata=_range(0.0, 1000.0, open_lo=True))
    # hidden -> output weights span +-output_range: a smaller span makes gentle torques,
    # which a robot of 0.18 kg with 1 N·m joints needs, as likely as saturated ones
    output_range: float = field(default=1.0, metadata=_range(0.0, 1000.0, open_lo=True))


@dataclass(frozen=True)
class OscillatorConfig:
    """The Matsuoka–Taga oscillator (paper Sec. IV); ranges of the evolved constants."""

    param_bits: int = field(default=7, metadata=_range(1, 32))
    state_bits: int = field(default=5, metadata=_range(1, 32))
    tau_range: tuple[float, float] = (0.02, 0.3)
    tau_adapt_range: tuple[float, float] = (0.1, 1.5)
    beta_range: tuple[float, float] = (0.5, 5.0)
    tonic_range: tuple[float, float] = (0.0, 5.0)
    inhibition_range: tuple[float, float] = (0.5, 4.0)
    coupling_range: tuple[float, float] = (-2.0, 2.0)
    feedback_range: tuple[float, float] = (-3.0, 3.0)
    gain_range: tuple[float, float] = (0.0, 2.0)
    initial_u_range: tuple[float, float] = (0.0, 1.0)
    # what the oscillator's output y_flexor - y_extensor drives: "torque" (the paper's eq. 7-9
    # read as torques; bipedevo's first version) or "servo" (a target angle for a PD servo per
    # joint, as PINO's hobby servos take; docs/controllers.md)
    drive: Literal["torque", "servo"] = "torque"
    # the hip angle fed back (and servoed): "relative" to the trunk, or the thigh's "absolute"
    # angle from the vertical (Taga, Yamaguchi & Shimizu 1991)
    thigh_angle: Literal["relative", "absolute"] = "relative"
    # the stance hip holds the trunk upright from its pitch and pitch rate (Taga 1995's
    # posture controller); +3 genes
    posture: bool = False
    # at each touchdown (a foot landing after phase_reset_swing s in the air) the neurons are
    # set back to their evolved initial state, mirrored when the right foot lands (Aoi &
    # Tsuchiya's phase resetting): every step then starts from the same phase
    phase_reset: bool = False
    # servo drive: the hip targets move with the hip's distance d ahead of the stance foot and
    # its forward speed v, target += c_d d + c_v v (SIMBICON's foot placement); +2 genes
    placement: bool = False
    placement_d_range: tuple[float, float] = (-3.0, 3.0)
    placement_v_range: tuple[float, float] = (-1.5, 1.5)

    def _check(self) -> None:
        if self.placement and self.drive != "servo":
            raise ConfigError(
                "controller.oscillator.placement = true moves servo targets: it needs "
                "controller.oscillator.drive = 'servo'"
            )
        if self.touch_threshold > 0.0 and not self.phase_reset:
            raise ConfigError(
                f"controller.oscillator.touch_threshold = {self.touch_threshold:g} is the phase reset's "
                "touchdown test: it needs controller.oscillator.phase_reset = true"
            )

    phase_reset_swing: float = field(default=0.1, metadata=_range(0.0, 10.0))
    # phase reset: a foot has landed when its force exceeds this many body weights. 0 (every
    # result so far) reads any force as a touchdown, so sensor noise on an unloaded foot resets
    # the neurons at random; a touch sensor's threshold above its noise does not
    # (studies/LOG.md, "The oscillator under the same evaluation")
    touch_threshold: float = field(default=0.0, metadata=_range(0.0, 1.0))
    # servo drive: target = bias + amplitude * (y_flexor - y_extensor), per joint type
    amplitude_range: tuple[float, float] = (0.0, 1.5)
    hip_bias_range: tuple[float, float] = (-0.5, 0.5)
    knee_bias_range: tuple[float, float] = (0.0, 1.0)
    servo_kp_range: tuple[float, float] = (0.5, 8.0)
    hip_kd_range: tuple[float, float] = (0.0, 0.3)
    # a knee servo damping above ~0.05 N·m·s/rad is unstable under the 5 ms hold on a 40 g shank
    knee_kd_range: tuple[float, float] = (0.0, 0.04)
    posture_kp_range: tuple[float, float] = (0.0, 20.0)
    posture_kd_range: tuple[float, float] = (0.0, 1.0)
    posture_pitch_range: tuple[float, float] = (-0.2, 0.3)


@dataclass(frozen=True)
class ControllerConfig:
    kind: Literal["network", "oscillator"] = "network"
    network: NetworkConfig = NetworkConfig()
    oscillator: OscillatorConfig = OscillatorConfig()


@dataclass(frozen=True)
class GenomeConfig:
    """How the initial state and the body are encoded (paper Sec. II-C)."""

    encoding: Literal["gray", "binary"] = "gray"
    state_bits: int = field(default=6, metadata=_range(1, 32))
    shank_bits: int = field(default=8, metadata=_range(1, 32))
    # ranges of the initial state: the root link's pitch, joint rates, forward speed
    pitch_range: float = field(default=0.4, metadata=_range(0.0, math.pi))
    joint_rate_range: float = field(default=2.0, metadata=_range(0.0, 100.0))
    pitch_rate_range: float = field(default=2.0, metadata=_range(0.0, 100.0))
    forward_speed_range: tuple[float, float] = (-0.5, 0.5)


@dataclass(frozen=True)
class Phase1Config:
    """Phase 1: walking distance (paper Sec. II-C, Table I, eq. 4)."""

    population: int = field(default=200, metadata=_range(2, 100000))
    generations: int = field(default=600, metadata=_range(1, 1000000))
    crossover: Literal["one_point", "two_point", "uniform"] = "one_point"
    crossover_rate: float = field(default=0.6, metadata=_range(0.0, 1.0))
    mutation_rate: float = field(default=0.01, metadata=_range(0.0, 1.0))
    elites: int = field(default=2, metadata=_range(0, 100000))
    # roulette on the raw distance ("none") barely tells 0.30 m from 0.35 m; "window"
    # subtracts the population's worst first (GENESIS's scaling window), "linear" is
    # Goldberg's linear scaling to twice the mean for the best
    fitness_scaling: Literal["none", "window", "linear"] = "window"

    def _check(self) -> None:
        if self.elites >= self.population:
            raise ConfigError(
                f"phase1.elites ({self.elites}) must be below phase1.population ({self.population})"
            )


@dataclass(frozen=True)
class Phase2Config:
    """Phase 2: efficiency and regularity, Pareto-based (paper Sec. II-C, Table I, eq. 5-6)."""

    population: int = field(default=200, metadata=_range(2, 100000))
    generations: int = field(default=300, metadata=_range(0, 1000000))
    mutation_rate: float = field(default=0.01, metadata=_range(0.0, 1.0))
    # phase 1's best distinct chromosomes that start phase 2, the rest drawn at random; 0: none
    seeds_from_phase1: int = field(default=20, metadata=_range(0, 100000))
    # m; > 0 (a departure from Sec. II-C, off by default): a member whose f_distance falls short
    # of it is ranked behind every member that goes it, in tournaments, survival and the final
    # front (constrained domination, operators.py), so that phase 2 cannot trade the walk away
    # for efficiency and regularity; its objectives stay the paper's two
    min_distance: float = field(default=0.0, metadata=_range(0.0, 1000.0))

    def _check(self) -> None:
        if self.seeds_from_phase1 > self.population:
            raise ConfigError(
                f"phase2.seeds_from_phase1 ({self.seeds_from_phase1}) must not exceed "
                f"phase2.population ({self.population})"
            )


@dataclass(frozen=True)
class EvaluatorConfig:
    """Where a generation is simulated."""

    kind: Literal["local", "ray"] = "local"
    workers: int = field(default=0, metadata=_range(0, 4096))  # 0: all cores
    ray_address: str = ""  # "" starts Ray locally; "auto" or host:port joins a cluster
    chunk_size: int = field(default=50, metadata=_range(1, 1000000))
    max_retries: int = field(default=3, metadata=_range(0, 100))


@dataclass(frozen=True)
class RobustnessConfig:
    """Evaluation under perturbation (evolution/scenarios.py, docs/robustness.md). Off by default: the
    paper evaluates each chromosome on one nominal episode."""

    # perturbed episodes per chromosome, drawn once from the run's seed; the nominal episode
    # runs as well and counts with them. 0: off. A generation costs (episodes + 1) times as much
    episodes: int = field(default=0, metadata=_range(0, 64))
    # how the objectives of the episodes become a chromosome's: their mean, the worst of each,
    # or "worst-in-phase-2": the mean distance (phase 1's objective) and the worst efficiency
    # and movability (phase 2's)
    combine: Literal["mean", "worst", "worst-in-phase-2"] = "mean"
    # each episode draws every quantity below uniformly (the robustness suite's, docs/robustness.md)
    mass: float = field(default=0.05, metadata=_range(0.0, 0.9))  # link masses x [1 - m, 1 + m]
    upper_body_mass: float = field(default=0.10, metadata=_range(0.0, 0.9))  # model B's, on top
    friction: float = field(default=0.3, metadata=_range(0.0, 0.9))  # floor friction x [1 - f, 1 + f]
    torque_limit: float = field(default=0.1, metadata=_range(0.0, 0.9))  # motors' limit x [1 - t, 1]
    push: float = field(default=0.05, metadata=_range(0.0, 10.0))  # forward impulse in [-p, p] N·s
    push_window: tuple[float, float] = (0.5, 3.0)  # s: when the push comes
    # how strong each episode's push is: drawn in [-p, p], or "alternating": the full p, forward
    # in even episodes and backward in odd ones (at its drawn time), so that K >= 2 sees the
    # strongest push both ways: a uniform draw of a few episodes seldom does; or "separate":
    # none in the `episodes` (a one-factor cycle without the push kinds, drawn episodes with no
    # push), the push in the `push_episodes` alone: what phase 1's push episodes
    # (`phase1_push_episodes`) are evaluated under, beside its floor steps
    pushes: Literal["drawn", "alternating", "separate"] = "drawn"
    noise: float = field(default=0.01, metadata=_range(0.0, 1.0))  # sensor noise sd in [0, n]
    delay: int = field(default=1, metadata=_range(0, 10))  # control periods of delay in 0..d
    # the timestep is divided by a power of two up to this (1: the run's timestep only)
    finest_timestep_divisor: int = field(default=4, metadata=_range(1, 64))
    # a step up in the floor, U(0, h) m high, U(0.1, 0.5) m ahead of the robot's start in the
    # direction its nominal episode went (0: a flat floor)
    floor_step: float = field(default=0.0, metadata=_range(0.0, 0.05))
    # how many rises an episode's floor step has: 1, one step up; n, a staircase of n rises of
    # the episode's height, one in each of n equal parts of the 0.1-0.5 m ahead (the first part's
    # at the drawn place moved into it, the others drawn after the episode's other draws). One
    # step tests a gait at one place, which a fixed episode lets evolution fit; a walker that
    # drags a foot along the floor trips on one of n
    floor_rises: int = field(default=1, metadata=_range(1, 16))
    # what one perturbed episode perturbs: "all" the quantities above at once, or "one": episode
    # i perturbs the i-th of them in turn (timestep, push forward, push backward, masses, ...,
    # floor step; evolution/scenarios.py's factors()) and keeps the rest nominal, as the
    # robustness suite does; K >= their number covers each
    factors: Literal["all", "one"] = "all"
    # the value a one-factor episode gives its quantity: "drawn" from the range above, or
    # "bounds": the range's end, as the suite tests it (masses and friction low in a kind's
    # first episode and high in its second, the torque limit low, the full noise, delay,
    # push and floor step); only what is drawn within an episode stays drawn: the push's
    # time, the step's place, the noise's values
    magnitudes: Literal["drawn", "bounds"] = "drawn"
    # whether phase 1 evaluates under perturbation too; false: phase 1 evaluates the nominal
    # episode only, as the paper (the same phase 1 as a run without [robustness], bit for
    # bit), and phase 2 under perturbation: phase 1 is most of a run's generations
    phase1: bool = True
    # with phase1 = false, phase 1 evaluates this many floor-step episodes beside the nominal one
    # (0: the nominal only, the paper's phase 1): the floor step (`floor_step`, `floor_rises`)
    # and nothing else perturbed, drawn from the scenario stream as phase 2's are (full height
    # with magnitudes = "bounds"), and its distance combined over them as `combine` says (the
    # mean with "mean" or "worst-in-phase-2", the worst with "worst"). Phase 1 decides the
    # gait a run's walkers have (phase 2 starts from its walkers); a gait that drags its feet
    # is then out before phase 2. Costs phase 1 (1 + n) times its nominal episodes
    phase1_floor_steps: int = field(default=0, metadata=_range(0, 64))
    # phase 1's full-push episodes beside its floor steps: the push alone, forward and backward
    # in turn, as `push_episodes` draws them, from `phase1_push_from` on. Phase 1 decides the gait
    # phase 2 starts from, so a gait that one push stops is better dropped there. Needs
    # `phase1_floor_steps` (without the floor phase 1's walkers drag their feet) and a push
    phase1_push_episodes: int = field(default=0, metadata=_range(0, 64))
    # the phase-1 generation from which its push episodes count (0: from the first): phase 1
    # finds walkers on its staircase first, and the pushes then select among them; pushes from
    # the start can leave it no walker. Needs a `redraw` other than "never", so that the elites
    # carried over the switch are evaluated again
    phase1_push_from: int = field(default=0, metadata=_range(0, 100_000))
    # phase 1's floor-step episodes from `phase1_push_from` on (0: `phase1_floor_steps`): the
    # first the staircase the generation draws anyway, the rest drawn after it. The pushes join
    # the mean over phase 1's episodes and would shrink the staircase's share of it; with two
    # pushes, n = 3 keeps it at half (3 of 1 + 3 + 2 episodes). Needs `phase1_push_from`
    phase1_pushed_floor_steps: int = field(default=0, metadata=_range(0, 64))
    # full-push episodes beside the `episodes` (0: none): the push alone perturbed, forward and
    # backward in turn, each at a time drawn in push_window, of the full push with magnitudes =
    # "bounds" (else a strength drawn up to it), on a stream of their own so that the other
    # episodes stay the draws they were. A push both ways stops walkers most, and one-factor
    # episodes give it 2 of K + 1; n = 6 with K = 9 gives it 8 of 16. Counts wherever the
    # episodes do (with phase1 = false, phase 2 only; the validation's drawn episodes too)
    push_episodes: int = field(default=0, metadata=_range(0, 64))
    # when the perturbed episodes are drawn: "never" again (once for the run: every generation
    # sees the same K), or "generation": each generation draws K of its own, and the members it
    # carries over (phase 1's elites, phase 2's parents) are evaluated again on them beside its
    # children, so that selection compares every member on the same episodes. K fixed episodes
    # can be fitted (a gait that passes its one floor step's place and fails 2 cm beside it);
    # new ones each generation cannot. Costs the carried members' evaluations again (phase 2:
    # twice its episodes). "phase1": phase 1's episodes drawn anew each generation (its two
    # elites evaluated again, next to nothing) and phase 2's fixed: phase 1 then cannot fit its
    # floor steps' places (`phase1_floor_steps`), and phase 2 keeps the fixed episodes
    redraw: Literal["never", "generation", "phase1"] = "never"
    # which draw of the scenario stream an evaluation uses: 0, the run's own; others, another
    # draw of the same distribution. With redraw = "generation" the GA sets it for each
    # generation (evolution/plan.py), so it is refused there
    draw: int = field(default=0, metadata=_range(0, 2**31 - 1))
    # what a fall costs phase 2's objectives in an episode: "kept", the paper's (a robot that fell
    # or left the floor keeps the objectives of what it did until then), or "scaled": its
    # efficiency and movability in that episode times the fraction of the episode it stayed up
    # (a departure from eq. 5-6, docs/paper.md). Kept, a robot that steps regularly and falls
    # at 4 s loses little to one that walks on, and one that falls early spends less torque, so
    # its f_efficiency rises: the worst case over pushed episodes then rewards falling
    falls: Literal["kept", "scaled"] = "kept"

    def _check(self) -> None:
        d = self.finest_timestep_divisor
        if d & (d - 1):
            raise ConfigError(f"robustness.finest_timestep_divisor = {d} must be a power of two")
        if self.factors == "one" and not self.perturbed_kinds("B"):  # any model: its upper body counts
            raise ConfigError(NOTHING_TO_PERTURB)
        if self.draw and self.redraw != "never":
            raise ConfigError(
                f'robustness.draw = {self.draw} with robustness.redraw = "{self.redraw}": each '
                "generation takes its own draw, so a draw of the run's is not used (leave it 0)"
            )
        if self.pushes == "separate" and not self.push_episodes:
            raise ConfigError(
                'robustness.pushes = "separate" pushes in the push episodes alone: set '
                "robustness.push_episodes above 0 (it is 0), or robustness.push = 0 for no push"
            )
        if self.push_episodes and (self.episodes == 0 or self.push <= 0):
            raise ConfigError(
                f"robustness.push_episodes = {self.push_episodes} adds push episodes to robust "
                f"evaluation: it needs robustness.episodes above 0 (it is {self.episodes}) and "
                f"robustness.push above 0 (it is {self.push})"
            )
        if self.falls == "scaled" and self.episodes == 0:
            raise ConfigError(
                'robustness.falls = "scaled" acts on robust evaluation only: set robustness.episodes '
                "above 0 (the paper's nominal evaluation keeps a fallen robot's objectives)"
            )
        if self.push_window[0] < 0:  # low < high is every pair's check (_coerce)
            raise ConfigError(
                f"robustness.push_window = {list(self.push_window)} starts before the episode: its "
                "start must be >= 0 s"
            )
        self._check_phase1_floor_steps()
        if self.magnitudes == "bounds" and self.factors != "one":
            raise ConfigError(
                'robustness.magnitudes = "bounds" needs robustness.factors = "one": every quantity at '
                "the end of its range at once is not an episode the suite asks a robot to walk"
            )

    def _check_phase1_floor_steps(self) -> None:
        n = self.phase1_floor_steps
        if n and (self.phase1 or self.episodes == 0):
            raise ConfigError(
                f"robustness.phase1_floor_steps = {n} is phase 1's episodes where phase 2 has its own: "
                "set robustness.phase1 = false and robustness.episodes above 0 (with phase1 = true "
                "phase 1 evaluates every episode already)"
            )
        if n and self.floor_step <= 0:
            raise ConfigError(
                f"robustness.phase1_floor_steps = {n} needs a floor step: robustness.floor_step is 0"
            )
        if self.redraw == "phase1" and not (self.episodes and (self.phase1 or n)):
            raise ConfigError(
                'robustness.redraw = "phase1" draws phase 1\'s perturbed episodes anew each generation: '
                "phase 1 has none (set robustness.episodes above 0 with robustness.phase1 = true, or "
                "robustness.phase1_floor_steps above 0)"
            )
        pushes = self.phase1_push_episodes
        if pushes and not (n and self.push > 0):
            raise ConfigError(
                f"robustness.phase1_push_episodes = {pushes} adds push episodes to phase 1's floor "
                f"steps: set robustness.phase1_floor_steps above 0 (it is {n}) and robustness.push "
                f"above 0 (it is {self.push})"
            )
        start = self.phase1_push_from
        if start and not (pushes and self.redraw != "never"):
            raise ConfigError(
                f"robustness.phase1_push_from = {start} is where phase 1's push episodes begin: set "
                f"robustness.phase1_push_episodes above 0 (it is {pushes}) and robustness.redraw to "
                '"phase1" or "generation" (the elites carried over the switch are then evaluated again)'
            )
        if self.phase1_pushed_floor_steps and not start:
            raise ConfigError(
                f"robustness.phase1_pushed_floor_steps = {self.phase1_pushed_floor_steps} is phase 1's "
                "floor-step episodes from robustness.phase1_push_from on: set robustness.phase1_push_from "
                "above 0 (without it the pushes come with the floor steps, and "
                "robustness.phase1_floor_steps is the count for every generation)"
            )
        if self.floor_rises > 1 and self.floor_step <= 0:
            raise ConfigError(
                f"robustness.floor_rises = {self.floor_rises} is the floor step's rises: "
                "robustness.floor_step is 0"
            )

    @property
    def perturbed_episodes(self) -> int:
        """How many perturbed episodes a chromosome runs beside its nominal one: `episodes` and
        the `push_episodes` after them (none where robust evaluation is off)."""
        return self.episodes + self.push_episodes if self.episodes > 0 else 0

    @property
    def redrawn(self) -> bool:
        """Whether each generation draws its own perturbed episodes: redraw = "generation" and
        there are episodes to draw (phase 1 of `phase1 = false` has none)."""
        return self.redraw == "generation" and self.episodes > 0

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


@dataclass(frozen=True)
class ChoiceConfig:
    """How phase 2's preferred robot is chosen at the end of the run (evolution/validation.py,
    docs/robustness.md). The robustness suite (bipedevo robustness) is never seen by the choice."""

    # "movability", the paper's (the final front's best f_movability), or "validated": the member
    # that walks (the whole episode, >= 4 steps, >= 10 cm) in the most of its nominal episode, the
    # run's own perturbed episodes and `episodes` fresh ones drawn after them
    rule: Literal["movability", "validated"] = "movability"
    episodes: int = field(default=24, metadata=_range(1, 64))
    # what a validation episode counts: "walked", or "kept": walked and at least half the robot's
    # nominal distance kept (the suite's threshold on each perturbation), or "weakest": kept,
    # counted per kind of perturbation, the member whose smallest share is the greatest preferred
    # (the robustness target is a minimum over perturbations, which a count over all trades away)
    criterion: Literal["walked", "kept", "weakest"] = "walked"
    # whom the choice takes from: "front", the final front (the paper's Pareto set), or
    # "population": the front, then the final population's other distinct chromosomes (the
    # front trades eq. 5 against eq. 6 on the episodes evolution saw)
    pool: Literal["front", "population"] = "front"
    # a grid the choice counts beside the drawn episodes: a full push forward and backward at
    # `pushes` times evenly over the push window, of `push` N·s (0: robustness.push), and the full
    # floor step at `steps` places (even: an odd count puts one at the suite's 0.3 m). A drawn
    # episode sees a push at one phase of a gait; the grid at every phase, held out from the
    # suite's 1 s, 2 s and 0.3 m
    pushes: int = field(default=0, metadata=_range(0, 64))
    push: float = field(default=0.0, metadata=_range(0.0, 10.0))
    steps: int = field(default=0, metadata=_range(0, 64))


NOTHING_TO_PERTURB = 'robustness.factors = "one" needs at least one quantity with a range above 0 to perturb'


@dataclass(frozen=True)
class Config:
    # the config schema's version: a file without it is version 1 (versions.py)
    version: int = field(default=VERSION, metadata=_range(1, VERSION))
    seed: int = field(default=0, metadata=_range(0, 2**63 - 1))
    body: BodyConfig = BodyConfig()
    sim: SimConfig = SimConfig()
    controller: ControllerConfig = ControllerConfig()
    genome: GenomeConfig = GenomeConfig()
    phase1: Phase1Config = Phase1Config()
    phase2: Phase2Config = Phase2Config()
    robustness: RobustnessConfig = RobustnessConfig()
    choice: ChoiceConfig = ChoiceConfig()
    evaluator: EvaluatorConfig = EvaluatorConfig()

    @property
    def grid_push(self) -> float:
        """The choice's grid push, N·s: choice.push, or where it is 0 robustness.push."""
        return self.choice.push or self.robustness.push

    def _check(self) -> None:
        self._check_grid()
        generations = self.phase1.generations
        start = self.robustness.phase1_push_from
        if start and start >= generations:
            raise ConfigError(
                f"robustness.phase1_push_from = {start} is past phase 1's last generation "
                f"(phase1.generations = {generations}): its push episodes would never count"
            )

    def _check_grid(self) -> None:
        c, rb = self.choice, self.robustness
        for key, n in (("pushes", c.pushes), ("steps", c.steps)):
            if n and c.rule != "validated":
                raise ConfigError(
                    f'choice.{key} = {n} acts on the validated choice only: set choice.rule = "validated" '
                    f'(it is "{c.rule}")'
                )
        if c.push and not c.pushes:
            raise ConfigError(
                f"choice.push = {c.push} is the grid's push: set choice.pushes above 0 (it is 0)"
            )
        if c.pushes and self.grid_push <= 0:
            raise ConfigError(
                f"choice.pushes = {c.pushes} needs a push to lay over the window: robustness.push and "
                "choice.push are 0"
            )
        if c.steps and rb.floor_step <= 0:
            raise ConfigError(f"choice.steps = {c.steps} needs a floor step: robustness.floor_step is 0")
        if c.steps % 2:
            raise ConfigError(
                f"choice.steps = {c.steps} must be even: an odd count puts its middle place 0.3 m ahead, "
                "where the robustness suite's floor step is, and the choice would see the test"
            )
