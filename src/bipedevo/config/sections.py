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
from bipedevo.config.versions import MECHANISMS, VERSION

PRESETS = (
    "paper-nn",
    "paper-oscillator",
    "quick",
    "quick-oscillator",
    "quick-oscillator-robust",
    "quick-3d",
    "paper-3d",
)


@dataclass(frozen=True)
class BodyDimensions:
    """The paper's fixed dimensions and the shank's evolved range (Sec. II-A, IV)."""

    leg_length: float = field(default=0.28, metadata=_range(0.0, 2.0, open_lo=True))
    link_density: float = field(default=0.314, metadata=_range(0.0, 100.0, open_lo=True))
    upper_body_length: float = field(default=0.3, metadata=_range(0.0, 2.0, open_lo=True))
    upper_body_mass: float = field(default=1.0, metadata=_range(0.0, 100.0, open_lo=True))
    # the shank's share of the leg is evolved inside [low, high] (fractions of the leg)
    shank: tuple[float, float] = (0.1, 0.9)
    # model C's lateral genes, evolved inside [low, high] m: the distance between the hip joints
    # (ROBOTIS OP3: 0.07 m at a 0.22 m leg) and the foot plate's length (OP3's sole 0.127 m)
    hip_width: tuple[float, float] = (0.06, 0.12)
    foot_length: tuple[float, float] = (0.08, 0.16)
    # model C's mass at each joint, kg: the servo that is the joint (hobby servos weigh 40-60 g;
    # the paper's 0.314 kg/m alone gives a leg lighter than its six servos)
    servo_mass: float = field(default=0.045, metadata=_range(0.0, 10.0, open_lo=True))

    def _check(self) -> None:
        low, high = self.shank
        if not 0.0 < low < high <= 1.0:
            raise ConfigError(
                f"body.dimensions.shank = {list(self.shank)} must be fractions of the leg: "
                "0 < low < high <= 1"
            )
        for name in ("hip_width", "foot_length"):
            low, high = getattr(self, name)
            if not 0.0 < low <= high <= 1.0:
                raise ConfigError(
                    f"body.dimensions.{name} = {list(getattr(self, name))} must be lengths in m: "
                    "0 < low <= high <= 1"
                )


@dataclass(frozen=True)
class ServoConfig:
    """The servo joint of `body.actuator = "servo"` (docs/bodies.md): a position servo whose
    stall torque is body.torque_limit, with a torque-speed line, a rotor and a gear train's play.
    The defaults are a hobby servo of PINO's class (docs/paper.md, "Servo joints")."""

    # where the torque-speed line reaches zero: the speed of the unloaded servo, rad/s
    # (0.17 s per 60 degrees)
    no_load_speed: float = field(default=6.0, metadata=_range(0.0, 1000.0, open_lo=True))
    # the position loop's gain, N·m/rad: the error at which the servo gives its stall torque is
    # torque_limit / kp (0.2 rad at the defaults)
    kp: float = field(default=10.0, metadata=_range(0.0, 10000.0, open_lo=True))
    # the rotor's inertia seen at the joint through the gears, kg·m²
    armature: float = field(default=0.005, metadata=_range(0.0, 10.0))
    # the gear train's dead band, rad (0: none); hobby servos have about a degree
    backlash: float = field(default=0.0, metadata=_range(0.0, 0.5))


@dataclass(frozen=True)
class BodyConfig:
    """The robot's body (paper Sec. II-A for model A, Sec. IV for model B; model C, the 3-D
    biped of docs/bodies.md)."""

    model: Literal["A", "B", "C"] = "A"
    # None: the paper's value for the model, 1.0 N·m (A) or 2.0 N·m (B and C); a servo's stall torque
    torque_limit: float | None = field(default=None, metadata=_range(0.0, 100.0, open_lo=True))
    # "torque": each joint a torque source (the paper's); "servo": a position servo
    # (body.servo), whose target the controller sets
    actuator: Literal["torque", "servo"] = "torque"
    # model C: no hip yaw joints (straight walking does not need them; 10 joints instead of 12)
    lock_hip_yaw: bool = False
    dimensions: BodyDimensions = BodyDimensions()
    servo: ServoConfig = ServoConfig()

    @property
    def max_torque(self) -> float:
        if self.torque_limit is not None:
            return self.torque_limit
        return 1.0 if self.model == "A" else 2.0


@dataclass(frozen=True)
class Physics:
    """The physical constants of the simulation the paper does not state (docs/paper.md)."""

    integrator: Literal["implicitfast", "euler", "rk4", "implicit"] = "implicitfast"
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
    # time constant of every contact with the floor (MuJoCo's solref, damping ratio 1): 2 ms is
    # the stiffest MuJoCo resolves at the 1 ms step, and the same floor at any finer step, where
    # MuJoCo's 20 ms lets a landing foot sink ~2 mm (docs/paper.md, "The floor")
    contact_timeconst: float = field(default=0.002, metadata=_range(0.0, 1.0, open_lo=True))

    def _check(self) -> None:
        if self.foot_radius < self.link_radius:
            raise ConfigError(
                f"sim.physics.foot_radius ({self.foot_radius}) must be at least sim.physics.link_radius "
                f"({self.link_radius}): the foot sphere must reach the floor before the shank"
            )


@dataclass(frozen=True)
class Detection:
    """What the episode's read-outs count as a touch, a flight and a step (docs/paper.md)."""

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
    # both feet must stay off the ground this long before the robot counts as airborne:
    # contacts chatter for a few milliseconds at every impact
    flight_tolerance: float = field(default=0.01, metadata=_range(0.0, 1.0))
    # a foot must have been off the floor this long for its landing to be a touchdown: a
    # shorter lift is a bounce or a tap, not a swing (a 0.28 m leg swings in ~0.3-0.5 s)
    min_swing_time: float = field(default=0.1, metadata=_range(0.0, 10.0))


@dataclass(frozen=True)
class SimConfig:
    """The episode and how it is simulated (docs/paper.md); its constants in `physics` and
    `detection`."""

    timestep: float = field(default=0.001, metadata=_range(1e-5, 0.02))
    control_dt: float = field(default=0.005, metadata=_range(1e-5, 0.1))
    episode_seconds: float = field(default=5.0, metadata=_range(0.0, 600.0, open_lo=True))
    # a step's length for eq. 6: "absolute", |x_landing - x_other| (the paper's reading), or
    # "signed", the landing foot's lead over the other in the direction the robot went, negative
    # when it lands behind: an absolute length lets a split stance that lifts each foot in turn
    # score regular steps of its width without moving (docs/paper.md, "a step")
    step_length: Literal["absolute", "signed"] = "signed"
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
    physics: Physics = Physics()
    detection: Detection = Detection()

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
        ph, margin = self.physics, self.detection.touch_margin
        if ph.joint_limit_timeconst < 2 * self.timestep - 1e-12:
            raise ConfigError(
                f"sim.physics.joint_limit_timeconst ({ph.joint_limit_timeconst}) must be at least "
                f"twice sim.timestep ({self.timestep}): MuJoCo cannot resolve a stiffer constraint"
            )
        if ph.contact_timeconst < 2 * self.timestep - 1e-12:
            raise ConfigError(
                f"sim.physics.contact_timeconst ({ph.contact_timeconst}) must be at least twice "
                f"sim.timestep ({self.timestep}): MuJoCo cannot resolve a stiffer contact"
            )
        if margin > 0 and margin >= ph.foot_radius - ph.link_radius:
            raise ConfigError(
                f"sim.detection.touch_margin ({margin}) must be less than sim.physics.foot_radius - "
                f"sim.physics.link_radius ({ph.foot_radius - ph.link_radius:g}): a foot standing on "
                "the floor would count as a shank touching it"
            )


@dataclass(frozen=True)
class NetworkRanges:
    """The spans of the network's evolved weights (docs/paper.md, "weight range")."""

    weight: float = field(default=4.0, metadata=_range(0.0, 1000.0, open_lo=True))  # input -> hidden, +-
    # hidden -> output weights span +-output: a smaller span makes gentle torques, which a
    # robot of 0.18 kg with 1 N·m joints needs, as likely as saturated ones
    output: float = field(default=1.0, metadata=_range(0.0, 1000.0, open_lo=True))


@dataclass(frozen=True)
class NetworkConfig:
    """The mirrored layered network (paper Sec. II-B)."""

    hidden: int = field(default=10, metadata=_range(1, 256))
    weight_bits: int = field(default=10, metadata=_range(1, 32))
    ranges: NetworkRanges = NetworkRanges()


Pair = tuple[float, float]


@dataclass(frozen=True)
class OscillatorRanges:
    """The spans of the oscillator's evolved constants (docs/controllers.md)."""

    tau: Pair = (0.02, 0.3)
    tau_adapt: Pair = (0.1, 1.5)
    beta: Pair = (0.5, 5.0)
    tonic: Pair = (0.0, 5.0)
    inhibition: Pair = (0.5, 4.0)
    coupling: Pair = (-2.0, 2.0)
    feedback: Pair = (-3.0, 3.0)
    gain: Pair = (0.0, 2.0)  # torque drive: torque per unit of output
    initial_u: Pair = (0.0, 1.0)
    # servo drive: target = bias + amplitude * (y_flexor - y_extensor), per joint type
    amplitude: Pair = (0.0, 1.5)
    hip_bias: Pair = (-0.5, 0.5)
    knee_bias: Pair = (0.0, 1.0)
    servo_kp: Pair = (0.5, 8.0)
    hip_kd: Pair = (0.0, 0.3)
    # a knee servo damping above ~0.05 N·m·s/rad is unstable under the 5 ms hold on a 40 g shank
    knee_kd: Pair = (0.0, 0.04)
    posture_kp: Pair = (0.0, 20.0)
    posture_kd: Pair = (0.0, 1.0)
    posture_pitch: Pair = (-0.2, 0.3)
    placement_d: Pair = (-3.0, 3.0)
    placement_v: Pair = (-1.5, 1.5)


PHASE_RESET_SWING = 0.1  # s in the air before a landing resets the phase (servo-v1)


@dataclass(frozen=True)
class OscillatorConfig:
    """The Matsuoka–Taga oscillator (paper Sec. IV): its variant, its gene sizes, its ranges."""

    # the oscillator's variant (docs/controllers.md; its mechanisms: versions.MECHANISMS):
    # "paper", the paper's eq. 7-9 as torques; "servo-v1", the five mechanisms with which model B
    # walks (studies/LOG.md, "What made model B walk")
    variant: Literal["paper", "servo-v1"] = "paper"
    param_bits: int = field(default=7, metadata=_range(1, 32))
    state_bits: int = field(default=5, metadata=_range(1, 32))
    # phase reset: a foot has landed when its force exceeds this many body weights. 0 reads
    # any force as a touchdown, so sensor noise on an unloaded foot resets the neurons at
    # random; a touch sensor's threshold above its noise does not (studies/LOG.md, "The
    # oscillator under the same evaluation")
    touch_threshold: float = field(default=0.0, metadata=_range(0.0, 1.0))
    ranges: OscillatorRanges = OscillatorRanges()

    # what the variant is, mechanism by mechanism (the controller reads these), from the one
    # table that also maps a version-3 config's five keys onto a variant
    @property
    def drive(self) -> Literal["torque", "servo"]:
        """What the output y_flexor - y_extensor drives: torques (the paper's eq. 7-9) or a
        PD servo's target angle per joint, as PINO's hobby servos take."""
        drive: Literal["torque", "servo"] = MECHANISMS[self.variant]["drive"]
        return drive

    @property
    def thigh_angle(self) -> Literal["relative", "absolute"]:
        """The hip angle fed back and servoed: relative to the trunk, or the thigh's absolute
        angle from the vertical (Taga, Yamaguchi & Shimizu 1991)."""
        angle: Literal["relative", "absolute"] = MECHANISMS[self.variant]["thigh_angle"]
        return angle

    @property
    def posture(self) -> bool:
        """The stance hip holds the trunk upright from its pitch and pitch rate (Taga 1995)."""
        return bool(MECHANISMS[self.variant]["posture"])

    @property
    def phase_reset(self) -> bool:
        """At each touchdown the neurons are set back to their evolved initial state, mirrored
        when the right foot lands (Aoi & Tsuchiya's phase resetting)."""
        return bool(MECHANISMS[self.variant]["phase_reset"])

    @property
    def placement(self) -> bool:
        """The hip targets move with the hip's distance ahead of the stance foot and its
        forward speed (SIMBICON's foot placement)."""
        return bool(MECHANISMS[self.variant]["placement"])

    @property
    def phase_reset_swing(self) -> float:
        return PHASE_RESET_SWING

    def _check(self) -> None:
        if self.touch_threshold > 0.0 and not self.phase_reset:
            raise ConfigError(
                f"controller.oscillator.touch_threshold = {self.touch_threshold:g} is the phase reset's "
                'touchdown test: it needs controller.oscillator.variant = "servo-v1"'
            )


@dataclass(frozen=True)
class ControllerConfig:
    # model C's (servo joints): "pattern", the phase pattern generator (controllers/pattern.py);
    # "oscillator-3d", the Matsuoka-Taga oscillator extended to 3-D (controllers/oscillator3d.py)
    kind: Literal["network", "oscillator", "pattern", "oscillator-3d"] = "network"
    network: NetworkConfig = NetworkConfig()
    oscillator: OscillatorConfig = OscillatorConfig()


@dataclass(frozen=True)
class StateRanges:
    """The spans of the evolved initial state: the root link's pitch (+-, rad), the joint and
    pitch rates (+-, rad/s), the forward speed (m/s)."""

    pitch: float = field(default=0.4, metadata=_range(0.0, math.pi))
    joint_rate: float = field(default=2.0, metadata=_range(0.0, 100.0))
    pitch_rate: float = field(default=2.0, metadata=_range(0.0, 100.0))
    forward_speed: tuple[float, float] = (-0.5, 0.5)


@dataclass(frozen=True)
class GenomeConfig:
    """How the initial state and the body are encoded (paper Sec. II-C)."""

    encoding: Literal["gray", "binary"] = "gray"
    state_bits: int = field(default=6, metadata=_range(1, 32))
    shank_bits: int = field(default=8, metadata=_range(1, 32))
    ranges: StateRanges = StateRanges()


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
class PerturbationRanges:
    """How far a perturbed episode moves each quantity (the robustness suite's ranges by default,
    docs/robustness.md): each is drawn within its range, or set at its end, as the plan says."""

    mass: float = field(default=0.05, metadata=_range(0.0, 0.9))  # link masses x [1 - m, 1 + m]
    upper_body_mass: float = field(default=0.10, metadata=_range(0.0, 0.9))  # model B's, on top
    friction: float = field(default=0.3, metadata=_range(0.0, 0.9))  # floor friction x [1 - f, 1 + f]
    torque_limit: float = field(default=0.1, metadata=_range(0.0, 0.9))  # motors' limit x [1 - t, 1]
    push: float = field(default=0.05, metadata=_range(0.0, 10.0))  # forward impulse in [-p, p] N·s
    noise: float = field(default=0.01, metadata=_range(0.0, 1.0))  # sensor noise sd in [0, n]
    delay: int = field(default=1, metadata=_range(0, 10))  # control periods of delay in 0..d
    # the timestep is divided by a power of two up to this (1: the run's timestep only)
    finest_timestep_divisor: int = field(default=4, metadata=_range(1, 64))
    # a step up in the floor, U(0, h) m high, 0.1-0.5 m ahead of the robot's start in the
    # direction its nominal episode went (0: a flat floor)
    floor_step: float = field(default=0.0, metadata=_range(0.0, 0.05))

    def _check(self) -> None:
        d = self.finest_timestep_divisor
        if d & (d - 1):
            raise ConfigError(f"robustness.ranges.finest_timestep_divisor = {d} must be a power of two")


@dataclass(frozen=True)
class RobustnessConfig:
    """Evaluation under perturbation (evaluation/plan.py, evaluation/scenarios.py,
    docs/robustness.md). Off by default: the paper evaluates each chromosome on one nominal
    episode. Which episodes each phase and generation sees is the plan's, a named schedule in
    code: a config picks one by name and sets its size and ranges."""

    # evaluation/plan.py's registry: "nominal", the paper's one episode; "drawn-v1", `episodes`
    # drawn episodes of every quantity at once in both phases; "curriculum-v1", the schedule
    # that met the robustness target (docs/robustness.md); "timestep-v1", the nominal episode
    # and one at half the timestep, the worst of the two (walkers that do not depend on the
    # integrator: studies/LOG.md, "Selecting on two timesteps")
    plan: Literal["nominal", "drawn-v1", "curriculum-v1", "timestep-v1"] = "nominal"
    # perturbed episodes per chromosome beside its nominal one: "drawn-v1"'s drawn episodes,
    # "curriculum-v1"'s one-factor episodes of phase 2. A generation costs (episodes + 1) times
    # as much
    episodes: int = field(default=9, metadata=_range(1, 64))
    ranges: PerturbationRanges = PerturbationRanges()

    def _check(self) -> None:
        r = self.ranges
        missing = {k: getattr(r, k) for k in ("floor_step", "push") if getattr(r, k) <= 0}
        if self.plan == "curriculum-v1" and missing:
            raise ConfigError(
                'robustness.plan = "curriculum-v1" evolves on staircases and pushes: it needs '
                + " and ".join(f"robustness.ranges.{k} above 0 (it is {v})" for k, v in missing.items())
            )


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
    # `pushes` times evenly over the push window, of `push` N·s (0: robustness.ranges.push), and the full
    # floor step at `steps` places (even: an odd count puts one at the suite's 0.3 m). A drawn
    # episode sees a push at one phase of a gait; the grid at every phase, held out from the
    # suite's 1 s, 2 s and 0.3 m
    pushes: int = field(default=0, metadata=_range(0, 64))
    push: float = field(default=0.0, metadata=_range(0.0, 10.0))
    steps: int = field(default=0, metadata=_range(0, 64))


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
        """The choice's grid push, N·s: choice.push, or where it is 0 robustness.ranges.push."""
        return self.choice.push or self.robustness.ranges.push

    def _check(self) -> None:
        self._check_grid()

    def _check_grid(self) -> None:
        c, rb = self.choice, self.robustness.ranges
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
                f"choice.pushes = {c.pushes} needs a push to lay over the window: robustness.ranges.push "
                "and choice.push are 0"
            )
        if c.steps and rb.floor_step <= 0:
            raise ConfigError(
                f"choice.steps = {c.steps} needs a floor step: robustness.ranges.floor_step is 0"
            )
        if c.steps % 2:
            raise ConfigError(
                f"choice.steps = {c.steps} must be even: an odd count puts its middle place 0.3 m ahead, "
                "where the robustness suite's floor step is, and the choice would see the test"
            )
