"""`bipedevo report DIR` on a sweep: every seed's report, and one page with the seeds side by side."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from bipedevo.report.data import RunData
from bipedevo.report.html import STYLE, _embed, _num, verdict

SHOWN = ("gait", "joints", "pareto", "morphology")


def _link(folder: Path, out: Path) -> str:
    return html.escape(f"{folder.relative_to(out).as_posix()}/report.html")


def sweep_page(
    result: dict[str, Any], folders: dict[int, Path], out: Path, runs: dict[int, RunData] | None = None
) -> str:
    """The sweep's table (each seed linked to its own report, whether its preferred robot walks
    by the reports' rule), its aggregate, the seeds' fronts on one plot and their distance and
    efficiency side by side, then each seed's figures, each linked to its full-size file."""
    seeds = result["seeds"]
    verdicts = {s: verdict(run) for s, run in (runs or {}).items()}
    spatial = any(v[2] is not None for v in verdicts.values())
    head = (
        "seed",
        "steps",
        "distance (m)",
        "f_eff",
        "f_mov",
        "shank (m)",
        "status",
        "phase-1 walkers",
        "walks",
        "forward, sideways (m)" if spatial else "direction",
    )

    def judged(seed: int) -> tuple[str, str]:
        if seed not in verdicts:
            return "–", "–"
        ok, direction, drift = verdicts[seed]
        return ("yes" if ok else "no"), (f"{drift[0]:+.2f}, {drift[1]:+.3f}" if drift else direction)

    rows = "".join(
        "<tr>"
        + "".join(
            f'<td class="n">{_num(v)}</td>'
            for v in (
                r["seed"],
                r["n_steps"],
                r.get("episode_distance", r["distance"]),  # its own episode, as on its card
                r["efficiency"],
                r["movability"],
                r["shank_length"],
                r["status"],
                r["phase1_walkers"],
            )
        )
        + "".join(f"<td>{html.escape(v)}</td>" for v in judged(r["seed"]))
        + f'<td><a href="{_link(folders[r["seed"]], out)}">report</a></td>'
        + "</tr>"
        for r in result["table"]
    )
    walking = sum(v[0] for v in verdicts.values())
    agg = result["aggregate"]
    lines = [
        f"{k}: median {v['median']:.4g} (range {v['min']:.4g} to {v['max']:.4g})"
        for k, v in agg.items()
        if isinstance(v, dict)
    ]
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>bipedevo sweep</title>"
        # two figures a row, large enough to read; each links to its file at full size
        f"<style>{STYLE} .seeds {{ display: grid; "
        "grid-template-columns: repeat(auto-fill, minmax(520px, 1fr)); gap: 10px; }</style></head><body>",
        f"<h1>bipedevo sweep {html.escape(str(result['sweep']))}</h1>",
        "<h2>Preferred robot of each seed</h2><table><tr>"
        + "".join(f"<th>{h}</th>" for h in head)
        + "<th></th></tr>"
        + rows
        + "</table>",
        (
            f"<p>Seeds whose preferred robot walks (each seed's report's rule): {walking} of {len(seeds)}; "
            if verdicts
            else "<p>"
        )
        + f"that run the whole episode with ≥ 4 steps: {agg['seeds_walking']} of {len(seeds)}.</p><ul>"
        + "".join(f"<li>{html.escape(line)}</li>" for line in lines)
        + "</ul>",
    ]
    for name, title in (("fronts", "The seeds' fronts"), ("per_seed", "Distance and efficiency per seed")):
        path = out / f"{name}.png"
        if path.exists():
            parts.append(f"<h2>{title}</h2>{_embed(path)}")
    for key in SHOWN:
        cells = []
        for s in seeds:
            path = folders[s] / f"{key}.png"
            href = html.escape(path.relative_to(out).as_posix())
            cells.append(
                f'<div><p>seed {s} (<a href="{_link(folders[s], out)}">report</a>)</p>'
                f'<a href="{href}">{_embed(path)}</a></div>'
                if path.exists()
                else f"<div>seed {s}: –</div>"
            )
        parts.append(f"<h2>{html.escape(key)}</h2><div class='seeds'>{''.join(cells)}</div>")
    parts.append("</body></html>")
    return "".join(parts)


def write_sweep_report(directory: str | Path, out: str | Path | None = None, video: bool = False) -> Path:
    from bipedevo.report import data, figures, write_report
    from bipedevo.sweep import seed_dir, summarize_sweep

    result = summarize_sweep(directory)
    out = Path(out) if out is not None else Path(directory) / "report"
    folders = {s: out / f"seed-{s}" for s in result["seeds"]}
    runs = {s: data.load(seed_dir(directory, s)) for s in result["seeds"]}
    for s, folder in folders.items():  # each seed read and its robot replayed once, for both pages
        write_report(seed_dir(directory, s), gif=False, out=folder, video=video, run=runs[s])
    figures.sweep_fronts(runs, out / "fronts.png")
    figures.sweep_bars(result["table"], out / "per_seed.png")
    path = out / "index.html"
    path.write_text(sweep_page(result, folders, out, runs), encoding="utf-8")
    return path
