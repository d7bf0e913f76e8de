"""A Gymnasium environment of an evolved robot: its body, its start, the paper's episode rules.

`import bipedevo.gym` registers `bipedevo/Biped-v0`, so that
`gymnasium.make("bipedevo/Biped-v0", robot=EXPORT_DIR)` works (or, without the
import, `gymnasium.make("bipedevo.gym:bipedevo/Biped-v0", robot=...)`); or
`bipedevo.gym.BipedEnv(robot=...)` with a run directory, an export folder or an
EvolvedRobot. Gymnasium is the optional extra `bipedevo[gym]`.

- Observation (float64, bounded Box; `observation_names`): the joint angles,
  the joint rates, each foot's floor force in body weights, the trunk's pitch
  and pitch rate, the centre of mass's forward velocity (its change over the
  last control period / the period; 0 at reset); model C adds the trunk's roll,
  its rate and the centre of mass's sideways velocity.
- Action: one value per joint in [-1, 1], times the robot's torque limit; for
  servo joints (body.actuator = "servo") each joint's target angle, rad, within
  its range.
- One step is one control period of the run (5 ms by default), simulated
  exactly as the run simulated it (sim.EpisodeStepper): stepping this
  environment with the evolved controller as the policy (`info["controller_observation"]`
  is what that controller reads) reproduces `bipedevo replay`'s distance and
  steps bit for bit (tests/interop/test_gym_env.py).
- Reward, with its named terms in `info` as Gymnasium's MuJoCo environments do:
  `forward` = forward_weight * (centre-of-mass velocity), `torque` =
  -torque_weight * sum |tau| (eq. 5's integrand), `alive` = alive_bonus.
- Terminated by the paper's rules (a part other than a foot touches the
  floor, both feet in the air: `termination="paper"`), by falls alone
  (`"falls"`: a robot may hop), or never (`"none"`, for learning from scratch);
  truncated at the episode length of the run (`max_episode_steps` 1000, the
  presets' 5 s of 5 ms periods).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from bipedevo.config import Config
from bipedevo.interop.robot import EvolvedRobot, body_robot, load_robot
from bipedevo.simulation.morphology import joint_ranges
from bipedevo.simulation.numpy_loop import EpisodeStepper
from bipedevo.simulation.readout import MAX_SPEED, observation_names
from bipedevo.simulation.results import InitialState
from bipedevo.simulation.status import Status

ENV_ID = "bipedevo/Biped-v0"


def register_envs() -> None:
    """Make ENV_ID known to gymnasium.make (bipedevo.gym calls it on import)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="bipedevo.interop.gym_env:BipedEnv", max_episode_steps=1000)


TERMINATIONS = ("paper", "falls", "none")


class EvolvedPolicy:
    """The evolved controller as a policy that carries its own state: `policy(observation,
    info)` gives the action the controller takes on `info["controller_observation"]` (what it
    reads), in the action space's units; `reset()` at every episode's start (the environment's
    reset does it for the policy it made)."""

    def __init__(self, robot: EvolvedRobot):
        self.robot = robot
        self.torque_limit = float(robot.morph.torque_limit)
        self.servo = robot.morph.servo is not None
        self.reset()

    def reset(self) -> None:
        self.state = self.robot.controller_state.copy()

    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        torque, self.state = self.robot.act(np.asarray(info["controller_observation"])[None, :], self.state)
        if self.servo:  # a servo's command is its target angle, the action itself
            return np.asarray(torque[0])
        # exact: the torque limits (1, 2 N·m) are powers of two, so the env's scaling undoes it
        return np.asarray(torque[0] / self.torque_limit)


class BipedEnv(gym.Env[np.ndarray, np.ndarray]):
    """An evolved robot (a run directory, an export folder or an EvolvedRobot) as a Gymnasium
    environment: observation a bounded float64 Box of `observation_names` (joint angles and
    rates, foot forces in body weights, trunk pitch and pitch rate, forward velocity), action one
    value per joint in [-1, 1] times the torque limit, one step one control period of the run,
    reward `forward` + `torque` + `alive` (each in `info`), termination as `termination` says."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}  # noqa: RUF012 (Gymnasium's convention)

    def __init__(
        self,
        robot: str | Path | EvolvedRobot,
        individual: str | None = None,
        render_mode: str | None = None,
        forward_weight: float = 1.0,
        torque_weight: float = 0.1,
        alive_bonus: float = 1.0,
        reset_noise_scale: float = 0.0,
        width: int = 480,
        height: int = 360,
        termination: str = "paper",
    ):
        if termination not in TERMINATIONS:
            raise ValueError(
                f"termination {termination!r} is not one of {', '.join(map(repr, TERMINATIONS))}"
            )
        self.termination = termination
        self.robot = robot if isinstance(robot, EvolvedRobot) else load_robot(robot, individual)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.weights = (forward_weight, torque_weight, alive_bonus)
        self.reset_noise_scale = reset_noise_scale
        self.size = (width, height)
        self.dt = self.robot.sim.control_dt
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.dt)}
        joints = self.robot.morph.actuated_joints
        nj = len(joints)
        self.spatial = self.robot.morph.spatial
        self.observation_names = [
            *(f"theta_{j}" for j in joints),
            *(f"rate_{j}" for j in joints),
            "left_foot_force",
            "right_foot_force",
            "trunk_pitch",
            "trunk_pitch_rate",
            "com_forward_velocity",
            *(("trunk_roll", "trunk_roll_rate", "com_lateral_velocity") if self.spatial else ()),
        ]
        # where each column comes from in the controller's observation (readout.observation_names)
        names = observation_names(joints, self.spatial)
        sources = [*(f"theta_{j}" for j in joints), *(f"rate_{j}" for j in joints)]
        sources += ["ext1_left_foot", "ext2_right_foot", "root_pitch", "root_pitch_rate"]
        self._columns = np.array([names.index(c) for c in sources], np.int64)
        self._spatial_columns = np.array(
            [names.index(c) for c in ("root_roll", "root_roll_rate")] if self.spatial else [], np.int64
        )
        speed = MAX_SPEED
        low = np.concatenate([np.full(nj, -np.pi), np.full(nj, -speed), [0.0, 0.0, -np.pi, -speed, -speed]])
        high = np.concatenate([np.full(nj, np.pi), np.full(nj, speed), [1e3, 1e3, np.pi, speed, speed]])
        if self.spatial:
            low = np.concatenate([low, [-np.pi, -speed, -speed]])
            high = np.concatenate([high, [np.pi, speed, speed]])
        self.box = spaces.Box(low, high, dtype=np.float64)
        self.observation_space = self.box
        self.servo = self.robot.morph.servo is not None
        if self.servo:
            ranges = joint_ranges(self.robot.morph)
            self.action_space = spaces.Box(
                np.array([ranges[j][0] for j in joints]),
                np.array([ranges[j][1] for j in joints]),
                dtype=np.float64,
            )
        else:
            self.action_space = spaces.Box(-1.0, 1.0, (nj,), dtype=np.float64)
        self.torque_limit = float(self.robot.morph.torque_limit)
        self._stepper: EpisodeStepper | None = None
        self._renderer: Any = None
        self._policies: list[EvolvedPolicy] = []

    def evolved_policy(self) -> EvolvedPolicy:
        """The robot's evolved controller as a policy for this environment: stepped with it from
        a reset, the episode is the robot's own."""
        policy = EvolvedPolicy(self.robot)
        self._policies.append(policy)
        return policy

    @classmethod
    def from_body(cls, config: Config, **kwargs: Any) -> BipedEnv:
        """An environment of config's body with no evolved robot (interop.robot.body_robot: every
        gene at the middle of its range), for learning a controller from scratch; pass
        `termination="none"` or `"falls"` so that early episodes last."""
        return cls(robot=body_robot(config), **kwargs)

    # -- the Gymnasium API --------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        for policy in self._policies:
            policy.reset()
        initial = self.robot.initial
        if self.reset_noise_scale > 0:
            noise = self.np_random.uniform(-1, 1, initial.joint_angles.shape) * self.reset_noise_scale
            initial = InitialState(
                initial.root_pitch,
                initial.joint_angles + noise,
                initial.forward_speed,
                initial.pitch_rate,
                initial.joint_rates,
            )
        paper = self.termination == "paper"
        self._stepper = EpisodeStepper([self.robot.model()], initial, self.robot.sim, 1, False, paper)
        self._com = float(self._stepper.out.com_x()[0])
        self._com_y = float(self._stepper.out.com_y()[0])
        self._velocity = self._lateral_velocity = 0.0
        return self._observation(), self._info()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        stepper = self._stepper
        if stepper is None:
            raise RuntimeError("call reset() before step()")
        action = np.asarray(action, float).reshape(1, -1)
        # a servo's target angles are clipped to each joint's range by the episode's step
        command = action if self.servo else np.clip(action, -1.0, 1.0) * self.torque_limit
        with np.errstate(all="ignore"):
            stepped = stepper.step(command)
        applied = np.abs(stepper.out.applied_torque()[0]).sum() if stepped else 0.0
        com = float(stepper.out.com_x()[0])
        self._velocity = (com - self._com) / self.dt if stepped else 0.0
        self._com = com
        com_y = float(stepper.out.com_y()[0])
        self._lateral_velocity = (com_y - self._com_y) / self.dt if stepped else 0.0
        self._com_y = com_y
        forward_weight, torque_weight, alive_bonus = self.weights
        terms = {
            "forward": forward_weight * self._velocity,
            "torque": -torque_weight * float(applied),
            "alive": alive_bonus if stepped else 0.0,
        }
        status = Status(int(stepper.episode.status[0]))
        terminated = not bool(stepper.active[0]) and status != Status.TIME_LIMIT
        if self.termination == "falls" and stepped and bool(stepper.out.non_foot_contact()[0]):
            terminated = True  # a part other than a foot on the floor; both feet in the air is no end
        truncated = not terminated and stepper.k >= self.robot.sim.control_steps
        info = self._info()
        info.update({f"reward_{k}": v for k, v in terms.items()})
        if terminated or truncated:
            result = stepper.result()
            info["episode_result"] = {
                "status": Status(int(result.status[0])).label,
                "distance": float(result.distance[0]),
                "n_steps": len(result.step_lengths[0]),
                "sim_time": float(result.end_time[0]),
            }
        return self._observation(), float(sum(terms.values())), terminated, truncated, info

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array" or self._stepper is None:
            return None
        import mujoco

        if self._renderer is None:
            from bipedevo.interop.render import scene_model, side_camera

            self._scene = scene_model(self.robot, -5.0, 5.0)
            self._data = mujoco.MjData(self._scene)
            self._renderer = mujoco.Renderer(self._scene, height=self.size[1], width=self.size[0])
            self._camera = side_camera(self.spatial)
        self._data.qpos[:] = self._stepper.out.qpos[0]
        mujoco.mj_forward(self._scene, self._data)
        self._camera.lookat[:] = [self._com, self._com_y if self.spatial else 0.0, 0.25]
        self._renderer.update_scene(self._data, self._camera)
        return np.asarray(self._renderer.render())

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # -- helpers ------------------------------------------------------------------------------
    def _observation(self) -> np.ndarray:
        assert self._stepper is not None
        full = self._stepper.observation()[0]
        obs = np.concatenate([full[self._columns], [self._velocity]])
        if self.spatial:
            obs = np.concatenate([obs, full[self._spatial_columns], [self._lateral_velocity]])
        return np.clip(obs, self.box.low, self.box.high)

    def _info(self) -> dict[str, Any]:
        assert self._stepper is not None
        return {
            "x_position": self._com,
            "controller_observation": self._stepper.observation()[0].copy(),
        }
