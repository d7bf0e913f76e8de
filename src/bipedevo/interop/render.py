"""An MP4 of an evolved robot's episode, drawn by MuJoCo's own renderer.

The episode is simulated once (exactly as the run did), then each frame sets
the recorded pose on a copy of the model that carries a distance scale on the
floor (marks every 0.1 m, longer ones every 0.5 m with their distance written:
visual geoms that touch nothing) and is drawn by a camera that tracks the robot
from the side, the robot about half the frame's height. Time
and distance are written on each frame; frames go to an H.264 MP4 through
imageio-ffmpeg. Offscreen rendering needs a GL: on a machine without a display,
MUJOCO_GL=egl, which importing bipedevo chooses when no display is there and
the user chose nothing (bipedevo/__init__.py).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np

from bipedevo.interop.robot import EvolvedRobot
from bipedevo.simulation.results import Trace


class RenderError(RuntimeError):
    """No video can be made here: no GL, no encoder, or an unwritable path."""


def scene_model(robot: EvolvedRobot, lo: float, hi: float) -> mujoco.MjModel:
    """The robot's model with a distance scale along the floor from lo to hi (m) and a light that
    follows nothing (directional: the robot is as lit at 5 m as at the start), for drawing only."""
    spec = mujoco.MjSpec.from_string(robot.xml)
    world = spec.worldbody
    for light in spec.lights:
        light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    for k in range(math.floor(lo * 10) - 5, math.ceil(hi * 10) + 6):
        major = k % 5 == 0
        world.add_geom(
            name=f"scale_{k}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[0.1 * k, 0.0, 0.002],
            size=[0.006 if major else 0.003, 0.08 if major else 0.04, 0.002],
            rgba=[0.05, 0.05, 0.05, 1.0] if major else [0.25, 0.25, 0.25, 1.0],
            contype=0,
            conaffinity=0,
        )
        if major:  # its distance written beside it, in front of the robot's plane
            world.add_site(
                name=f"{0.1 * k:+.1f} m", pos=[0.1 * k, -0.28, 0.01], size=[0.001, 0, 0], rgba=[0, 0, 0, 0]
            )
    return spec.compile()


def robot_height(robot: EvolvedRobot) -> float:
    """The standing robot's height, m: what the camera frames."""
    body = robot.morph
    return body.leg_length + (body.upper_body_length if body.model != "A" else 0.0)


def side_camera(spatial: bool = False, height: float = 0.58) -> mujoco.MjvCamera:
    """A camera beside the walking plane, a little above it, at a distance that makes a robot of
    that height about half the frame's; set its lookat to follow the robot. A 3-D body's is
    ahead and to the left of it, so that its sway and its steps both show."""
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.distance, camera.azimuth, camera.elevation = 1.6 * height + 0.2, 90.0, -12.0
    if spatial:
        camera.distance, camera.azimuth, camera.elevation = 1.8 * height + 0.2, 135.0, -15.0
    return camera


def _label_scale(frame: np.ndarray, camera: mujoco.MjvGLCamera, near_x: float) -> np.ndarray:
    """The frame with each half metre of the floor's scale written below its mark: the marks'
    places projected through the camera the frame was drawn with."""
    from PIL import Image, ImageDraw

    height, width = frame.shape[:2]
    position, forward, up = (np.array(v, float) for v in (camera.pos, camera.forward, camera.up))
    right = np.cross(forward, up)
    top = camera.frustum_top
    half_width = camera.frustum_width or top * width / height  # 0: from the aspect ratio
    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    for k in range(math.floor(near_x * 2) - 4, math.ceil(near_x * 2) + 5):
        v = np.array([0.5 * k, -0.09, 0.0]) - position  # just in front of the mark's end
        depth = float(v @ forward)
        if depth <= camera.frustum_near:
            continue
        sx = float(v @ right) * camera.frustum_near / depth - camera.frustum_center
        sy = float(v @ up) * camera.frustum_near / depth
        px, py = (
            (sx + half_width) / (2 * half_width) * width,
            (top - sy) / (top - camera.frustum_bottom) * height,
        )
        if 0 <= px < width - 30 and 0 <= py < height - 12:
            draw.text((px - 12, py), f"{0.5 * k:g} m", fill=(0, 0, 0))
    return np.asarray(image)


def _annotate(frame: np.ndarray, text: str) -> np.ndarray:
    from PIL import Image, ImageDraw

    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    draw.rectangle([8, 8, 8 + 7 * len(text) + 8, 30], fill=(255, 255, 255))
    draw.text((14, 12), text, fill=(0, 0, 0))
    return np.asarray(image)


def frames(
    robot: EvolvedRobot, trace: Trace, com_start: float, fps: float, width: int, height: int
) -> Iterator[np.ndarray]:
    """RGB frames of the recorded episode, fps per simulated second."""
    qpos = trace.qpos[0]
    com = trace.com_x[0]
    n = len(qpos)
    every = max(1, round(1.0 / (fps * robot.sim.control_dt)))
    model = scene_model(robot, float(com.min()), float(com.max()))
    model.vis.global_.offwidth = max(width, model.vis.global_.offwidth)
    model.vis.global_.offheight = max(height, model.vis.global_.offheight)
    data = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height=height, width=width)
    except Exception as exc:  # no GL context of any kind: say so in one line
        raise RenderError(
            f"cannot render here ({type(exc).__name__}: {' '.join(str(exc).split())}); "
            "on a machine without a display set MUJOCO_GL=egl"
        ) from exc
    spatial = robot.morph.spatial
    tall = robot_height(robot)
    camera = side_camera(spatial, tall)
    try:
        for k in range(0, n, every):
            data.qpos[:] = qpos[k]
            mujoco.mj_forward(model, data)
            camera.lookat[:] = [com[k], qpos[k, 1] if spatial else 0.0, 0.45 * tall]
            renderer.update_scene(data, camera)
            image = _label_scale(renderer.render(), renderer.scene.camera[0], float(com[k]))
            text = f"t = {trace.time[k]:.2f} s   distance = {com[k] - com_start:+.3f} m   {robot.name}"
            yield _annotate(image, text)
    finally:
        renderer.close()


def render_video(
    robot: EvolvedRobot, out: str | Path, fps: float = 50.0, width: int = 640, height: int = 480
) -> Path:
    """Write the robot's episode as an H.264 MP4 and return its path."""
    if fps <= 0 or width < 16 or height < 16 or width % 2 or height % 2:
        raise RenderError(
            f"--fps must be positive and the size even and at least 16 x 16, got {fps}, {width} x {height}"
        )
    try:
        import imageio_ffmpeg
    except ImportError as exc:
        raise RenderError("video needs imageio-ffmpeg: pip install imageio-ffmpeg") from exc
    result = robot.rollout(trace=True)
    trace = result.trace
    assert trace is not None
    trace = trace.first(round(float(result.end_time[0]) / robot.sim.control_dt))
    path = Path(out)
    partial = path.with_name(f".{path.stem}.partial{path.suffix}")  # no half-written video at path
    video = frames(robot, trace, float(result.com_start[0]), fps, width, height)
    try:
        first = next(video)  # fails here, before any file is made, where there is no GL
        path.parent.mkdir(parents=True, exist_ok=True)
        writer = imageio_ffmpeg.write_frames(
            str(partial),
            (width, height),
            fps=fps,
            codec="libx264",
            macro_block_size=2,
            ffmpeg_log_level="quiet",  # its failures are read from the video below
        )
        writer.send(None)
        writer.send(np.ascontiguousarray(first))
        sent = 1
        for frame in video:
            writer.send(np.ascontiguousarray(frame))
            sent += 1
        writer.close()
        # ffmpeg's failures (a full disk) do not reach close(): the video is read back instead
        try:
            found = imageio_ffmpeg.count_frames_and_secs(str(partial))[0]
        except (OSError, RuntimeError):
            found = 0
        if found != sent:
            raise RenderError(
                f"cannot write {path}: the video holds {found} of its {sent} frames (is the disk full?)"
            )
        partial.replace(path)
    except (OSError, RuntimeError) as exc:
        partial.unlink(missing_ok=True)
        if isinstance(exc, RenderError):
            raise
        raise RenderError(f"cannot write {path}: {' '.join(str(exc).split())}") from exc
    return path
