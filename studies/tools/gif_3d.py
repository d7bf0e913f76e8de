"""A GIF of a robot's episode rendered in 3-D by MuJoCo (the README's model-C picture).

Run: MUJOCO_GL=egl python studies/tools/gif_3d.py RUN_DIR OUT.gif [SECONDS]. The run's preferred
robot, its whole episode (or the first SECONDS), 320 x 240 at 20 frames a simulated second,
the camera of `bipedevo render` (ahead and to the left, following the robot).
"""

from __future__ import annotations

import sys

from PIL import Image

from bipedevo.interop.render import frames
from bipedevo.interop.robot import load_robot


def main() -> None:
    robot = load_robot(sys.argv[1])
    seconds = float(sys.argv[3]) if len(sys.argv) > 3 else None
    result = robot.rollout(trace=True)
    assert result.trace is not None
    steps = round(float(result.end_time[0]) / robot.sim.control_dt)
    if seconds is not None:
        steps = min(steps, round(seconds / robot.sim.control_dt))
    trace = result.trace.first(steps)
    images = [Image.fromarray(f) for f in frames(robot, trace, float(result.com_start[0]), 20.0, 320, 240)]
    images[0].save(sys.argv[2], save_all=True, append_images=images[1:], duration=50, loop=0, optimize=True)
    print(sys.argv[2], len(images), "frames")


if __name__ == "__main__":
    main()
