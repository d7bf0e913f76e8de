"""An evolved robot live in MuJoCo's interactive viewer, driven by its own controller.

The episode is stepped exactly as the run stepped it (sim.EpisodeStepper, the
evolved controller, the paper's termination rules); each control period the
viewer is shown the new state and the loop waits for the wall clock, so the
robot moves in real time. Backspace restarts the episode; when the episode
ends the robot stays where it stopped until a restart or until the window is
closed.
"""

from __future__ import annotations

import os
import platform
import threading
import time
from typing import Any

import numpy as np

from bipedevo.interop.robot import EvolvedRobot

RESTART_KEY = 259  # GLFW_KEY_BACKSPACE


class ViewerError(RuntimeError):
    """No interactive viewer can open here (no display)."""


def has_display() -> bool:
    if platform.system() != "Linux":
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def view(robot: EvolvedRobot, speed: float = 1.0) -> dict[str, Any]:
    """Show the robot until the window closes; returns how many episodes were shown."""
    if not has_display():
        raise ViewerError(
            "no display is available for the interactive viewer (DISPLAY is not set); "
            "use `bipedevo render ... --out gait.mp4` for a video instead"
        )
    import mujoco.viewer

    model = robot.model()
    data = mujoco.MjData(model)
    restart = threading.Event()

    def on_key(key: int) -> None:
        if key == RESTART_KEY:
            restart.set()

    try:
        handle = mujoco.viewer.launch_passive(model, data, key_callback=on_key)
    except Exception as exc:  # a display that does not answer, no GL: one line
        raise ViewerError(f"cannot open MuJoCo's viewer: {' '.join(str(exc).split())}") from exc
    episodes = 0
    with handle:
        while handle.is_running():
            episodes += 1
            restart.clear()
            stepper = robot.stepper()
            state = robot.controller_state
            start = time.perf_counter()
            k, moving = 0, True
            while handle.is_running() and not restart.is_set():
                if moving:
                    torque, state = robot.act(stepper.observation(), state)
                    with np.errstate(all="ignore"):
                        moving = stepper.step(torque) and bool(stepper.active[0])
                    k += 1
                with handle.lock():
                    data.qpos[:] = stepper.out.qpos[0]
                    data.qvel[:] = stepper.out.qvel[0]
                    mujoco.mj_forward(model, data)
                handle.sync()
                wait = start + k * robot.sim.control_dt / speed - time.perf_counter()
                time.sleep(max(wait, 0.0) if moving else 0.02)
    return {"episodes": episodes}
