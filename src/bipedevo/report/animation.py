"""gait.gif: the robot walking, drawn with Pillow, the camera following the centre of mass."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from bipedevo.report.data import Robot

WIDTH, HEIGHT, SCALE = 480, 300, 700.0  # pixels, pixels per metre


def gif(robot: Robot, path: Path, fps: int = 25) -> Path:
    pts = robot.points
    # the whole robot in the frame: a tall one (model B's upper body) drawn smaller
    tallest = float(np.nanmax(pts[:, :, 1])) if pts.size else 0.3
    scale = min(SCALE, (HEIGHT - 40 - 30) / max(tallest, 1e-6))
    dt = robot.result_dt
    every = max(1, round(1.0 / (fps * dt)))
    com = robot.result.trace.com_x[0, : len(pts)] if robot.result.trace is not None else pts[:, 2, 0]
    frames = []
    ground_y = HEIGHT - 40
    for k in range(0, len(pts), every):
        img = Image.new("RGB", (WIDTH, HEIGHT), (250, 250, 246))
        draw = ImageDraw.Draw(img)
        cx = float(com[k])

        def px(p: np.ndarray, cx: float = cx) -> tuple[float, float]:
            return (WIDTH / 2 + (p[0] - cx) * scale, ground_y - p[1] * scale)

        draw.rectangle([0, ground_y, WIDTH, HEIGHT], fill=(205, 200, 185))
        for m in np.arange(np.floor(cx - 0.5), cx + 0.5, 0.1):  # ticks every 10 cm move with the floor
            x = WIDTH / 2 + (m - cx) * scale
            draw.line([x, ground_y, x, ground_y + 6], fill=(120, 120, 110))
            if abs(m * 2 - round(m * 2)) < 1e-6:  # each half metre written under its tick
                mark = round(m * 2) / 2 + 0.0  # + 0.0: the 0 mark, an arange's -2e-16, reads "0"
                draw.text((x - 10, ground_y + 10), f"{mark:g} m", fill=(80, 80, 70))
        p = pts[k]
        draw.line([px(p[0]), px(p[1]), px(p[2])], fill=(50, 90, 200), width=5)
        draw.line([px(p[2]), px(p[3]), px(p[4])], fill=(210, 100, 60), width=5)
        if len(p) > 5:
            draw.line([px(p[2]), px(p[5])], fill=(60, 60, 60), width=8)
        for q in p[:5]:
            x, y = px(q)
            draw.ellipse([x - 4, y - 4, x + 4, y + 4], fill=(30, 30, 30))
        draw.text((10, 10), f"{robot.label}   t = {(k + 1) * dt:5.2f} s   x = {cx:+.3f} m", fill=(0, 0, 0))
        frames.append(img)
    frames[0].save(
        path, save_all=True, append_images=frames[1:], duration=int(1000 / fps), loop=0, optimize=False
    )
    return path
