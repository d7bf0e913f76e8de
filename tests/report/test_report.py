from __future__ import annotations

import base64
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bipedevo.report import write_report
from bipedevo.report.data import load
from bipedevo.report.figures import gait_title
from bipedevo.runner import run
from tests.helpers import tiny

PNGS = ("pareto.png", "gait.png", "joints.png", "morphology.png", "progress.png", "robustness.png")


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run") / "r"
    cfg = tiny(
        phase1={"population": 16, "generations": 6},
        phase2={"population": 16, "generations": 4},
        sim={"episode_seconds": 2.0},
    )
    run(cfg, out)
    write_report(out)
    return out


def _not_blank(path: Path) -> None:
    img = np.asarray(Image.open(path).convert("L"), float)
    assert img.shape[0] > 100 and img.shape[1] > 100
    assert img.std() > 5  # not a blank canvas
    assert (img < 128).mean() > 0.002  # some ink


def test_every_figure_is_written_and_not_blank(finished: Path) -> None:
    for name in PNGS:
        _not_blank(finished / "report" / name)


def test_the_animation_has_a_frame_every_40_ms(tmp_path: Path) -> None:
    from bipedevo.config import SimConfig
    from bipedevo.report import animation
    from bipedevo.report.data import Robot, joint_columns, stick_points
    from bipedevo.simulation.morphology import Morphology
    from bipedevo.simulation.numpy_loop import rollout
    from bipedevo.simulation.results import InitialState

    cfg = tiny(sim={"episode_seconds": 2.0})
    morph = Morphology("A", 0.14)
    result = rollout(
        [morph],
        InitialState.standing(1, 3),
        lambda o, s: (np.zeros((1, 3)), s),
        np.zeros((1, 0)),
        cfg.sim,
        trace=True,
    )
    assert result.end_time[0] == 2.0  # it stands the whole episode
    points, names = stick_points(morph, cfg, result.trace.qpos[0])
    robot = Robot(
        "standing", {}, morph, result, points, names, joint_columns(morph, cfg), SimConfig().control_dt
    )
    gif = Image.open(animation.gif(robot, tmp_path / "g.gif"))
    assert gif.n_frames == 50  # 2 s at 25 frames per second
    gif.seek(25)
    frame = np.asarray(gif.convert("L"), float)
    assert frame.std() > 5  # the robot and the floor are drawn


def test_the_report_animation_follows_the_robot_s_episode(finished: Path) -> None:
    from bipedevo.report.data import load

    robot = load(finished).robot
    assert robot is not None
    gif = Image.open(finished / "report" / "gait.gif")
    expected = len(range(0, len(robot.points), max(1, round(1 / (25 * robot.result_dt)))))
    assert gif.n_frames == expected  # one frame per 40 ms of the episode, however short


def test_report_html_embeds_everything(finished: Path) -> None:
    html = (finished / "report" / "report.html").read_text()
    sources = re.findall(r'src="([^"]+)"', html)
    assert len(sources) == 7  # six figures and the animation
    for src in sources:
        assert src.startswith(("data:image/png;base64,", "data:image/gif;base64,"))
        base64.b64decode(src.split(",", 1)[1], validate=True)
    assert not re.search(r'(href|src)="(https?:|//|file:)', html)
    assert "<script" not in html
    assert "Final front" in html and "Chromosome layout" in html and "phase1.population" in html
    assert "summary.json" not in html  # the raw dump left the page; the card and tables say it


def test_a_run_still_in_phase1_gets_a_report_without_the_phase2_figures(tmp_path: Path) -> None:
    from bipedevo.evaluation.evaluators import LocalEvaluator
    from bipedevo.evolution.two_phase import Evolution
    from bipedevo.store import RunStore

    cfg = tiny()
    store = RunStore(tmp_path / "r")
    store.create(cfg)
    evo = Evolution(cfg, LocalEvaluator(cfg), store)
    evo.step(evo.start())
    store.close()
    path = write_report(tmp_path / "r")
    report = tmp_path / "r" / "report"
    assert not (report / "pareto.png").exists()
    for name in ("gait.png", "joints.png", "morphology.png", "progress.png", "robustness.png", "gait.gif"):
        assert (report / name).exists()
    assert "Phase 2 has not started" in path.read_text()


def test_the_report_can_show_any_individual(finished: Path, tmp_path: Path) -> None:
    from bipedevo.store import RunStore

    row = RunStore(finished).query(
        "SELECT phase, generation, idx FROM individuals ORDER BY sim_time DESC LIMIT 1"
    )[0]
    name = f"{row['phase']}:{row['generation']}:{row['idx']}"
    path = write_report(finished, gif=False, individual=name, out=tmp_path / "other")
    assert f"robot {name}" in path.read_text()
    assert (tmp_path / "other" / "gait.png").exists() and not (tmp_path / "other" / "gait.gif").exists()


def test_report_video_adds_an_mp4_beside_the_page(finished: Path, tmp_path: Path) -> None:
    from bipedevo.interop.render import RenderError

    try:
        page = write_report(finished, gif=False, out=tmp_path / "rep", video=True)
    except RenderError as exc:
        pytest.skip(f"no offscreen GL here: {exc}")
    assert (tmp_path / "rep" / "gait.mp4").stat().st_size > 1000
    assert '<video src="gait.mp4"' in page.read_text()


def test_the_page_opens_on_the_result_and_the_paper_s_claims(finished: Path) -> None:
    import json

    page = (finished / "report" / "report.html").read_text()
    summary = json.loads((finished / "summary.json").read_text())
    pref = summary["preferred"]
    walks = pref["status"] == "time_limit" and pref["n_steps"] >= 8 and pref["distance"] >= 1.0
    card = page.index('<div class="card')
    assert card < page.index("Pareto front")  # before any figure
    verdict = "The preferred robot walks" if walks else "The preferred robot does not walk"
    assert verdict in page
    text = re.sub(r"<[^>]+>", " ", page[card : page.index("Pareto front")])
    assert f"{pref['distance']:.2f} m in {pref['sim_time']:.2f} s" in text
    assert re.search(r"direction\s+(forward|backwards)", text)
    assert "The paper's claims" in text and "5. link length and performance" in text
    assert f"Evaluations: {summary['evaluations']}." in page and "so far" not in page


def test_a_run_of_several_episodes_shows_its_robot_s_own_episode_and_its_combined_objective(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    from bipedevo.cli import _print_outcome

    out = tmp_path / "r"
    cfg = tiny(seed=1, sim={"episode_seconds": 2.0}, robustness={"plan": "drawn-v1", "episodes": 1})
    run(cfg, out)
    write_report(out)
    summary = json.loads((out / "summary.json").read_text())
    pref, own = summary["preferred"], summary["robustness"]["nominal_distance"]
    assert f"{own:.2f}" != f"{pref['distance']:.2f}"  # the mean over two episodes is not the first's
    page = (out / "report" / "report.html").read_text()
    text = re.sub(r"<[^>]+>", " ", page[page.index('<div class="card') : page.index("Pareto front")])
    text = " ".join(text.split())
    assert f"distance {own:.2f} m in {pref['sim_time']:.2f} s" in text  # what the video shows
    assert f"f_distance (over its 2 episodes) {pref['distance']:.2f} m" in text
    robot = load(out).robot
    assert robot is not None and f"{own:.3f} m in" in gait_title(robot)  # the strip's, likewise
    _print_outcome(out, summary, quiet=False)
    said = capsys.readouterr().out
    assert f"distance {own:.3f} m (f_distance {pref['distance']:.3f} m over its episodes)" in said


def test_model_c_walks_by_its_own_rule_forward_and_on_its_heading() -> None:
    from bipedevo.report.html import walks

    whole = {"status": "time_limit", "n_steps": 14, "distance": 0.6}
    assert walks(whole, (0.6, 0.19))
    assert not walks(whole, (0.6, -0.21))  # drifted off its heading
    assert not walks(whole, (0.45, 0.0))  # not far enough forward
    assert not walks({**whole, "n_steps": 7}, (2.0, 0.0))
    assert not walks({**whole, "status": "fell"}, (2.0, 0.0))
    assert not walks(whole)  # the planar rule: 1 m of f_distance
    assert walks({**whole, "distance": 1.0})


def test_model_c_s_joint_angles_are_read_past_its_free_base_and_its_play_joints() -> None:
    import mujoco

    from bipedevo.config import io
    from bipedevo.report.data import joint_columns
    from bipedevo.simulation.morphology import Morphology, compile_model

    cfg = io.load(overrides={"body": {"model": "C", "actuator": "servo", "servo": {"backlash": 0.02}}})
    morph = Morphology.from_config(cfg.body, 0.14)
    model = compile_model(morph, cfg.sim)
    named = [
        model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]
        for j in morph.actuated_joints
    ]
    columns = joint_columns(morph, cfg)
    assert list(columns) == named
    # past the free base's 7 entries, a play joint after each servo (the legs' chains from the hips)
    assert sorted(columns)[:3] == [7, 9, 11] and columns[0] == 7 + 2 * 5
