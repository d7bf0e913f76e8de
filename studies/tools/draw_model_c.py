"""docs/figures/model_c.png: the default model C standing, from the front, the side and above-left.

Run: MUJOCO_GL=egl python studies/tools/draw_model_c.py
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from PIL import Image, ImageDraw

from bipedevo.config import io
from bipedevo.simulation.morphology import Morphology, compile_model

OUT = Path(__file__).resolve().parents[2] / "docs" / "figures" / "model_c.png"


def main() -> None:
    cfg = io.load(overrides={"body": {"model": "C", "actuator": "servo"}})
    morph = Morphology.from_config(cfg.body, cfg.body.dimensions.leg_length * 0.5)
    model = compile_model(morph, cfg.sim)
    data = mujoco.MjData(model)
    data.qpos[3] = 1.0
    # a step in the middle of a swing: the right leg forward, its knee folded, the body swayed left
    pose = {
        "left_hip_roll": -0.06,
        "right_hip_roll": 0.06,
        "right_hip_pitch": 0.35,
        "right_knee": 0.5,
        "right_ankle_pitch": 0.15,
        "left_ankle_roll": 0.06,
        "right_ankle_roll": -0.06,
    }
    for name, value in pose.items():
        data.qpos[model.joint(name).qposadr[0]] = value
    mujoco.mj_forward(model, data)
    renderer = mujoco.Renderer(model, height=420, width=360)
    panels = []
    for title, azimuth, elevation in (
        ("front", 180.0, -5.0),
        ("side", 90.0, -5.0),
        ("above left", 135.0, -25.0),
    ):
        camera = mujoco.MjvCamera()
        camera.distance, camera.azimuth, camera.elevation = 0.95, azimuth, elevation
        camera.lookat[:] = [0.0, 0.0, 0.3]
        renderer.update_scene(data, camera)
        image = Image.fromarray(renderer.render())
        draw = ImageDraw.Draw(image)
        draw.rectangle([6, 6, 16 + 7 * len(title), 26], fill=(255, 255, 255))
        draw.text((11, 10), title, fill=(0, 0, 0))
        panels.append(np.asarray(image))
    renderer.close()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.concatenate(panels, axis=1)).save(OUT)
    print(OUT)


if __name__ == "__main__":
    main()
