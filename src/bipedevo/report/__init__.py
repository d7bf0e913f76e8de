"""`bipedevo report DIR`: the paper's figures, an animation and one HTML page into DIR/report/."""

from __future__ import annotations

import os
from pathlib import Path

from bipedevo.report import animation, figures
from bipedevo.report.data import RunData, load
from bipedevo.report.html import page


def write_report(
    directory: str | Path,
    gif: bool = True,
    individual: str | None = None,
    out: str | Path | None = None,
    video: bool = False,
    robustness: bool = True,
    run: RunData | None = None,
) -> Path:
    """Figures and report.html into out (default DIR/report/); the robot shown is the preferred
    solution unless individual ('PHASE:GENERATION:IDX') names another; video adds an MP4 drawn
    by MuJoCo's renderer (interop/render.py); robustness adds the perturbation suite's figure
    (bipedevo.assess.robustness: 18-20 re-simulations of the robot's episode). run: the
    directory's data already loaded (load(directory, individual)), not read and replayed again."""
    run = run if run is not None else load(directory, individual)
    out = Path(out) if out is not None else Path(directory) / "report"
    out.mkdir(parents=True, exist_ok=True)
    images: dict[str, Path | None] = {}
    notes: list[str] = []
    if run.has_phase2:
        images["pareto"] = figures.pareto(run, out / "pareto.png")
    else:
        notes.append(
            "Phase 2 has not started: the Pareto figure is skipped, and the gait shown is the best "
            "robot of phase 1 so far."
        )
    if run.robot is not None:
        images["gait"] = figures.gait(run.robot, out / "gait.png")
        images["joints"] = figures.joints(run.robot, out / "joints.png")
        if gif:
            images["gif"] = animation.gif(run.robot, out / "gait.gif")
        if video:
            from bipedevo.interop.render import render_video
            from bipedevo.interop.robot import load_robot

            images["video"] = render_video(load_robot(directory, individual), out / "gait.mp4")
        if robustness:
            from bipedevo.assess.robustness import assess
            from bipedevo.interop.robot import load_robot
            from bipedevo.store import individual_id

            shown = individual_id(run.robot.row)  # the robot the report shows, finished run or not
            images["robustness"] = figures.robustness(
                assess(load_robot(directory, shown)), out / "robustness.png"
            )
    images["morphology"] = figures.morphology(run, out / "morphology.png")
    images["progress"] = figures.progress(run, out / "progress.png")
    path = out / "report.html"
    from bipedevo.assess.run_summary import summarize_run
    from bipedevo.assess.summary_table import claims

    table = claims(summarize_run(directory)) if run.summary else []
    # relative, as every link of the page: it moves with the run directory
    href = os.path.relpath(Path(directory) / "config.toml", out)
    path.write_text(page(run, images, notes, table, href), encoding="utf-8")
    return path


__all__ = ["write_report"]
