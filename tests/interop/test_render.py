"""Video with MuJoCo's renderer (EGL headless), the viewer's refusal without a display, and the
keyframe of the evolved initial state."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from bipedevo.cli import main
from bipedevo.interop.render import RenderError, render_video
from bipedevo.interop.robot import load_robot


def _render_or_skip(robot, path: Path, **kw) -> Path:
    try:
        return render_video(robot, path, **kw)
    except RenderError as exc:
        if "cannot render here" in str(exc):
            pytest.skip(f"no offscreen GL on this machine: {exc}")
        raise


def test_render_writes_an_h264_mp4_with_one_frame_per_period(exported: Path, tmp_path: Path) -> None:
    import imageio_ffmpeg

    robot = load_robot(exported)
    path = _render_or_skip(robot, tmp_path / "gait.mp4", fps=20, width=320, height=240)
    frames, _seconds = imageio_ffmpeg.count_frames_and_secs(str(path))
    episode = robot.rollout().end_time[0]
    assert frames == int(np.ceil(episode * 20 - 1e-9))
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    assert meta["codec"].startswith("h264") and tuple(meta["size"]) == (320, 240)
    first = np.frombuffer(next(reader), np.uint8).reshape(240, 320, 3)
    assert first.std() > 5  # a picture, not a blank frame


def test_without_gl_render_says_so_in_one_line_and_writes_nothing(exported: Path, tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["MUJOCO_GL"] = "glfw"  # GLFW without a display: no GL at all
    out = tmp_path / "gait.mp4"
    proc = subprocess.run(
        [sys.executable, "-m", "bipedevo", "render", str(exported), "--out", str(out)],
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    errors = [line for line in proc.stderr.splitlines() if line.startswith("bipedevo:")]
    assert len(errors) == 1 and "cannot render here" in errors[0]
    assert "Traceback" not in proc.stderr
    assert not any(tmp_path.iterdir())


def test_the_viewer_without_a_display_is_one_line(
    exported: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", str(exported)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("bipedevo: error: no display") and err.count("\n") == 1


def test_robot_xml_carries_the_evolved_initial_state_as_a_keyframe(exported: Path) -> None:
    model = mujoco.MjModel.from_xml_path(str(exported / "robot.xml"))
    key = model.key("initial")
    qpos, qvel = load_robot(exported).initial_pose()
    np.testing.assert_allclose(model.key_qpos[key.id], qpos, rtol=1e-5, atol=1e-6)  # MJCF: 6 digits
    np.testing.assert_allclose(model.key_qvel[key.id], qvel, rtol=1e-5, atol=1e-6)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, key.id)
    mujoco.mj_forward(model, data)
    feet = [model.geom(g).id for g in ("left_foot", "right_foot")]
    assert min(data.geom_xpos[feet, 2]) == pytest.approx(
        model.geom_size[feet[0], 0], abs=1e-5
    )  # on the floor


def test_a_video_that_ffmpeg_could_not_finish_is_an_error_and_no_file(
    exported: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # a full disk: ffmpeg's trailer fails, and imageio-ffmpeg's close() says nothing of it
    import imageio_ffmpeg

    real = imageio_ffmpeg.write_frames

    def truncating(path: str, *args: object, **kwargs: object):  # type: ignore[no-untyped-def]
        writer = real(path, *args, **kwargs)
        writer.send(None)
        yield
        while True:
            frame = yield
            if frame is None:
                break
        writer.close()  # no frame at all reached the file, as when the disk filled at once
        os.truncate(path, 100)

    robot = load_robot(exported)
    _render_or_skip(robot, tmp_path / "ok.mp4", fps=20, width=320, height=240)  # GL here, or skip
    monkeypatch.setattr(imageio_ffmpeg, "write_frames", truncating)
    with pytest.raises(RenderError, match=r"cannot write .*gait.mp4: the video holds 0 of its \d+ frames"):
        render_video(robot, tmp_path / "gait.mp4", fps=20, width=320, height=240)
    assert not (tmp_path / "gait.mp4").exists() and not list(tmp_path.glob(".gait*"))
