"""report.html: one self-contained page (every image embedded, no script, no network)."""

from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Any

from bipedevo import config as config_mod
from bipedevo.evaluation import plan
from bipedevo.evaluation.phenotype import Blueprint
from bipedevo.evolution.validation import KEPT, WALKED
from bipedevo.report.data import RunData
from bipedevo.simulation import objectives
from bipedevo.store import individual_id

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.15em; margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; font-size: 0.85em; }
td, th { padding: 2px 8px; border-bottom: 1px solid #eee; }
th { text-align: left; background: #f4f4f0; } td.n { text-align: right; font-variant-numeric: tabular-nums; }
img { max-width: 100%; border: 1px solid #ddd; } pre { background: #f7f7f3; padding: 1em; font-size: 0.8em; }
.note { color: #855; font-style: italic; }
.card { border: 2px solid #486; border-radius: 6px; padding: 0.6em 1em; margin: 1em 0; }
.card.no { border-color: #a55; } .card h2 { margin-top: 0.2em; border: none; }
"""
# a robot walks here as docs/results.md says: the whole episode, >= 8 alternating steps, >= 1 m;
# model C (its section there): >= 0.5 m forward, its drift sideways under 0.2 m
WALKS_STEPS, WALKS_DISTANCE = 8, 1.0
WALKS_FORWARD_C, WALKS_DRIFT_C = 0.5, 0.2


def walks(record: dict[str, Any], drift: tuple[float, float] | None = None) -> bool:
    """The planar rule on a summary record; for model C, drift = (forward, sideways) metres of
    its replay."""
    whole = record.get("status") == "time_limit" and (record.get("n_steps") or 0) >= WALKS_STEPS
    if drift is not None:
        return whole and drift[0] >= WALKS_FORWARD_C and abs(drift[1]) < WALKS_DRIFT_C
    return whole and (record.get("distance") or 0.0) >= WALKS_DISTANCE


def episode_distance(run: RunData) -> float | None:
    """The preferred robot's distance in its own episode, from its replay (None without one).
    Under a plan of several episodes the run's f_distance combines them (the worst, the mean),
    so the two differ; the episode is what the video shows and what the walking rule reads."""
    if run.robot is None or not run.robot.label.startswith("preferred"):
        return None
    return float(objectives.evaluate(run.robot.result)["distance"][0])


def verdict(run: RunData) -> tuple[bool, str, tuple[float, float] | None]:
    """Whether the run's preferred robot walks (walks(), on its own episode), which way it went,
    and for model C its (forward, sideways) metres, from its replay."""
    pref = (run.summary or {}).get("preferred")
    direction, drift = "–", None
    own = episode_distance(run)
    if run.robot is not None and own is not None:
        result = run.robot.result
        moved = float(result.com_end[0] - result.com_start[0])
        direction = "forward" if moved >= 0 else "backwards"
        if result.lateral is not None:  # model C: how far it went, and how far off its heading
            drift = (moved, float(result.lateral[0]))
    if pref is None:
        return False, direction, drift
    return walks({**pref, "distance": pref["distance"] if own is None else own}, drift), direction, drift


def _headline(run: RunData, claims: list[tuple[str, str, str]]) -> str:
    """The card the page opens with: does the preferred robot walk, how far, how fast, which way;
    its objectives, shank and robustness score; phase 1's best beside it; the paper's claims."""
    s = run.summary or {}
    pref, best = s.get("preferred"), s.get("phase1_best")
    if not pref:
        return '<div class="card no"><h2>No preferred robot yet</h2><p>Phase 2 has not finished.</p></div>'
    ok, direction, drift = verdict(run)
    seconds = pref.get("sim_time") or 0.0
    own = episode_distance(run)
    distance = pref["distance"] if own is None else own
    speed = distance / seconds if seconds else None
    rob = (s.get("robustness") or {}).get("score")
    said = "walks" if ok else "does not walk"
    episodes = plan.final(run.config).perturbed_episodes + 1
    combined = (
        [(f"f_distance (over its {episodes} episodes)", _num(pref["distance"], 2) + " m")]
        if episodes > 1
        else []
    )
    figures = [
        ("steps", _num(pref.get("n_steps"))),
        ("distance", f"{distance:.2f} m in {seconds:.2f} s ({html.escape(str(pref.get('status')))})"),
        *combined,
        ("speed", "–" if speed is None else f"{speed:.2f} m/s"),
        ("direction", direction),
        *([("forward, sideways", f"{drift[0]:+.2f} m, {drift[1]:+.3f} m")] if drift else []),
        ("f_efficiency", _num(pref.get("efficiency"), 2)),
        ("f_movability", _num(pref.get("movability"), 2)),
        ("shank", f"{pref['shank_length']:.3f} m"),
        ("robustness score", _num(rob, 2)),
    ]
    if best:
        figures.append(
            (
                "phase 1's best",
                f"{best['n_steps']} steps, {best['distance']:.2f} m ({html.escape(str(best['status']))})",
            )
        )
    rows = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in figures)
    table = "".join(
        f"<tr><td>{html.escape(a)}</td><td>{html.escape(b)}</td><td>{html.escape(c)}</td></tr>"
        for a, b, c in claims
    )
    rule = f"≥ {WALKS_STEPS} alternating steps, the whole episode, " + (
        f"≥ {WALKS_FORWARD_C:g} m forward, under {WALKS_DRIFT_C:g} m sideways"
        if drift
        else f"≥ {WALKS_DISTANCE:g} m"
    )
    return (
        f'<div class="card{"" if ok else " no"}"><h2>The preferred robot {said}</h2>'
        f"<p>({rule})</p><table>{rows}</table></div>"
        "<h2>The paper's claims</h2><table><tr><th>claim</th><th>the paper</th><th>this run</th></tr>"
        f"{table}</table>"
    )


def _embed(path: Path) -> str:
    if path.suffix == ".mp4":  # a video stays a file beside the page: too large to inline
        name = html.escape(path.name)
        return (
            f'<video src="{name}" controls loop muted width="640"></video><p><a href="{name}">{name}</a></p>'
        )
    mime = "image/gif" if path.suffix == ".gif" else "image/png"
    data = base64.b64encode(path.read_bytes()).decode()
    return f'<img src="data:{mime};base64,{data}" alt="{html.escape(path.stem)}">'


def _num(v: Any, digits: int = 4) -> str:
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return html.escape(str(v))


def _front_table(run: RunData) -> str:
    front = (run.summary or {}).get("front") or []
    if not front:
        return '<p class="note">No phase-2 front yet.</p>'
    head: tuple[str, ...] = (
        "phase:gen:idx",
        "shank (m)",
        "thigh (m)",
        "f_efficiency",
        "f_movability",
        "steps",
        "distance (m)",
        "cost of transport",
        "status",
    )
    validation = (run.summary or {}).get("validation")
    checked = {v["robot"]: v for v in validation["members"]} if validation else {}
    # "kept" counts: recorded since choice.criterion came (older runs: walked only)
    criterion = validation.get("criterion") if validation else None
    by_weakest = criterion == "weakest"  # recorded with each member's weakest share since it came
    by_kept = criterion in ("kept", "weakest")
    if validation:
        head += ("validation episodes walked",)
        head += ("of them keeping ≥ half the distance",) if by_kept else ()
        head += ("smallest share kept, of",) if by_weakest else ()
        head += ("their mean distance (m)",)
    rows = []
    pref = (run.summary or {}).get("preferred") or {}
    for m in front:
        cot = m.get("cost_of_transport")  # None: the robot went nowhere
        mark = " ★" if m["genome"] == pref.get("genome") else ""
        cells = [
            f"{individual_id(m)}{mark}",
            _num(m["shank_length"]),
            _num(m["thigh_length"]),
            _num(m["efficiency"]),
            _num(m["movability"]),
            _num(m["n_steps"]),
            _num(m["distance"]),
            _num(cot),
            html.escape(m["status"]),
        ]
        if validation:
            v = checked.get(individual_id(m), {})
            cells += [_num(v.get("walked"))]
            cells += [_num(v.get("kept"))] if by_kept else []
            weakest = f"{_num(v.get('weakest'))}, {html.escape(str(v.get('weakest_of')))}"
            cells += [weakest] if by_weakest else []
            cells += [_num(v.get("mean_distance"))]
        rows.append("<tr>" + "".join(f'<td class="n">{c}</td>' for c in cells) + "</tr>")
    if validation:
        episodes = validation["episodes"]
        pushes, steps = episodes.get("grid_pushes", 0), episodes.get("grid_steps", 0)
        total = episodes["nominal"] + episodes["evolved_on"] + episodes["fresh"] + pushes + steps
        push = f" of {validation['grid_push']:g} N·s" if pushes else ""
        counted = f"keeps its walk ({html.escape(KEPT)})" if by_kept else f"walks ({html.escape(WALKED)})"
        parts = [f"{pushes} pushes{push} over the push window"] if pushes else []
        parts += [f"{steps} floor-step places"] if steps else []
        grid = ", " + " and ".join(parts) if parts else ""  # only what the grid holds
        pooled = validation.get("pool") == "population"
        who = "member" if pooled else "front member"
        lead = (
            f"the {who} with the greatest smallest share, over what they perturb, of the "
            f"episodes in which it {counted}, of {total}"
            if by_weakest
            else f"the {who} that {counted} in the most of {total}"
        )
        rule = (
            f"{lead} "
            f"validation episodes: its nominal one, the {episodes['evolved_on']} perturbed ones it "
            f"evolved on, {episodes['fresh']} fresh ones{grid} (choice.rule = 'validated'; "
            "the paper's rule, the best f_movability, would have chosen "
            f"{html.escape(validation['movability_choice'])})"
        )
        if pooled:
            others = len(validation["members"]) - len(front)
            rule += (
                f"; chosen from the front and the final population's other {others} distinct "
                "members (choice.pool = 'population')"
            )
            on_front = any(m["genome"] == pref.get("genome") for m in front)
            if not on_front and pref:
                rule += f", the preferred {html.escape(individual_id(pref))} one of those, off the front"
    else:
        rule = "the front's best f_movability (paper Sec. III)"
    return (
        "<table><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>" + "".join(rows) + "</table>"
        f"<p>★ the preferred solution: {rule}.</p>"
    )


def _layout_table(run: RunData) -> str:
    layout = Blueprint(run.config).layout.describe()
    rows = "".join(
        "<tr>"
        + f"<td>{html.escape(f['name'])}</td>"
        + "".join(f"<td class='n'>{v}</td>" for v in (f["count"], f["bits"], f["total_bits"]))
        + f"<td class='n'>{f['low']:.4g}</td><td class='n'>{f['high']:.4g}</td>"
        + f"<td>{html.escape(f['doc'])}</td></tr>"
        for f in layout["fields"]
    )
    head = "".join(f"<th>{h}</th>" for h in ("field", "count", "bits", "total", "low", "high", "meaning"))
    return (
        f"<p>{layout['total_bits']} bits, {layout['encoding']} code.</p><table><tr>{head}</tr>{rows}</table>"
    )


def page(
    run: RunData,
    images: dict[str, Path | None],
    notes: list[str],
    claims: list[tuple[str, str, str]] | None = None,
    config_href: str = "../config.toml",
) -> str:
    cfg = run.config
    s = run.summary or {}
    title = f"bipedevo run {html.escape(run.directory.name)}"
    parts = [
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{title}</title>"
        f"<style>{STYLE}</style></head><body><h1>{title}</h1>"
    ]
    parts.append(
        f"<p>Body model {cfg.body.model}, {cfg.controller.kind} controller, seed {cfg.seed}; "
        f"phase 1: {cfg.phase1.population} × {cfg.phase1.generations} generations, phase 2: "
        f"{cfg.phase2.population} × {cfg.phase2.generations}. "
        + (
            f"Evaluations: {s['evaluations']}."
            if s.get("evaluations")
            else f"Evaluations so far: {_evaluations(run)}."
        )
        + "</p>"
    )
    for note in notes:
        parts.append(f'<p class="note">{html.escape(note)}</p>')
    parts.append(_headline(run, claims or []))
    if run.robot is not None:
        r = run.robot.row
        parts.append(
            f"<p>Gait, joint angles and animation: the {html.escape(run.robot.label)} "
            f"(individual {r.get('phase')}:{r.get('generation')}:{r.get('idx')}).</p>"
        )
    sections = [
        ("Pareto front (paper Fig. 6)", "pareto"),
        ("Gait (paper Fig. 7, 11)", "gait"),
        ("Animation", "gif"),
        ("Video (MuJoCo's renderer)", "video"),
        ("Joint angles (paper Fig. 8, 12)", "joints"),
        ("Robustness (bipedevo robustness)", "robustness"),
        ("Link length and performance", "morphology"),
        ("Progress of both phases", "progress"),
    ]
    for heading, key in sections:
        path = images.get(key)
        if path is not None:
            parts.append(f"<h2>{heading}</h2>{_embed(path)}")
    parts.append(f"<h2>Final front</h2>{_front_table(run)}")
    if s.get("phase1_best"):
        b = s["phase1_best"]
        parts.append(
            f"<h2>Best of phase 1</h2><p>distance {b['distance']:.4f} m, {b['n_steps']} steps, shank "
            f"{b['shank_length']:.4f} m, status {html.escape(b['status'])}.</p>"
        )
    parts.append(f"<h2>Chromosome layout</h2>{_layout_table(run)}")
    parts.append(f"<h2>Configuration</h2>{_config_table(run, config_href)}")
    parts.append("</body></html>")
    return "\n".join(parts)


def _flat(table: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in table.items():
        out |= _flat(value, f"{prefix}{key}.") if isinstance(value, dict) else {f"{prefix}{key}": value}
    return out


def _config_table(run: RunData, config_href: str) -> str:
    """The keys in which the run's config differs from its version's defaults (a preset's budget,
    body and mechanisms), the whole of it being config.toml in the run directory."""
    cfg = run.config
    defaults = _flat(config_mod.to_dict(config_mod.from_dict(config_mod.Config, {"version": cfg.version})))
    own = _flat(config_mod.to_dict(cfg))
    rows = "".join(
        f"<tr><td>{html.escape(k)}</td><td>{_num(v)}</td><td>{_num(defaults.get(k))}</td></tr>"
        for k, v in own.items()
        if k != "evaluator.workers" and defaults.get(k) != v
    )
    return (
        f"<p>The keys that differ from config version {cfg.version}'s defaults; every key is in "
        f'<a href="{html.escape(config_href)}">config.toml</a> in the run directory.</p>'
        f"<table><tr><th>key</th><th>this run</th><th>default</th></tr>{rows}</table>"
    )


def _evaluations(run: RunData) -> int:
    return int(max((g["evaluations"] for g in run.generations), default=0))
